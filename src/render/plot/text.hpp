#pragma once
// Text on any Cairo surface, set by Pango (never Cairo's toy text API), in the project's font (style.hpp).
//
// Sizes are points on the page whatever the surface: the Pango context's resolution is 72 dpi and hint
// metrics are off, so a label lays out the same in a PDF, an SVG and a 300 dpi PNG (whose CTM is scaled).
//
// Markup is Pango markup plus two shorthands that keep labels short and size-independent:
// `_{sh}` is a subscript and `^{3}` a superscript, both at kSubscriptScale of the text's size. Pango's own
// <sub>/<sup> are not used: under a scaled CTM (the PNG's 300/72) Pango 1.50 renders them at the square
// of their scale.
#include <stdexcept>
#include <string>
#include <string_view>

#include <cairo.h>

#include "style.hpp"

namespace equibal::render {

// The font does not resolve (fontconfig silently substitutes another family): figures would be set in
// the wrong font. The message names the family, what fontconfig gave instead, and the package to install.
class FontError : public std::runtime_error {
public:
    explicit FontError(const std::string& message) : std::runtime_error(message) {}
};

// The family fontconfig (through Pango) actually gives for `family`, e.g. "DejaVu Sans" for a family
// that is not installed.
std::string resolved_family(std::string_view family);

// Checks that Latin Modern Roman and Latin Modern Math resolve to themselves and that the math font has
// the Greek letters we take from it; throws FontError otherwise. Cheap after the first call.
void require_fonts();

enum class HAlign { Left, Centre, Right };
// Top and Bottom: of the line's logical box; Baseline: of the first line; Middle: half the height of a
// digit above the baseline, so that numbers centre visually on a tick.
enum class VAlign { Top, Middle, Baseline, Bottom };
enum class TextFormat { Markup, Plain };

struct TextStyle {
    double size = kLabelSize;  // [pt]
    HAlign h = HAlign::Left;
    VAlign v = VAlign::Baseline;
    TextFormat format = TextFormat::Markup;
    Colour colour = kTextColour;
    double angle = 0.0;  // [rad], counter-clockwise on the page (pi/2: a y-axis label reading upwards)
    // Paragraphs (the PDF report): above 0, lines break between words to fit this width [pt], `h` aligns
    // each line within it, and the box is this wide with its left edge at the anchor.
    double wrap_width = 0.0;
    double line_spacing = 0.0;  // baseline distance as a multiple of the font's; 0 keeps the font's own
};

// A text's logical box relative to its anchor point (before rotation) [pt].
struct TextBox {
    double left, top, width, height;
};

// The box `text` takes when drawn anchored at (0, 0) with `style` (rotation ignored).
TextBox measure_text(cairo_t* cr, std::string_view text, const TextStyle& style);

// The box the ink of `text` covers, relative to the same anchor as measure_text's (rotation ignored): for
// placing a glyph by what it draws (a display-size sum sign on the formula's axis).
TextBox measure_ink(cairo_t* cr, std::string_view text, const TextStyle& style);

// Draws `text` with its anchor at (x, y) in user space; returns its box relative to the anchor (unrotated).
TextBox draw_text(cairo_t* cr, std::string_view text, double x, double y, const TextStyle& style);

// The Pango markup that `text` stands for at `size` (the shorthands expanded); exposed for tests.
std::string expand_markup(std::string_view text, double size);

// `text` with <, > and & escaped, for putting user strings into markup.
std::string escape_markup(std::string_view text);

// A name from the input (a joint, a point, a link) as markup: up to its first underscore as it is, the rest as
// a subscript, so that a compound hinge "B_coupler" (the point B between the coupler and another link) reads B
// with "coupler" under it and a slide "P_ram" P with "ram"; a name without an underscore as it is. `italic`
// sets the part before the underscore in italics (a point's letter on a drawing). Escaped, braces included
// (they would open or close a subscript).
std::string name_markup(std::string_view name, bool italic = false);

}  // namespace equibal::render
