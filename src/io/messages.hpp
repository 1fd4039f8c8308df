#pragma once
// One-line messages about user text: keys, strings and file names are escaped before they go into one, so
// that a newline, an escape sequence or a byte that is not UTF-8 cannot break or forge the line.
#include <cstddef>
#include <functional>
#include <string>
#include <string_view>

namespace equibal::io {

// `text` with \n, \t, ", \ and control characters escaped, and every byte that is not part of valid UTF-8
// written as \xNN; cut after `max_length` bytes with "...".
std::string escaped(std::string_view text, std::size_t max_length = 60);

// `text` made one line: control characters and bytes that are not UTF-8 escaped, quotes and backslashes kept
// (for text that is not quoted, such as a parser's own message); cut after `max_length` bytes.
std::string one_line(std::string_view text, std::size_t max_length = 300);

// A file name for a message: escaped, up to 200 bytes.
std::string escaped_path(std::string_view path);

// A warning that does not stop the run (a planted staging folder left alone, an out-of-range
// SOURCE_DATE_EPOCH): by default one line on stderr, "equibal: warning: <message>"; tests catch them with
// set_warning_sink (an empty sink restores the default). The message is made one line here.
void warn(std::string_view message);
void set_warning_sink(std::function<void(const std::string&)> sink);

// Whether `text` is valid UTF-8 (no overlong forms, no surrogates, nothing above U+10FFFF).
bool is_valid_utf8(std::string_view text);

}  // namespace equibal::io
