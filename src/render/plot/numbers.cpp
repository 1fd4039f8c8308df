#include "numbers.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "style.hpp"

namespace equibal::render {

namespace {

std::string with_minus_sign(const std::string& s) {
    std::string out;
    for (char c : s) out += c == '-' ? std::string(kMinus) : std::string(1, c);
    return out;
}

// |percent| truncated to two decimals, as digits: "65.93". A percentage a few ulps below a hundredth
// (65.93 is 65.929999... in binary) counts as that hundredth, except at 100: below 100 never prints as 100.
std::string truncated_percent(double percent) {
    const double hundredths = std::abs(percent) * 100.0;
    double digits = std::floor(hundredths);
    if (digits + 1.0 - hundredths < 1e-9 && (digits + 1.0 < 10000.0 || std::abs(percent) >= 100.0)) digits += 1.0;
    return fmt::format("{:.2f}", digits / 100.0);
}

}  // namespace

std::string fixed(double value, int decimals) {
    std::string s = fmt::format("{:.{}f}", value, decimals);
    if (s.find_first_not_of("-0.") == std::string::npos && s[0] == '-') s.erase(0, 1);  // no "-0.000"
    return with_minus_sign(s);
}

SignificantParts significant_parts(double value, int digits) {
    if (value == 0.0 || !std::isfinite(value)) return {value == 0.0 ? "0" : fmt::format("{}", value), 0};
    const double magnitude = std::abs(value);
    if (magnitude >= 1e-3 && magnitude < 1e6) {
        // %g turns to an exponent once the integer part has more digits than the precision: keep them all.
        const int integer_digits = static_cast<int>(std::floor(std::log10(magnitude))) + 1;
        const std::string plain = fmt::format("{:.{}g}", value, std::max(digits, integer_digits));
        // Rounding up to 1e6 (999999.7) or, below 1e-3, still in %g's exponent range: as a power of ten.
        if (plain.find('e') == std::string::npos) return {with_minus_sign(plain), 0};
    }
    int exponent = static_cast<int>(std::floor(std::log10(magnitude)));
    std::string m = fmt::format("{:.{}g}", value / std::pow(10.0, exponent), std::max(digits - 4, 2));
    if (m == "10" || m == "-10") {  // rounding carried into the next power
        ++exponent;
        m = value < 0 ? "-1" : "1";
    }
    return {with_minus_sign(m), exponent};
}

std::string significant_text(double value, int digits) {
    const SignificantParts p = significant_parts(value, digits);
    return p.exponent == 0 ? p.mantissa : p.mantissa + "e" + with_minus_sign(std::to_string(p.exponent));
}

std::string power_of_ten_markup(int exponent) { return "\u00D710^{" + with_minus_sign(std::to_string(exponent)) + "}"; }

std::string significant_markup(double value, int digits) {
    const SignificantParts p = significant_parts(value, digits);
    return p.exponent == 0 ? p.mantissa : p.mantissa + power_of_ten_markup(p.exponent);
}

std::string unsigned_percent(double percent) { return truncated_percent(percent) + std::string(kThinSpace) + "%"; }

std::string signed_percent(double percent) {
    const std::string digits = truncated_percent(percent);
    const bool zero = digits == "0.00";
    return std::string(zero ? "" : percent < 0 ? kMinus : "+") + digits + std::string(kThinSpace) + "%";
}

std::string change_cell_text(const Change& change) {
    if (change.trend == Trend::Unchanged) return "unchanged";
    if (std::isnan(change.percent)) return "from zero";
    return signed_percent(change.percent);
}

ChangeWords change_words(const Change& change) {
    switch (change.trend) {
        case Trend::Fall: return {"reduced", "by " + unsigned_percent(change.percent)};
        case Trend::Rise:
            return {"increased", std::isnan(change.percent) ? "from zero" : "by " + unsigned_percent(change.percent)};
        case Trend::Unchanged: break;
    }
    return {"unchanged", ""};
}

std::string ascii(const std::string& text) {
    std::string out;
    for (std::size_t i = 0; i < text.size();) {
        if (text.compare(i, kMinus.size(), kMinus) == 0) out += '-', i += kMinus.size();
        else if (text.compare(i, kThinSpace.size(), kThinSpace) == 0) out += ' ', i += kThinSpace.size();
        else out += text[i++];
    }
    return out;
}

}  // namespace equibal::render
