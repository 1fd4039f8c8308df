#pragma once
// Drawing primitives of report.pdf's pages and formulas (Cairo): a colour, a filled box, a rule.
#include <cairo.h>

#include "../plot/style.hpp"

namespace equibal::render {

inline constexpr Colour kRuleColour{0.13, 0.13, 0.13};

inline void set_colour(cairo_t* cr, const Colour& c) { cairo_set_source_rgb(cr, c.r, c.g, c.b); }

inline void fill_rect(cairo_t* cr, double x, double y, double w, double h, const Colour& c) {
    cairo_save(cr);
    set_colour(cr, c);
    cairo_rectangle(cr, x, y, w, h);
    cairo_fill(cr);
    cairo_restore(cr);
}

inline void hline(cairo_t* cr, double x0, double x1, double y, double width, const Colour& c = kRuleColour) {
    cairo_save(cr);
    set_colour(cr, c);
    cairo_set_line_width(cr, width);
    cairo_move_to(cr, x0, y);
    cairo_line_to(cr, x1, y);
    cairo_stroke(cr);
    cairo_restore(cr);
}

}  // namespace equibal::render
