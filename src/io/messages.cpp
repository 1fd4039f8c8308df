#include "messages.hpp"

#include <cstdio>
#include <mutex>

#include <fmt/format.h>

namespace equibal::io {

namespace {

// The length of the valid UTF-8 sequence at the start of `text`, or 0 if it does not start with one.
std::size_t utf8_sequence_length(std::string_view text) {
    const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(text[i]); };
    const unsigned char lead = byte(0);
    if (lead < 0x80) return 1;
    std::size_t length = 0;
    unsigned char low = 0x80, high = 0xbf;  // the range of the second byte
    if (lead >= 0xc2 && lead <= 0xdf) length = 2;
    else if (lead == 0xe0) length = 3, low = 0xa0;        // no overlong forms
    else if (lead == 0xed) length = 3, high = 0x9f;       // no surrogates
    else if (lead >= 0xe1 && lead <= 0xef) length = 3;
    else if (lead == 0xf0) length = 4, low = 0x90;
    else if (lead == 0xf4) length = 4, high = 0x8f;       // nothing above U+10FFFF
    else if (lead >= 0xf1 && lead <= 0xf3) length = 4;
    else return 0;
    if (text.size() < length) return 0;
    if (byte(1) < low || byte(1) > high) return 0;
    for (std::size_t i = 2; i < length; ++i)
        if (byte(i) < 0x80 || byte(i) > 0xbf) return 0;
    return length;
}

}  // namespace

bool is_valid_utf8(std::string_view text) {
    for (std::size_t i = 0; i < text.size();) {
        const std::size_t length = utf8_sequence_length(text.substr(i));
        if (length == 0) return false;
        i += length;
    }
    return true;
}

namespace {

std::string escape(std::string_view text, std::size_t max_length, bool quotes) {
    std::string out;
    const std::string_view shown = text.substr(0, max_length);
    for (std::size_t i = 0; i < shown.size();) {
        const char c = shown[i];
        const auto u = static_cast<unsigned char>(c);
        const std::size_t length = utf8_sequence_length(shown.substr(i));
        // C1 controls (U+0080 ... U+009F) are valid UTF-8 but terminal commands (U+009B is CSI): escaped.
        if (length == 2 && u == 0xc2 && static_cast<unsigned char>(shown[i + 1]) < 0xa0) {
            out += fmt::format("\\u{:04x}", static_cast<unsigned char>(shown[i + 1]));
            i += 2;
            continue;
        }
        if (length > 1) {
            out += shown.substr(i, length);
            i += length;
            continue;
        }
        if (c == '\n') out += "\\n";
        else if (c == '\t') out += "\\t";
        else if (c == '\r') out += "\\r";
        else if (quotes && (c == '"' || c == '\\')) out += fmt::format("\\{}", c);
        else if (length == 0 || u < 0x20 || u == 0x7f) out += fmt::format("\\x{:02x}", u);
        else out += c;
        ++i;
    }
    if (text.size() > max_length) out += "...";
    return out;
}

}  // namespace

std::string escaped(std::string_view text, std::size_t max_length) { return escape(text, max_length, true); }

std::string one_line(std::string_view text, std::size_t max_length) { return escape(text, max_length, false); }

std::string escaped_path(std::string_view path) { return escaped(path, 200); }

namespace {

std::mutex warning_mutex;
std::function<void(const std::string&)> warning_sink;

}  // namespace

void warn(std::string_view message) {
    const std::string line = one_line(message, 600);
    const std::lock_guard lock(warning_mutex);
    if (warning_sink)
        warning_sink(line);
    else
        fmt::print(stderr, "equibal: warning: {}\n", line);
}

void set_warning_sink(std::function<void(const std::string&)> sink) {
    const std::lock_guard lock(warning_mutex);
    warning_sink = std::move(sink);
}

}  // namespace equibal::io
