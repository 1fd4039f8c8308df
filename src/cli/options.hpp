#pragma once
// The command line's values, parsed strictly (issue 14): one parser per kind of value, used by every option
// of every command, so that `--frames`, `--dpi` and `--resolution` refuse what `--states` refuses.
//
//   integers   decimal digits only: no sign, no space before or after, no hex or octal prefix, no leading
//              zero ("0" itself aside), parsed in full without wrapping, then checked against [min, max]
//   numbers    a decimal number: digits with an optional fraction and exponent ("0.5", "1e-3", ".5"); no
//              sign, space, hex, inf or nan, then checked against [min, max]
//   sizes      an integer or decimal number of bytes with an optional unit: k/kB, M/MB, G/GB, T/TB (powers of
//              1000) or KiB, MiB, GiB, TiB ("2G", "500MB", "1.5GB")
//   WxH        two integers as above around one 'x' ("1280x720")
// An empty argument is always refused (an unset shell variable is not "the default"). Every message is one
// line that names the option, what it takes (with the limits' values) and what it got, escaped.
#include <cstdint>
#include <string>
#include <string_view>

namespace equibal::cli {

long long parse_integer(std::string_view option, std::string_view text, long long min, long long max,
                        std::string_view what = "");
double parse_number(std::string_view option, std::string_view text, double min, double max, std::string_view what = "");

// A size in bytes within [min, max].
std::uint64_t parse_size(std::string_view option, std::string_view text, std::uint64_t min, std::uint64_t max);

struct Resolution {
    int width = 0, height = 0;
};
// WIDTHxHEIGHT within [min_side, max_width] x [min_side, max_height], both sides even when `even`.
Resolution parse_resolution(std::string_view option, std::string_view text, int min_side, int max_width, int max_height,
                            bool even);

// A non-empty argument (a file, a folder, a name from a list, checked by its user).
std::string non_empty(std::string_view option, std::string_view text);

// "2.0 GB", "350 MB", "12 kB", "512 B": sizes in messages.
std::string size_text(std::uint64_t bytes);

}  // namespace equibal::cli
