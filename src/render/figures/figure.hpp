#pragma once
// A figure: a name, a physical size and a function that draws it onto any cairo_t whose user space is
// points with the origin at the page's top-left. The same figure becomes a PDF, an SVG or a PNG here, and
// a page of the PDF report (a recording surface) or an inline SVG of the HTML report elsewhere.
//
// Writers return the file's bytes; callers write them (io::write_files, all or nothing). Output is a
// function of the figure alone: no timestamps, so the same input gives byte-identical files.
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include <cairo.h>

namespace equibal::render {

struct Figure {
    std::string name;   // the file's stem and the SVG id prefix: "fig3", "fig3a_torque", ...
    std::string title;  // the PDF's title: "Shaking torque, initial and balanced"
    double width_pt = 0, height_pt = 0;
    std::function<void(cairo_t*)> draw;  // paints nothing under the figure: the page stays transparent
};

// PDF 1.5 with embedded font subsets, the title and the creator ("equibal <version>") as metadata, and a
// creation date only when SOURCE_DATE_EPOCH is set (then that date), so that the bytes depend on the
// figure alone.
std::string pdf_bytes(const Figure& figure, std::string_view creator);

enum class SvgMode {
    File,    // a standalone file, with its XML declaration
    Inline,  // for an HTML page: no XML declaration
};
// SVG in points (width="...pt"); every id (cairo's glyph0-1, clip1, ...) and every reference to one gets
// the prefix "<figure.name>-", so that several figures can be inlined in one page.
std::string svg_bytes(const Figure& figure, SvgMode mode = SvgMode::File);

// PNG at `dpi` on a white background, RGB, written with libpng so that its pHYs chunk says `dpi`. Its width
// in pixels is round(width_pt / 72 * dpi).
std::string png_bytes(const Figure& figure, int dpi);

// The PNG's pixel size at `dpi`.
int pixels(double points, int dpi);

// Draws `figure` into a recording surface and returns it (for replaying into a report's pages).
cairo_surface_t* record(const Figure& figure);  // the caller owns the surface (cairo_surface_destroy)

// The file formats to write and a parser for "--format pdf,svg,png".
struct Formats {
    bool pdf = true, svg = true, png = true;
};
// nullopt-like failure: returns false and names the bad entry in `problem` ("gif" is not a format).
bool parse_formats(std::string_view list, Formats& formats, std::string& problem);

// The files render_all writes for figures named `stems` ("fig3" -> "fig3.pdf", "fig3.svg", "fig3.png"), in
// its order: known before anything is drawn, for the output folder's check before the work.
std::vector<std::string> file_names(const std::vector<std::string_view>& stems, const Formats& formats);

struct RenderedFile {
    std::string name;  // "fig3.pdf"
    std::string content;
};
// Every figure in every format, on `threads` threads (Cairo, Pango and fontconfig are used with one
// context per thread); the files in the order figure by figure, pdf, svg, png. The bytes do not depend on
// the number of threads.
std::vector<RenderedFile> render_all(const std::vector<Figure>& figures, const Formats& formats, int dpi,
                                     std::string_view creator, int threads = 2);

// SOURCE_DATE_EPOCH as a PDF date ("2026-12-16T10:00:00Z"), or "" when it is not set: PDFs carry a
// creation date only then, so that the same input gives the same bytes (the PDF report uses it too).
std::string source_date_for_pdf();
// Why SOURCE_DATE_EPOCH is set but not used (not digits, past the year 9999), or "" (unset, or usable): the
// command line warns with it once.
std::string source_date_problem();

// Paints the page white (kBackgroundColour), as the PNG writer does before drawing.
void set_background(cairo_t* cr);

// Prefixes every id="..." and reference to one (href="#...", url(#...)) in an SVG document; exposed for
// tests.
std::string prefix_svg_ids(std::string_view svg, std::string_view prefix);

}  // namespace equibal::render
