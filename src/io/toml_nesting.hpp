#pragma once
// How deep a TOML document nests, found without parsing it (issue 21). toml++ recurses once per level of the
// tree it builds (its region-end pass after parsing, and the tree's destructor): a table header or a dotted
// key 35,000 components long overflowed the 8 MiB stack inside toml::parse (exit 139). Its own limit,
// TOML_MAX_NESTED_VALUES = 256, covers arrays and inline tables only. So a mechanism file is scanned first,
// and refused when any node would lie deeper than kMaxTomlNesting.
//
// The depth of a node is its number of ancestors below the root: in `[design]` + `initial = [0.1, ...]`, the
// table is at 1, the array at 2 and its numbers at 3, the deepest any mechanism file goes. A header with c
// keys puts its table at c (2c once the document has an array of tables, each of whose keys may name one,
// with its element a level further); a key of c parts puts its value c below its table; an array's elements
// and an inline table's values lie below it. Strings and comments are skipped as TOML defines them, so a
// bracket or a dot in "a.b", 'x[' or # [[ counts for nothing. The scan never counts fewer levels than
// toml++ builds on any prefix of the text that it parses: where the text stops being TOML, toml++ stops.
#include <cstddef>
#include <string_view>

namespace equibal::io {

// 64 levels: 21 times the deepest mechanism file (3), and about 17 kB of toml++'s stack (272 bytes a level,
// measured on Debian 12's libtomlplusplus3: an 8 MiB stack overflowed at about 30,770 levels, 1 MiB at 3,780).
inline constexpr std::size_t kMaxTomlNesting = 64;

struct TomlNesting {
    std::size_t depth = 0;  // the deepest node, or the first depth above `limit` where the scan stopped
    std::size_t line = 0;   // 1-based line where that node begins
};

// The depth of the deepest node of `text`; the scan stops at the first node deeper than `limit`.
TomlNesting toml_nesting(std::string_view text, std::size_t limit = kMaxTomlNesting);

}  // namespace equibal::io
