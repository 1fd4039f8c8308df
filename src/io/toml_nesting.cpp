#include "toml_nesting.hpp"

#include <algorithm>
#include <vector>

namespace equibal::io {

namespace {

// One pass over the text, with an explicit stack of the open arrays and inline tables (no recursion: the
// scan itself must not be what the input drives).
class Scanner {
public:
    Scanner(std::string_view text, std::size_t limit) : text_(text), limit_(limit) {}

    TomlNesting run() {
        if (text_.starts_with("\xEF\xBB\xBF")) at_ = 3;  // a UTF-8 byte order mark, which toml++ skips
        while (!done()) {
            skip_blank(true);
            if (at_end()) break;
            const char c = text_[at_];
            if (c == '#') skip_comment();
            else if (c == '[') header();
            else key_value(table_depth_);
        }
        return result_;
    }

private:
    bool at_end() const { return at_ >= text_.size(); }
    bool done() const { return at_end() || result_.depth > limit_; }
    char peek(std::size_t ahead = 0) const { return at_ + ahead < text_.size() ? text_[at_ + ahead] : '\0'; }
    void advance() {
        if (text_[at_] == '\n') ++line_;
        ++at_;
    }

    // A node at `depth` begins here.
    void node(std::size_t depth) {
        if (depth > result_.depth && result_.depth <= limit_) result_ = {depth, line_};
    }

    // Spaces and tabs; newlines too where the grammar allows them (between statements, inside arrays).
    void skip_blank(bool newlines) {
        while (!at_end()) {
            const char c = text_[at_];
            if (c == ' ' || c == '\t' || c == '\r' || (newlines && c == '\n')) advance();
            else break;
        }
    }
    void skip_comment() {
        while (!at_end() && text_[at_] != '\n') advance();
    }

    // A string starting at the quote here, single-line or multi-line, basic (with escapes) or literal. An
    // unterminated single-line string ends at the line's end, where toml++ stops with an error.
    void skip_string() {
        const char quote = text_[at_];
        const bool multi_line = peek(1) == quote && peek(2) == quote;
        for (int i = 0; i < (multi_line ? 3 : 1); ++i) advance();
        while (!at_end()) {
            const char c = text_[at_];
            if (quote == '"' && c == '\\') {
                advance();
                if (!at_end()) advance();
                continue;
            }
            if (!multi_line && c == '\n') return;
            if (c == quote && (!multi_line || (peek(1) == quote && peek(2) == quote))) {
                for (int i = 0; i < (multi_line ? 3 : 1); ++i) advance();
                // """a""""" is a"": up to two quotes after the closing three belong to the string.
                for (int i = 0; multi_line && i < 2 && peek() == quote; ++i) advance();
                return;
            }
            advance();
        }
    }

    // A key (bare, quoted or dotted) up to `end` ('=' or ']'); the number of its parts. Stops at a newline
    // or the end of the text, where a key cannot go on.
    std::size_t key(char end) {
        std::size_t parts = 1;
        while (!at_end()) {
            const char c = text_[at_];
            if (c == end || c == '\n') break;
            if (c == '"' || c == '\'') skip_string();
            else {
                if (c == '.') ++parts;
                advance();
            }
        }
        return parts;
    }

    // [a.b.c] or [[a.b.c]]: the table's depth, which the following keys start from.
    void header() {
        advance();
        const bool array_of_tables = peek() == '[';
        if (array_of_tables) {
            advance();
            any_array_of_tables_ = true;
        }
        const std::size_t parts = key(']');
        // After an array of tables, each part may name one: its element is a level below it.
        table_depth_ = any_array_of_tables_ ? 2 * parts : parts;
        node(table_depth_);
        while (peek() == ']') advance();
    }

    // key = value, in a table at `depth`. A line without '=' is not TOML, and toml++ stops there; its parts
    // count all the same, so that no reading of it that the scan did not foresee can go deeper.
    void key_value(std::size_t depth) {
        const std::size_t parts = key('=');
        node(depth + parts);
        if (peek() != '=') {
            skip_comment();
            return;
        }
        advance();
        value(depth + parts);
    }

    // A value whose node lies at `depth`, with every array and inline table in it.
    void value(std::size_t depth) {
        struct Open {
            char close;          // ']' or '}'
            std::size_t depth;   // the container's
        };
        std::vector<Open> open;
        bool expect_value = true;  // else: a separator, a close or (in an inline table) a key
        while (!done()) {
            const bool in_array = !open.empty() && open.back().close == ']';
            skip_blank(in_array);
            if (at_end()) return;
            const char c = text_[at_];
            if (c == '#') {
                skip_comment();
                if (!in_array) return;
                continue;
            }
            if (c == '\n') return;  // the statement ends (toml++ complains if a container is still open)
            if (!open.empty() && c == open.back().close) {
                advance();
                open.pop_back();
                if (open.empty()) return;
                expect_value = false;
                continue;
            }
            if (c == ',') {
                advance();
                expect_value = true;
                continue;
            }
            if (!open.empty() && open.back().close == '}' && expect_value) {
                // a key of the inline table: its value lies its parts below the table
                depth = open.back().depth + key('=');
                node(depth);
                if (peek() != '=') return;
                advance();
                expect_value = true;
                skip_blank(false);
                if (at_end() || text_[at_] == '\n') return;
            }
            const std::size_t here = open.empty() ? depth : (open.back().close == ']' ? open.back().depth + 1 : depth);
            const char v = text_[at_];
            node(here);
            if (v == '[' || v == '{') {
                advance();
                open.push_back({v == '[' ? ']' : '}', here});
                expect_value = true;
                continue;
            }
            if (v == '"' || v == '\'') {
                skip_string();
            } else {
                const std::size_t start = at_;
                while (!at_end() && std::string_view(",]}#\n\r\t [{").find(text_[at_]) == std::string_view::npos)
                    advance();
                if (at_ == start) advance();  // a bracket that closes nothing open: not TOML, on past it
            }
            expect_value = false;
            if (open.empty()) {  // a scalar statement: the rest of the line is toml++'s to judge
                skip_blank(false);
                if (peek() == '#') skip_comment();
                return;
            }
        }
    }

    std::string_view text_;
    std::size_t limit_;
    std::size_t at_ = 0, line_ = 1;
    std::size_t table_depth_ = 0;
    bool any_array_of_tables_ = false;
    TomlNesting result_;
};

}  // namespace

TomlNesting toml_nesting(std::string_view text, std::size_t limit) { return Scanner(text, limit).run(); }

}  // namespace equibal::io
