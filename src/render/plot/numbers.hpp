#pragma once
// One way to print a number, for every output: solve's table, the figures, fig3.tex, the animation's
// titles and both reports. The same quantity prints the same everywhere.
//
// - Percentages have two decimals, truncated toward zero, never rounded: 99.999 % prints as 99.99 %, not
//   as 100 %, and no change prints larger than it is. A change below 0.01 % prints as 0.00 % and is called
//   "unchanged" (core/values.hpp, Trend).
// - Other values have significant digits; between 1e-3 and 1e6 in plain digits (every integer digit kept),
//   beyond as a mantissa and a power of ten.
// - A real minus sign (U+2212), never "-0".
// The summary (core/summary.hpp) decides what is rounding, a fall, a rise or no change; this module only
// writes it.
#include <string>

#include "core/values.hpp"

namespace equibal::render {

// "0.25", "−3.10", no "−0.00".
std::string fixed(double value, int decimals);

// `value` with `digits` significant digits, split for a writer that sets the power of ten itself (as a
// superscript): exponent == 0 and mantissa "134.602" for plain digits, or mantissa "1.99", exponent -13.
struct SignificantParts {
    std::string mantissa;
    int exponent = 0;  // 0: no power of ten
};
SignificantParts significant_parts(double value, int digits = 6);
// The design variables' digits (Table 2 and `equibal solve`'s table): nine significant, so that no
// number has more than 12 digits (at most three zeros after the point before them, a power of ten beyond).
inline constexpr int kDesignDigits = 9;

// As plain text: "134.602", "1.99e−13".
std::string significant_text(double value, int digits = 6);
// As the text layer's markup (text.hpp), for the figures and the animation: "134.602", "1.99×10^{−13}".
std::string significant_markup(double value, int digits = 6);
// "×10^{−13}" (markup): the power of ten of significant_markup and of an axis's exponent.
std::string power_of_ten_markup(int exponent);

// "65.93 %" (thin space): the magnitude, truncated to two decimals.
std::string unsigned_percent(double percent);
// "−65.93 %", "+61.15 %", "0.00 %": signed, truncated to two decimals.
std::string signed_percent(double percent);

// A change as a table cell: "−65.93 %", "+61.15 %", "unchanged", or "from zero" (a rise from rounding).
std::string change_cell_text(const Change& change);

// A change in words, split in two so that a figure can set it on two lines: {"reduced", "by 65.93 %"},
// {"increased", "by 61.15 %"}, {"increased", "from zero"} (a rise from rounding), {"unchanged", ""}.
struct ChangeWords {
    std::string verb;
    std::string amount;
    std::string phrase() const { return amount.empty() ? verb : verb + " " + amount; }
};
ChangeWords change_words(const Change& change);

// The text in ASCII for a terminal, where column widths count bytes: "-" for the minus sign, a space for
// the thin space.
std::string ascii(const std::string& text);

}  // namespace equibal::render
