#pragma once
// A mechanism file as a document (issue 24): its parsed TOML beside the Problem it validates to, so that a
// study can change any input of any linkage by the file's own key path ("mechanism.coupler_length",
// "balancing.nu", "design.upper[0]") and get the changed document validated again by the same reader,
// with the same one-line messages as the command line. Nothing here knows a linkage's keys: the reader
// (mechanism_file.cpp) does, so a new linkage's schema works here unchanged.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "core/mechanism.hpp"

namespace equibal::io {

// A value of a mechanism file: a boolean, an integer, a number, a string or an array of them.
struct TomlValue {
    std::variant<bool, std::int64_t, double, std::string, std::vector<TomlValue>> value;
};

// Immutable: with_values() gives a changed copy.
class MechanismDocument {
public:
    // Parses and validates like parse_problem() (`source` names the text in messages; without a `name` key
    // the problem is named `fallback_name`, by default after the stem of `source`).
    static MechanismDocument parse(std::string_view toml_text, const std::string& source);
    static MechanismDocument parse(std::string_view toml_text, const std::string& source,
                                   const std::string& fallback_name);
    // Reads and validates like read_problem(), with its messages.
    static MechanismDocument read(const std::filesystem::path& path);
    // The paper's case, embedded (paper_problem()).
    static MechanismDocument paper();

    // A copy with each value set at its key path: dotted table names and a key, the last optionally with one
    // index into an existing array ("design.upper[0]"); missing tables are made. The copy is validated as a
    // file: InputError with the reader's message (without a line number for a value set here: it is on no
    // line of the file), or naming the key when the path cannot be set (a value where a table should be, an
    // index past the array's end). Later pairs win over earlier ones at the same key.
    MechanismDocument with_values(const std::vector<std::pair<std::string, TomlValue>>& values) const;

    // The value at a key path, or nothing where the document has none (a default is taken for it then).
    std::optional<TomlValue> value(std::string_view key) const;

    const Problem& problem() const { return problem_; }
    const std::string& source() const { return source_; }
    // The key paths set by with_values since the file was read, each once, in the order first set.
    std::vector<std::string> changed_keys() const;
    // The embedded paper's case, no value changed (the command line's run without a file).
    bool is_embedded_paper() const;
    // The document as TOML: the file's own text until a value is changed, then toml++'s rendering of the
    // changed table (made on each call: a study makes many copies and reads few).
    std::string toml() const;

private:
    struct Table;
    using Changes = std::vector<std::pair<std::string, TomlValue>>;
    // The file's text is parsed again for every copy (toml++ copies no source positions), so that the
    // messages about the values not changed give their lines in the file.
    MechanismDocument(std::string file_text, std::string source, std::string fallback_name, Changes changes);

    std::string file_text_;  // as read
    std::string source_, fallback_name_;
    Changes changes_;  // every value set since, in order
    std::shared_ptr<const Table> table_;  // the file's table with the changes
    Problem problem_;
};

}  // namespace equibal::io
