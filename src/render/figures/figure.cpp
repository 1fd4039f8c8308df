#include "figure.hpp"

#include <cmath>
#include <cstdint>
#include <vector>
#include <csetjmp>
#include <cstdlib>
#include <ctime>
#include <algorithm>
#include <atomic>
#include <exception>
#include <utility>
#include <stdexcept>
#include <thread>

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <png.h>

#include "../plot/handles.hpp"
#include "../plot/style.hpp"
#include "../plot/text.hpp"

namespace equibal::render {

namespace {

cairo_status_t append_to_string(void* closure, const unsigned char* data, unsigned int length) {
    static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
    return CAIRO_STATUS_SUCCESS;
}

void check(cairo_surface_t* surface, const char* what) {
    if (cairo_surface_status(surface) != CAIRO_STATUS_SUCCESS)
        throw std::runtime_error(std::string(what) + ": " + cairo_status_to_string(cairo_surface_status(surface)));
}

void check(cairo_t* cr, const Figure& figure) {
    if (cairo_status(cr) != CAIRO_STATUS_SUCCESS)
        throw std::runtime_error("drawing " + figure.name + ": " + cairo_status_to_string(cairo_status(cr)));
}

void draw_on(cairo_surface_t* surface, const Figure& figure, double scale, bool white) {
    const CairoPtr cr(cairo_create(surface));
    cairo_scale(cr.get(), scale, scale);
    if (white) set_background(cr.get());
    figure.draw(cr.get());
    check(cr.get(), figure);
}

// SOURCE_DATE_EPOCH (reproducible-builds.org) as a PDF date in UTC, or "" when it is not set or not usable
// (source_date_problem says why): decimal digits only, at most 253402300799 (9999-12-31T23:59:59Z), the
// last second a four-digit year can show. Beyond it gmtime gave "(2192048-1-0T5:30:'7Z)" (issue 14).
constexpr long long kLastFourDigitYearSecond = 253402300799;

std::string source_date() {
    if (!source_date_problem().empty()) return "";
    const char* epoch = std::getenv("SOURCE_DATE_EPOCH");
    if (epoch == nullptr || *epoch == '\0') return "";
    const std::time_t t = static_cast<std::time_t>(std::strtoll(epoch, nullptr, 10));
    std::tm utc{};
    if (gmtime_r(&t, &utc) == nullptr) return "";
    char buffer[32];
    std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &utc);
    return buffer;
}

// libpng reports errors by longjmp: the rows are written in a function that owns nothing that needs a
// destructor between setjmp and the jump.
struct PngSink {
    std::string bytes;
};

void png_append(png_structp png, png_bytep data, png_size_t length) {
    static_cast<PngSink*>(png_get_io_ptr(png))->bytes.append(reinterpret_cast<const char*>(data), length);
}

void png_flush(png_structp) {}

bool write_png(PngSink* sink, const std::vector<png_bytep>& rows, int width, int height, int dpi) {
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    if (png == nullptr) return false;
    png_infop info = png_create_info_struct(png);
    if (info == nullptr || setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, info != nullptr ? &info : nullptr);
        return false;
    }
    png_set_write_fn(png, sink, png_append, png_flush);
    // Line art on white: no row filter and zlib level 3 give files within 20 % of libpng's defaults (all
    // filters tried per row, level 6) at a fifth of the time, the largest part of writing the figures.
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_NONE);
    png_set_compression_level(png, 3);
    png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8, PNG_COLOR_TYPE_RGB,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    const auto per_metre = static_cast<png_uint_32>(std::lround(dpi / 0.0254));
    png_set_pHYs(png, info, per_metre, per_metre, PNG_RESOLUTION_METER);
    // The colours are sRGB (Cairo's): say so, with the matching gAMA and cHRM for readers without sRGB.
    png_set_sRGB_gAMA_and_cHRM(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
    png_set_rows(png, info, const_cast<png_bytepp>(rows.data()));
    png_write_png(png, info, PNG_TRANSFORM_IDENTITY, nullptr);
    png_destroy_write_struct(&png, &info);
    return true;
}

// Cairo names the groups of an SVG "surfaceN" after a process-wide counter, so the same figure gets other
// numbers after other drawings (or on another thread): number them 1, 2, ... in order of appearance.
std::string number_svg_surfaces(const std::string& svg, const std::string& prefix) {
    const std::string key = prefix + "-surface";
    std::vector<std::pair<std::string, std::string>> seen;  // old digits -> new digits
    std::string out;
    out.reserve(svg.size());
    std::size_t i = 0;
    while (true) {
        const std::size_t at = svg.find(key, i);
        if (at == std::string::npos) break;
        std::size_t end = at + key.size();
        while (end < svg.size() && svg[end] >= '0' && svg[end] <= '9') ++end;
        const std::string digits = svg.substr(at + key.size(), end - at - key.size());
        auto it = std::find_if(seen.begin(), seen.end(), [&](const auto& p) { return p.first == digits; });
        if (it == seen.end()) {
            seen.emplace_back(digits, std::to_string(seen.size() + 1));
            it = seen.end() - 1;
        }
        out.append(svg, i, at + key.size() - i);
        out.append(it->second);
        i = end;
    }
    out.append(svg, i, std::string::npos);
    return out;
}

}  // namespace

std::string source_date_for_pdf() { return source_date(); }

std::string source_date_problem() {
    const char* epoch = std::getenv("SOURCE_DATE_EPOCH");
    if (epoch == nullptr || *epoch == '\0') return "";
    const std::string_view text(epoch);
    const bool digits = text.size() <= 18 && std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
    if (!digits || std::strtoll(epoch, nullptr, 10) > kLastFourDigitYearSecond)
        return "SOURCE_DATE_EPOCH is not a number of seconds in [0, 253402300799] (up to 9999-12-31): the PDFs carry "
               "no date";
    return "";
}

void set_background(cairo_t* cr) {
    cairo_save(cr);
    cairo_set_source_rgb(cr, kBackgroundColour.r, kBackgroundColour.g, kBackgroundColour.b);
    cairo_paint(cr);
    cairo_restore(cr);
}

int pixels(double points, int dpi) { return static_cast<int>(std::lround(points / 72.0 * dpi)); }

std::string pdf_bytes(const Figure& figure, std::string_view creator) {
    require_fonts();
    std::string bytes;
    {
        const SurfacePtr surface(cairo_pdf_surface_create_for_stream(append_to_string, &bytes, figure.width_pt, figure.height_pt));
        check(surface.get(), "PDF surface");
        cairo_pdf_surface_restrict_to_version(surface.get(), CAIRO_PDF_VERSION_1_5);
        cairo_pdf_surface_set_metadata(surface.get(), CAIRO_PDF_METADATA_TITLE, figure.title.c_str());
        cairo_pdf_surface_set_metadata(surface.get(), CAIRO_PDF_METADATA_CREATOR, std::string(creator).c_str());
        // Cairo 1.16 writes the current time as CreationDate unless told a date: an empty one omits it.
        const std::string date = source_date();
        cairo_pdf_surface_set_metadata(surface.get(), CAIRO_PDF_METADATA_CREATE_DATE, date.c_str());
        if (!date.empty()) cairo_pdf_surface_set_metadata(surface.get(), CAIRO_PDF_METADATA_MOD_DATE, date.c_str());
        draw_on(surface.get(), figure, 1.0, false);
        cairo_surface_finish(surface.get());
        check(surface.get(), "PDF surface");
    }
    return bytes;
}

std::string prefix_svg_ids(std::string_view svg, std::string_view prefix) {
    const std::string p = std::string(prefix) + "-";
    std::string out;
    out.reserve(svg.size() + svg.size() / 20);
    // Attributes that define an id and the three ways cairo refers to one.
    static constexpr std::string_view kPatterns[] = {" id=\"", "href=\"#", "url(#"};
    std::size_t i = 0;
    while (i < svg.size()) {
        bool matched = false;
        for (std::string_view pattern : kPatterns) {
            if (svg.compare(i, pattern.size(), pattern) == 0) {
                out.append(pattern);
                out.append(p);
                i += pattern.size();
                matched = true;
                break;
            }
        }
        if (!matched) out.push_back(svg[i++]);
    }
    return out;
}

// The figure's title as the SVG's accessible name: role="img" and aria-labelledby on the root and a <title>
// first inside it. Its text is glyph outlines, so without these nothing in it can be read aloud or searched.
std::string with_accessible_name(std::string svg, const Figure& figure) {
    const std::size_t open = svg.find("<svg");
    const std::size_t close = open == std::string::npos ? std::string::npos : svg.find('>', open);
    if (close == std::string::npos) return svg;
    std::string title;
    for (char c : figure.title) {
        if (c == '&') title += "&amp;";
        else if (c == '<') title += "&lt;";
        else if (c == '>') title += "&gt;";
        else title += c;
    }
    const std::string id = figure.name + "-title";
    svg.insert(close + 1, "\n<title id=\"" + id + "\">" + title + "</title>");
    svg.insert(open + 4, " role=\"img\" aria-labelledby=\"" + id + "\"");
    return svg;
}

std::string svg_bytes(const Figure& figure, SvgMode mode) {
    require_fonts();
    std::string bytes;
    {
        const SurfacePtr surface(cairo_svg_surface_create_for_stream(append_to_string, &bytes, figure.width_pt, figure.height_pt));
        check(surface.get(), "SVG surface");
        cairo_svg_surface_restrict_to_version(surface.get(), CAIRO_SVG_VERSION_1_1);
        cairo_svg_surface_set_document_unit(surface.get(), CAIRO_SVG_UNIT_PT);
        draw_on(surface.get(), figure, 1.0, false);
        cairo_surface_finish(surface.get());
        check(surface.get(), "SVG surface");
    }
    std::string svg = with_accessible_name(number_svg_surfaces(prefix_svg_ids(bytes, figure.name), figure.name), figure);
    if (mode == SvgMode::Inline && svg.compare(0, 5, "<?xml") == 0) {
        std::size_t end = svg.find("?>");
        end = end == std::string::npos ? 0 : end + 2;
        while (end < svg.size() && (svg[end] == '\n' || svg[end] == '\r')) ++end;
        svg.erase(0, end);
    }
    return svg;
}

std::string png_bytes(const Figure& figure, int dpi) {
    require_fonts();
    const int width = pixels(figure.width_pt, dpi), height = pixels(figure.height_pt, dpi);
    const SurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height));
    check(surface.get(), "image surface");
    draw_on(surface.get(), figure, dpi / 72.0, true);
    cairo_surface_flush(surface.get());

    // Cairo's RGB24 is one native-endian 32-bit word per pixel, 0x00RRGGBB: repack as 8-bit RGB rows.
    const unsigned char* data = cairo_image_surface_get_data(surface.get());
    const int stride = cairo_image_surface_get_stride(surface.get());
    std::vector<unsigned char> rgb(static_cast<std::size_t>(width) * height * 3);
    std::vector<png_bytep> rows(static_cast<std::size_t>(height));
    for (int y = 0; y < height; ++y) {
        const auto* in = reinterpret_cast<const std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
        unsigned char* out = rgb.data() + static_cast<std::size_t>(y) * width * 3;
        for (int x = 0; x < width; ++x) {
            out[3 * x + 0] = static_cast<unsigned char>((in[x] >> 16) & 0xFF);
            out[3 * x + 1] = static_cast<unsigned char>((in[x] >> 8) & 0xFF);
            out[3 * x + 2] = static_cast<unsigned char>(in[x] & 0xFF);
        }
        rows[static_cast<std::size_t>(y)] = out;
    }
    PngSink sink;
    if (!write_png(&sink, rows, width, height, dpi)) throw std::runtime_error("writing " + figure.name + ".png failed");
    return std::move(sink.bytes);
}

bool parse_formats(std::string_view list, Formats& formats, std::string& problem) {
    formats = {false, false, false};
    std::size_t start = 0;
    while (start <= list.size()) {
        const std::size_t comma = std::min(list.find(',', start), list.size());
        const std::string_view item = list.substr(start, comma - start);
        bool* flag = item == "pdf" ? &formats.pdf : item == "svg" ? &formats.svg : item == "png" ? &formats.png : nullptr;
        if (flag == nullptr) {
            problem.clear();
            if (item.empty()) {
                problem.append("an empty entry");
            } else {
                problem.push_back('"');
                problem.append(item);
                problem.append("\" is not one of pdf, svg, png");
            }
            return false;
        }
        *flag = true;
        start = comma + 1;
    }
    return true;
}

std::vector<std::string> file_names(const std::vector<std::string_view>& stems, const Formats& formats) {
    std::vector<std::string> names;
    for (std::string_view stem : stems)
        for (const auto& [wanted, extension] : {std::pair{formats.pdf, ".pdf"}, {formats.svg, ".svg"}, {formats.png, ".png"}})
            if (wanted) names.push_back(std::string(stem) + extension);
    return names;
}

std::vector<RenderedFile> render_all(const std::vector<Figure>& figures, const Formats& formats, int dpi,
                                     std::string_view creator, int threads) {
    require_fonts();  // once, before any thread: a missing font is one clear error
    struct Job {
        const Figure* figure;
        const char* extension;
    };
    std::vector<Job> jobs;
    for (const Figure& f : figures) {
        if (formats.pdf) jobs.push_back({&f, "pdf"});
        if (formats.svg) jobs.push_back({&f, "svg"});
        if (formats.png) jobs.push_back({&f, "png"});
    }
    std::vector<RenderedFile> files(jobs.size());
    std::vector<std::exception_ptr> errors(jobs.size());
    std::atomic<std::size_t> next{0};
    auto work = [&] {
        for (std::size_t i = next++; i < jobs.size(); i = next++) {
            try {
                const Job& job = jobs[i];
                const std::string ext = job.extension;
                files[i].name = job.figure->name + "." + ext;
                files[i].content = ext == "pdf"   ? pdf_bytes(*job.figure, creator)
                                   : ext == "svg" ? svg_bytes(*job.figure, SvgMode::File)
                                                  : png_bytes(*job.figure, dpi);
            } catch (...) {
                errors[i] = std::current_exception();
            }
        }
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < std::max(threads, 1); ++t) pool.emplace_back(work);
    work();
    for (std::thread& t : pool) t.join();
    for (const std::exception_ptr& e : errors)
        if (e) std::rethrow_exception(e);
    return files;
}

cairo_surface_t* record(const Figure& figure) {
    const cairo_rectangle_t extents{0, 0, figure.width_pt, figure.height_pt};
    SurfacePtr surface(cairo_recording_surface_create(CAIRO_CONTENT_COLOR_ALPHA, &extents));
    check(surface.get(), "recording surface");
    draw_on(surface.get(), figure, 1.0, false);
    return surface.release();
}

}  // namespace equibal::render
