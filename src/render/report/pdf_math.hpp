#pragma once
// Display equations, laid out from the formula tree in the manner of TeX's display style (simplified):
// scripts at 70 %, fractions on the axis, sums with limits above and below, stretched fences drawn.
#include <functional>

#include <cairo.h>

#include "report_text.hpp"

namespace equibal::render {

// A laid-out formula: its extent about the baseline and how to draw it.
struct MathBox {
    double width = 0.0, ascent = 0.0, descent = 0.0;
    double ink_top = 0.0;  // where an accent goes: the top of the letters' ink above the baseline
    bool italic = false;   // a slanted letter: its accent and superscript sit a little to the right
    std::function<void(cairo_t*, double x, double baseline)> draw;
};

// A display equation laid out at `size` points, at the top level of the formula (scripts are smaller).
MathBox layout_display_math(cairo_t* cr, const Math& formula, double size);

}  // namespace equibal::render
