// Issue 21, part 1: a file nested deep enough overflowed the stack inside toml++ (exit 139). The nesting is
// bounded before toml++ sees the text (io/toml_nesting.hpp). The scan is checked against the tree toml++
// itself builds, on generated documents full of what could fool it (dots and brackets in strings, quoted
// keys and comments, multi-line strings, inline tables in arrays in inline tables), and every deep shape
// is refused with one line at any depth above the limit and parsed at the limit.
#include <algorithm>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <toml++/toml.h>
#include <catch2/catch.hpp>

#include "io/mechanism_file.hpp"
#include "io/toml_nesting.hpp"

using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;
using equibal::io::kMaxTomlNesting;
using equibal::io::toml_nesting;

namespace {

// The depth of the deepest node of the tree toml++ built (the root at 0), walked without recursion.
std::size_t tree_depth(const toml::table& root) {
    std::size_t deepest = 0;
    std::vector<std::pair<const toml::node*, std::size_t>> open = {{&root, 0}};
    while (!open.empty()) {
        const auto [node, depth] = open.back();
        open.pop_back();
        deepest = std::max(deepest, depth);
        if (const toml::table* t = node->as_table())
            for (auto&& [key, child] : *t) open.push_back({&child, depth + 1});
        else if (const toml::array* a = node->as_array())
            for (const toml::node& child : *a) open.push_back({&child, depth + 1});
    }
    return deepest;
}

// Random valid TOML, every key fresh so that nothing is defined twice.
class Generator {
public:
    explicit Generator(unsigned seed) : random_(seed) {}

    std::string document(bool arrays_of_tables) {
        std::string text = maybe_comment() + "\n";
        for (int statement = 0, n = pick(1, 6); statement < n; ++statement) text += key_value(0) + "\n";
        for (int table = 0, n = pick(0, 4); table < n; ++table) {
            const bool array = arrays_of_tables && pick(0, 1) == 1;
            text += (array ? "[[" : "[") + dotted_key(pick(1, 5)) + (array ? "]]" : "]") + maybe_comment() + "\n";
            for (int statement = 0, m = pick(0, 4); statement < m; ++statement) text += key_value(0) + "\n";
        }
        return text;
    }

private:
    int pick(int low, int high) { return std::uniform_int_distribution<int>(low, high)(random_); }

    // A key part: bare, or quoted with the characters a scan could mistake for structure.
    std::string part() {
        const std::string fresh = fmt::format("k{}", next_++);
        switch (pick(0, 3)) {
            case 0: return fmt::format("\"{}.[{{#]\"", fresh);
            case 1: return fmt::format("'{}.x.y'", fresh);
            default: return fresh;
        }
    }
    std::string dotted_key(int parts) {
        std::string key = part();
        for (int i = 1; i < parts; ++i) key += (pick(0, 1) ? " . " : ".") + part();
        return key;
    }
    std::string maybe_comment() { return pick(0, 2) == 0 ? " # [a.b] {c = [d]} \"'" : ""; }

    // In an inline table, TOML (and toml++) wants one line: no multi-line strings, no comments.
    std::string scalar(bool one_line) {
        switch (pick(0, one_line ? 1 : 6)) {
            case 0: return "\"a.b [c] {d} # \\\" e\"";
            case 1: return "'x.[y]{z} #'";
            case 2: return "\"\"\"multi [line]\n{string} \"\" # .\"\"\"";
            case 3: return "'''lit [eral]\n]]] '' {{'''";
            case 4: return "1979-05-27T07:32:00Z";
            case 5: return "-1.5e3";
            default: return "true";
        }
    }

    std::string value(int nesting, bool one_line) {
        if (nesting > 5 || pick(0, 2) == 0) return scalar(one_line);
        if (pick(0, 1) == 0) {  // an array, over lines and with comments where TOML allows them
            std::string text = "[";
            const int n = pick(0, 3);
            for (int i = 0; i < n; ++i)
                text += (i ? ", " : "") + std::string(!one_line && pick(0, 3) == 0 ? "# [x.y]\n  " : "") +
                        value(nesting + 1, one_line);
            return text + (n > 0 && !one_line && pick(0, 1) ? ",\n]" : "]");
        }
        std::string text = "{";
        for (int i = 0, n = pick(0, 3); i < n; ++i) text += (i ? ", " : " ") + key_value(nesting + 1, true);
        return text + " }";
    }
    std::string key_value(int nesting, bool one_line = false) {
        return dotted_key(pick(1, 4)) + " = " + value(nesting, one_line);
    }

    std::mt19937 random_;
    int next_ = 0;
};

std::string repeated(const std::string& piece, std::size_t n, const std::string& separator = "") {
    std::string text;
    for (std::size_t i = 0; i < n; ++i) text += (i ? separator : "") + piece;
    return text;
}

// Each shape at `depth` (the depth of its deepest node), from line 2 on, below a comment.
std::vector<std::pair<std::string, std::string>> deep_shapes(std::size_t depth) {
    const std::string above = "# a mechanism file\n";
    return {
        {"table header", above + "[" + repeated("a", depth, ".") + "]\n"},
        {"dotted key", above + repeated("a", depth, ".") + " = 1\n"},
        {"quoted dotted key", above + repeated("\"a\"", depth, " . ") + " = 1\n"},
        {"header and key", above + "[" + repeated("a", depth / 2, ".") + "]\n" + repeated("b", depth - depth / 2, ".") +
                               " = 1\n"},
        {"arrays", above + "x = " + repeated("[", depth) + repeated("]", depth) + "\n"},
        {"inline tables", above + "x = " + repeated("{a = ", depth - 1) + "{}" + repeated("}", depth - 1) + "\n"},
        {"dotted keys in an inline table", above + "x = {" + repeated("a", depth - 1, ".") + " = 1}\n"},
        // counted as 2 levels a key (see the first test case)
        {"arrays of tables", above + "[[" + repeated("a", (depth + 1) / 2, ".") + "]]\n"},
    };
}

std::string refusal(const std::string& text) {
    try {
        (void)equibal::io::parse_problem(text, "deep.toml");
    } catch (const equibal::io::InputError& e) {
        return e.what();
    }
    return "accepted";
}

}  // namespace

TEST_CASE("toml nesting: the scan finds the depth of the tree toml++ builds", "[robust][io][toml]") {
    Generator generator(2112);
    int compared = 0;
    std::size_t deepest = 0;
    for (int trial = 0; trial < 400; ++trial) {
        const bool arrays_of_tables = trial % 4 == 3;
        const std::string text = generator.document(arrays_of_tables);
        INFO("document " << trial << ":\n" << text);
        toml::table root;
        REQUIRE_NOTHROW(root = toml::parse(text));
        const std::size_t depth = tree_depth(root);
        const equibal::io::TomlNesting scanned = toml_nesting(text, 1000);
        // Without arrays of tables the scan is exact; with them, each header's key may name one, whose
        // element is a level below it, so the scan counts that level for every key of such a header.
        if (arrays_of_tables) CHECK(scanned.depth >= depth);
        else CHECK(scanned.depth == depth);
        deepest = std::max(deepest, depth);
        ++compared;
    }
    CHECK(compared == 400);
    CHECK(deepest >= 12);  // the documents nest well beyond a mechanism file's 3
    // A mechanism file's deepest node: a number in [design]'s arrays.
    CHECK(toml_nesting("[design]\ninitial = [0.1, 0.2]\n").depth == 3);
}

TEST_CASE("toml nesting: every deep shape is one line and exit 2 above the limit, parsed at it", "[robust][io][toml]") {
    for (std::size_t depth : {kMaxTomlNesting + 1, std::size_t{1000}, std::size_t{35000}}) {
        for (const auto& [shape, text] : deep_shapes(depth)) {
            INFO(shape << " at depth " << depth);
            const std::string message = refusal(text);
            CHECK_THAT(message, StartsWith("deep.toml:") && Contains(": nested more than 64 levels deep"));
            CHECK(message.find('\n') == std::string::npos);
        }
    }
    for (const auto& [shape, text] : deep_shapes(kMaxTomlNesting)) {
        INFO(shape << " at the limit");
        const equibal::io::TomlNesting scanned = toml_nesting(text);
        CHECK(scanned.depth <= kMaxTomlNesting);
        // toml++ parsed it: what is refused is the schema's first complaint, not the nesting.
        toml::table root;
        REQUIRE_NOTHROW(root = toml::parse(text));
        CHECK(tree_depth(root) <= kMaxTomlNesting);
        const std::string message = refusal(text);
        CHECK(message.find("nested") == std::string::npos);
        CHECK_THAT(message, StartsWith("deep.toml"));
    }
    CHECK_THAT(refusal(deep_shapes(100)[0].second), StartsWith("deep.toml:2: nested more than 64 levels deep"));
    CHECK_THAT(refusal(deep_shapes(100)[3].second), StartsWith("deep.toml:3: nested more than 64 levels deep"));
    // Brackets, dots and braces in strings and comments are no nesting at all.
    const std::string quiet = "# " + repeated("[{", 5000) + "\nname = \"" + repeated("a.[", 5000) + "\"\n";
    CHECK(toml_nesting(quiet).depth == 1);
    CHECK(toml_nesting("x = '''\n" + repeated("[", 5000) + "\n'''\n").depth == 1);
    // A byte order mark, which toml++ skips, and Windows line ends hide nothing.
    CHECK(toml_nesting("\xEF\xBB\xBF[" + repeated("a", 100, ".") + "]\r\nb = 1\r\n").depth > kMaxTomlNesting);
    CHECK(toml_nesting("[a]\r\nb = [\r\n  1,\r\n  [2],\r\n]\r\n").depth == 4);
}

TEST_CASE("toml nesting: a deep file with a syntax error is refused before toml++ meets the error",
          "[robust][io][toml]") {
    // toml++ builds the tree up to its first error and destroys it recursively: the bound holds there too.
    const std::string text = "[" + repeated("a", 35000, ".") + "]\nthis is not TOML\n";
    CHECK_THAT(refusal(text), StartsWith("deep.toml:1: nested more than 64 levels deep"));
}
