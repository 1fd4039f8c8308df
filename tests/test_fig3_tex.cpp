// fig3.tex typeset by pdflatex (TeX Live's pgfplots, which .ci/install installs; without it these tests are
// reported as skipped, and fail under CI=true): the twin of fig3.pdf. Its page is fig3.pdf's size within
// 0.5 mm for every preset, its tick labels are fig3.pdf's, it fits a figure* of a two-column page with no
// overfull box, and its curves are where fig3.pdf draws them (both rendered by pdftoppm, the curves' pixels
// compared column by column in each panel).
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <regex>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "io/results.hpp"
#include "render/figures/figures.hpp"
#include "render/plot/numbers.hpp"
#include "report_support.hpp"
#include "support.hpp"

using namespace equibal;
using namespace equibal::render;
namespace fs = std::filesystem;
using equibal::test::read_bytes;
using equibal::test::ScratchFolder;
using equibal::test::write_bytes;

namespace {

constexpr double kMillimetre = 72.0 / 25.4;  // [pt]

#define REQUIRE_PGFPLOTS()                                                                                        \
    do {                                                                                                          \
        if (!test::on_path("pdflatex") || !test::on_path("kpsewhich") || !test::on_path("pdftoppm") ||           \
            std::system("kpsewhich pgfplots.sty > /dev/null 2>&1") != 0)                                          \
            EQUIBAL_SKIP("pdflatex with pgfplots is not installed: bash .ci/install installs it (Debian packages " \
                         "texlive-latex-base, texlive-latex-recommended, texlive-pictures)");                     \
    } while (false)

const Solution& solution() { return test::paper_case().solution; }

// Writes fig3.tex, curves.csv and fig3.pdf for `preset` into `folder`.
void write_figure_files(const ScratchFolder& folder, const SizePreset& preset) {
    write_bytes(folder.path() / "fig3.tex", fig3_tex(solution(), preset));
    write_bytes(folder.path() / "curves.csv", io::curves_csv(solution()));
    write_bytes(folder.path() / "fig3.pdf", pdf_bytes(fig3_figure(solution(), preset), "equibal test"));
}

struct TexRun {
    int exit_code;
    std::string log;
};

TexRun pdflatex(const ScratchFolder& folder, const std::string& stem, const std::string& source,
              const std::string& engine = "pdflatex") {
    write_bytes(folder.path() / (stem + ".tex"), source);
    const test::ProgramRun r =
        folder.shell("timeout 120 " + engine + " -interaction=nonstopmode -halt-on-error '" + stem + ".tex'");
    return {r.exit_code, read_bytes(folder.path() / (stem + ".log"))};
}

// A page exactly as large as what fig3.tex typesets.
const std::string kStandalone = R"(\documentclass{article}
\usepackage{pgfplots}\pgfplotsset{compat=1.16}
\begin{document}
\setbox0=\hbox{\input{fig3.tex}}
\typeout{EQUIBAL-BOX \the\wd0\space\the\ht0\space\the\dp0}
\ifdefined\pdfpagewidth \pdfpagewidth=\wd0 \pdfpageheight=\dimexpr\ht0+\dp0\relax
\else \pagewidth=\wd0 \pageheight=\dimexpr\ht0+\dp0\relax \fi
\hoffset=-1in \voffset=-1in
\shipout\box0
\end{document}
)";

// The first page's size [pt] by pdfinfo.
std::pair<double, double> page_size(const ScratchFolder& folder, const std::string& pdf) {
    const test::ProgramRun r = folder.shell("pdfinfo '" + pdf + "'");
    std::smatch m;
    REQUIRE(std::regex_search(r.out, m, std::regex(R"(Page size:\s+([0-9.]+) x ([0-9.]+) pts)")));
    return {std::stod(m[1]), std::stod(m[2])};
}

// The numbers a PDF's text holds (tick labels), as pdftotext reads them, U+2212 and '-' alike.
std::vector<std::string> numbers_in(const ScratchFolder& folder, const std::string& pdf) {
    const test::ProgramRun r = folder.shell("pdftotext -raw '" + pdf + "' -");
    std::string text = r.out;
    for (std::size_t at; (at = text.find("\u2212")) != std::string::npos;) text.replace(at, 3, "-");
    std::vector<std::string> numbers;
    const std::regex number(R"((^|[\s(])(-?[0-9][0-9,.]*)(?=\s|$))");
    for (auto it = std::sregex_iterator(text.begin(), text.end(), number); it != std::sregex_iterator(); ++it)
        numbers.push_back((*it)[2]);
    std::sort(numbers.begin(), numbers.end());
    return numbers;
}

std::string tex_number_mm(double millimetres) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.1f", millimetres);
    return buffer;
}

using ImagePtr = std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)>;

ImagePtr render_png(const ScratchFolder& folder, const std::string& pdf, int dpi, const std::string& stem) {
    const test::ProgramRun r =
        folder.shell("pdftoppm -r " + std::to_string(dpi) + " -png -singlefile '" + pdf + "' '" + stem + "'");
    REQUIRE(r.exit_code == 0);
    ImagePtr image(cairo_image_surface_create_from_png((folder.path() / (stem + ".png")).c_str()), &cairo_surface_destroy);
    REQUIRE(cairo_surface_status(image.get()) == CAIRO_STATUS_SUCCESS);
    return image;
}

// Per pixel column of `box` [pt], the mean row of the pixels close to `colour` (NAN where there are none).
std::vector<double> curve_rows(cairo_surface_t* image, const Rect& box, double px_per_pt, const Colour& colour) {
    const int w = cairo_image_surface_get_width(image), h = cairo_image_surface_get_height(image);
    const int stride = cairo_image_surface_get_stride(image);
    const unsigned char* data = cairo_image_surface_get_data(image);
    const int x0 = static_cast<int>(std::ceil(box.x * px_per_pt)) + 2, x1 = static_cast<int>(box.right() * px_per_pt) - 2;
    const int y0 = static_cast<int>(std::ceil(box.y * px_per_pt)) + 2, y1 = static_cast<int>(box.bottom() * px_per_pt) - 2;
    const int cr = static_cast<int>(colour.r * 255), cg = static_cast<int>(colour.g * 255), cb = static_cast<int>(colour.b * 255);
    std::vector<double> rows;
    for (int x = std::max(x0, 0); x <= std::min(x1, w - 1); ++x) {
        double sum = 0;
        int n = 0;
        for (int y = std::max(y0, 0); y <= std::min(y1, h - 1); ++y) {
            const auto pixel = reinterpret_cast<const std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride)[x];
            const int r = (pixel >> 16) & 0xFF, g = (pixel >> 8) & 0xFF, b = pixel & 0xFF;
            if (std::abs(r - cr) + std::abs(g - cg) + std::abs(b - cb) < 90) sum += y, ++n;
        }
        rows.push_back(n > 0 ? sum / n : NAN);
    }
    return rows;
}

struct Agreement {
    std::size_t compared = 0, columns = 0;
    double median = 0, p95 = 0;  // |row difference| [px]
};

Agreement agreement(const std::vector<double>& a, const std::vector<double>& b) {
    Agreement out;
    out.columns = std::min(a.size(), b.size());
    std::vector<double> d;
    for (std::size_t i = 0; i < out.columns; ++i)
        if (std::isfinite(a[i]) && std::isfinite(b[i])) d.push_back(std::abs(a[i] - b[i]));
    out.compared = d.size();
    if (d.empty()) return out;
    std::sort(d.begin(), d.end());
    out.median = d[d.size() / 2];
    out.p95 = d[std::min(d.size() - 1, d.size() * 95 / 100)];
    return out;
}

// Where fig3 draws its panels' axes [pt].
std::vector<Frame> fig3_frames(const SizePreset& preset) {
    PlotRecorder recorder;
    cairo_surface_destroy(record(fig3_figure(solution(), preset)));
    std::vector<Frame> frames;
    for (const DrawnPlot& p : recorder.plots()) frames.push_back(p.frame);
    return frames;
}

}  // namespace

TEST_CASE("fig3.tex typesets at fig3.pdf's size for every preset, with fig3.pdf's tick labels", "[fig3tex][figures]") {
    REQUIRE_PGFPLOTS();
    for (const SizePreset& preset : kSizePresets) {
        INFO("preset " << preset.name);
        ScratchFolder folder("fig3tex-size");
        write_figure_files(folder, preset);
        const TexRun run = pdflatex(folder, "standalone", kStandalone);
        INFO(run.log.substr(run.log.size() > 3000 ? run.log.size() - 3000 : 0));
        REQUIRE(run.exit_code == 0);
        const auto [tex_w, tex_h] = page_size(folder, "standalone.pdf");
        const auto [pdf_w, pdf_h] = page_size(folder, "fig3.pdf");
        CHECK(pdf_w == Approx(mm(preset.double_column_mm)).margin(0.5));
        CHECK(std::abs(tex_w - pdf_w) <= 0.5 * kMillimetre);
        CHECK(std::abs(tex_h - pdf_h) <= 0.5 * kMillimetre);
        // The same tick labels (and the notes' percentages), printed alike: no thousands separators.
        const std::vector<std::string> tex_numbers = numbers_in(folder, "standalone.pdf");
        CHECK(tex_numbers.size() >= 20);
        CHECK(tex_numbers == numbers_in(folder, "fig3.pdf"));
        for (const std::string& n : tex_numbers) CHECK(n.find(',') == std::string::npos);
        // LuaLaTeX typesets it alike (texlive-latex-base has it too).
        if (std::string_view(preset.name) == "springer" && test::on_path("lualatex")) {
            const TexRun lua = pdflatex(folder, "lua", kStandalone, "lualatex");
            INFO(lua.log.substr(lua.log.size() > 3000 ? lua.log.size() - 3000 : 0));
            REQUIRE(lua.exit_code == 0);
            const auto [lua_w, lua_h] = page_size(folder, "lua.pdf");
            CHECK(std::abs(lua_w - pdf_w) <= 0.5 * kMillimetre);
            CHECK(std::abs(lua_h - pdf_h) <= 0.5 * kMillimetre);
            CHECK(numbers_in(folder, "lua.pdf") == tex_numbers);
        }
    }
}

TEST_CASE("fig3.tex fits a figure* of a two-column page with no overfull box", "[fig3tex][figures]") {
    REQUIRE_PGFPLOTS();
    for (const SizePreset& preset : kSizePresets) {
        if (std::string_view(preset.name) == "slide") continue;  // a Beamer slide, not a two-column page
        INFO("preset " << preset.name);
        ScratchFolder folder("fig3tex-article");
        write_figure_files(folder, preset);
        // article in two columns on a page whose text is the preset's full width, as the journal's.
        const std::string source = R"(\documentclass[twocolumn,10pt]{article}
\usepackage[a4paper,textwidth=)" + tex_number_mm(preset.double_column_mm) +
                                   R"(mm,columnsep=6mm]{geometry}
\usepackage{pgfplots}\pgfplotsset{compat=1.16}
\begin{document}
Text before the figure.
\begin{figure*}
  \centering
  \input{fig3.tex}
  \caption{Comparison between the initial and the balanced mechanism: (a) shaking torque,
           (b) x-component and (c) y-component of the shaking force.}
\end{figure*}
Text after the figure.
\end{document}
)";
        const TexRun run = pdflatex(folder, "paper", source);
        INFO(run.log.substr(run.log.size() > 3000 ? run.log.size() - 3000 : 0));
        REQUIRE(run.exit_code == 0);
        CHECK(run.log.find("Overfull") == std::string::npos);
        CHECK(run.log.find("Underfull \\hbox") == std::string::npos);
        CHECK(run.log.find("LaTeX Warning: Float too large") == std::string::npos);
    }
    // svjour3 (Springer's class) is not in Debian's TeX Live: checked where it is installed.
    if (std::system("kpsewhich svjour3.cls > /dev/null 2>&1") == 0) {
        ScratchFolder folder("fig3tex-svjour3");
        write_figure_files(folder, kDefaultPreset);
        const std::string source = R"(\documentclass[twocolumn]{svjour3}
\usepackage{pgfplots}\pgfplotsset{compat=1.16}
\begin{document}
Text before the figure.
\begin{figure*}
  \centering
  \input{fig3.tex}
  \caption{Comparison between the initial and the balanced mechanism.}
\end{figure*}
Text after the figure.
\end{document}
)";
        const TexRun run = pdflatex(folder, "springer", source);
        INFO(run.log.substr(run.log.size() > 3000 ? run.log.size() - 3000 : 0));
        REQUIRE(run.exit_code == 0);
        CHECK(run.log.find("Overfull") == std::string::npos);
    } else {
        WARN("svjour3.cls is not installed (Debian's TeX Live has no Springer class): the figure* in svjour3 is not compiled here");
    }
}

TEST_CASE("fig3.tex draws its curves where fig3.pdf draws them", "[fig3tex][figures]") {
    REQUIRE_PGFPLOTS();
    for (const SizePreset& preset : {kSizePresets[0], kSizePresets[3]}) {  // springer, and slide's other text sizes
        INFO("preset " << preset.name);
        ScratchFolder folder("fig3tex-curves");
        write_figure_files(folder, preset);
        REQUIRE(pdflatex(folder, "standalone", kStandalone).exit_code == 0);
        constexpr int kDpi = 150;
        const double px_per_pt = kDpi / 72.0;
        const ImagePtr tex = render_png(folder, "standalone.pdf", kDpi, "tex");
        const ImagePtr pdf = render_png(folder, "fig3.pdf", kDpi, "pdf");
        CHECK(std::abs(cairo_image_surface_get_width(tex.get()) - cairo_image_surface_get_width(pdf.get())) <= 2);
        CHECK(std::abs(cairo_image_surface_get_height(tex.get()) - cairo_image_surface_get_height(pdf.get())) <= 2);
        const std::vector<Frame> frames = fig3_frames(preset);
        REQUIRE(frames.size() == 3);
        for (std::size_t k = 0; k < 3; ++k) {
            INFO("panel " << k);
            for (const bool balanced : {true, false}) {
                const Colour colour = balanced ? kBalancedColour : kInitialColour;
                INFO((balanced ? "balanced" : "initial") << " curve");
                const auto in_tex = curve_rows(tex.get(), frames[k].box, px_per_pt, colour);
                const auto in_pdf = curve_rows(pdf.get(), frames[k].box, px_per_pt, colour);
                const Agreement a = agreement(in_tex, in_pdf);
                INFO("compared " << a.compared << " of " << a.columns << " columns; median " << a.median << " px, 95th percentile " << a.p95 << " px");
                // The solid curve is in nearly every column; the dashed one in about two thirds of them.
                CHECK(a.compared >= (balanced ? 0.9 : 0.4) * a.columns);
                CHECK(a.median <= 1.0);
                CHECK(a.p95 <= 3.0);
            }
            // The measure tells curves apart: fig3.tex's initial curve is not where fig3.pdf's balanced one is.
            const Agreement other = agreement(curve_rows(tex.get(), frames[k].box, px_per_pt, kInitialColour),
                                              curve_rows(pdf.get(), frames[k].box, px_per_pt, kBalancedColour));
            CHECK(other.median > 5.0);
        }
    }
}
