#include "options.hpp"

#include <cstdlib>
#include <cmath>
#include <limits>
#include <system_error>

#include <fmt/format.h>

#include "io/mechanism_file.hpp"
#include "io/messages.hpp"

namespace equibal::cli {

namespace {

bool is_digit(char c) { return c >= '0' && c <= '9'; }

[[noreturn]] void refuse(std::string_view option, std::string_view takes, std::string_view text) {
    if (text.empty()) throw io::InputError(fmt::format("{}: must not be an empty argument ({})", option, takes));
    throw io::InputError(fmt::format("{}: must be {}, got \"{}\"", option, takes, io::escaped(text)));
}

// Decimal digits without a leading zero, read into an unsigned 64-bit number; false if they are not that
// or do not fit (so nothing wraps).
bool read_digits(std::string_view text, std::uint64_t& value) {
    if (text.empty() || (text.size() > 1 && text[0] == '0')) return false;
    value = 0;
    for (char c : text) {
        if (!is_digit(c)) return false;
        const auto digit = static_cast<std::uint64_t>(c - '0');
        if (value > (std::numeric_limits<std::uint64_t>::max() - digit) / 10) return false;
        value = value * 10 + digit;
    }
    return true;
}

// Whether `text` is a plain decimal number: digits, an optional fraction, an optional exponent; at least one
// digit before the exponent.
bool is_decimal(std::string_view text) {
    std::size_t i = 0, digits = 0;
    while (i < text.size() && is_digit(text[i])) ++i, ++digits;
    if (i < text.size() && text[i] == '.') {
        ++i;
        while (i < text.size() && is_digit(text[i])) ++i, ++digits;
    }
    if (digits == 0) return false;
    if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
        ++i;
        if (i < text.size() && (text[i] == '+' || text[i] == '-')) ++i;
        std::size_t exponent = 0;
        while (i < text.size() && is_digit(text[i])) ++i, ++exponent;
        if (exponent == 0) return false;
    }
    return i == text.size();
}

std::string range_text(long long min, long long max) { return fmt::format("[{}, {}]", min, max); }

}  // namespace

long long parse_integer(std::string_view option, std::string_view text, long long min, long long max,
                        std::string_view what) {
    const std::string takes = fmt::format("an integer in {}{}{}", range_text(min, max), what.empty() ? "" : " ", what);
    std::uint64_t value = 0;
    if (!read_digits(text, value)) refuse(option, takes, text);
    if (value > static_cast<std::uint64_t>(max) || static_cast<long long>(value) < min)
        throw io::InputError(fmt::format("{}: must be {}, got {}", option, takes, value));
    return static_cast<long long>(value);
}

double parse_number(std::string_view option, std::string_view text, double min, double max, std::string_view what) {
    const std::string takes = fmt::format("a number in [{}, {}]{}{}", min, max, what.empty() ? "" : " ", what);
    if (!is_decimal(text)) refuse(option, takes, text);
    // The grammar is checked above, so strtod reads all of it (in the C locale the program keeps): a number too
    // small for a double ("1e-400") is 0 or subnormal, one too large ("1e999") infinite and refused like any
    // value outside the limits.
    const std::string copy(text);
    const double value = std::strtod(copy.c_str(), nullptr);
    if (!std::isfinite(value) || !(value >= min && value <= max))
        throw io::InputError(fmt::format("{}: must be {}, got {}", option, takes, io::escaped(text)));
    return value;
}

std::uint64_t parse_size(std::string_view option, std::string_view text, std::uint64_t min, std::uint64_t max) {
    const std::string takes = fmt::format(
        "a size in [{}, {}] (bytes, or a number with a unit: kB, MB, GB, TB, KiB, MiB, GiB, TiB; e.g. 2GB)",
        size_text(min), size_text(max));
    std::size_t unit_at = 0;
    while (unit_at < text.size() && (is_digit(text[unit_at]) || text[unit_at] == '.')) ++unit_at;
    const std::string_view number = text.substr(0, unit_at), unit = text.substr(unit_at);
    struct Unit {
        std::string_view name;
        double bytes;
    };
    constexpr Unit kUnits[] = {{"", 1},          {"B", 1},       {"k", 1e3},         {"kB", 1e3},
                               {"K", 1e3},       {"KB", 1e3},    {"M", 1e6},         {"MB", 1e6},
                               {"G", 1e9},       {"GB", 1e9},    {"T", 1e12},        {"TB", 1e12},
                               {"KiB", 1024.0},  {"MiB", 1048576.0}, {"GiB", 1073741824.0}, {"TiB", 1099511627776.0}};
    const Unit* found = nullptr;
    for (const Unit& u : kUnits)
        if (u.name == unit) found = &u;
    if (found == nullptr || !is_decimal(number) || number.find_first_of("eE") != std::string_view::npos ||
        (number.size() > 1 && number[0] == '0' && number[1] != '.'))
        refuse(option, takes, text);
    const double value = std::strtod(std::string(number).c_str(), nullptr);
    const double bytes = std::round(value * found->bytes);
    if (!(bytes >= static_cast<double>(min) && bytes <= static_cast<double>(max)))
        throw io::InputError(fmt::format("{}: must be {}, got {}", option, takes, io::escaped(text)));
    return static_cast<std::uint64_t>(bytes);
}

Resolution parse_resolution(std::string_view option, std::string_view text, int min_side, int max_width, int max_height,
                            bool even) {
    const std::string takes = fmt::format("WIDTHxHEIGHT within [{}, {}] x [{}, {}] pixels{} (e.g. 1280x720)", min_side,
                                          max_width, min_side, max_height, even ? ", both even" : "");
    const std::size_t x = text.find('x');
    std::uint64_t w = 0, h = 0;
    if (x == std::string_view::npos || !read_digits(text.substr(0, x), w) || !read_digits(text.substr(x + 1), h))
        refuse(option, takes, text);
    const bool inside = w >= static_cast<std::uint64_t>(min_side) && w <= static_cast<std::uint64_t>(max_width) &&
                        h >= static_cast<std::uint64_t>(min_side) && h <= static_cast<std::uint64_t>(max_height);
    if (!inside) throw io::InputError(fmt::format("{}: must be {}, got {}x{}", option, takes, w, h));
    if (even && (w % 2 != 0 || h % 2 != 0))
        throw io::InputError(
            fmt::format("{}: {}x{} has an odd side (H.264 in 4:2:0 needs even sides)", option, w, h));
    return {static_cast<int>(w), static_cast<int>(h)};
}

std::string non_empty(std::string_view option, std::string_view text) {
    if (text.empty()) throw io::InputError(fmt::format("{}: must not be an empty argument", option));
    return std::string(text);
}

std::string size_text(std::uint64_t bytes) {
    const double b = static_cast<double>(bytes);
    if (b >= 1e12) return fmt::format("{:.1f} TB", b / 1e12);
    if (b >= 1e9) return fmt::format("{:.1f} GB", b / 1e9);
    if (b >= 1e6) return fmt::format("{:.0f} MB", b / 1e6);
    if (b >= 1e3) return fmt::format("{:.0f} kB", b / 1e3);
    return fmt::format("{} B", bytes);
}

}  // namespace equibal::cli
