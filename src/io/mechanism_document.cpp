#include "mechanism_document.hpp"

#include <algorithm>
#include <charconv>
#include <sstream>

#include <fmt/format.h>

#include "mechanism_file.hpp"
#include "io/paper_toml.hpp"
#include "mechanism_table.hpp"
#include "messages.hpp"

namespace equibal::io {

struct MechanismDocument::Table {
    toml::table root;
};

namespace {

// A key path split into its table names and its key, with the key's array index if it has one.
struct KeyPath {
    std::vector<std::string> parts;  // tables, then the key
    std::optional<std::size_t> index;
};

[[noreturn]] void refuse(const std::string& source, std::string_view key, std::string_view problem) {
    throw InputError(fmt::format("{}: {}: {}", escaped_path(source), escaped(key), problem));
}

KeyPath split_key(const std::string& source, std::string_view key) {
    KeyPath path;
    std::string_view rest = key;
    if (const std::size_t open = rest.find('['); open != std::string_view::npos) {
        const std::string_view digits = rest.substr(open + 1, rest.size() - open - 2);
        std::size_t index = 0;
        const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), index);
        if (rest.back() != ']' || digits.empty() || error != std::errc() || end != digits.data() + digits.size())
            refuse(source, key, "an index must be written [N] at the key's end, N an integer >= 0");
        path.index = index;
        rest = rest.substr(0, open);
    }
    for (std::size_t begin = 0;;) {
        const std::size_t dot = rest.find('.', begin);
        const std::string_view part = rest.substr(begin, dot == std::string_view::npos ? dot : dot - begin);
        if (part.empty()) refuse(source, key, "not a key path (names joined by dots, like mechanism.coupler_length)");
        path.parts.emplace_back(part);
        if (dot == std::string_view::npos) return path;
        begin = dot + 1;
    }
}

toml::array array_node(const std::vector<TomlValue>& values);

// A TomlValue as a toml++ node, inserted or assigned at `key` of `table`.
void assign(toml::table& table, const std::string& key, const TomlValue& v) {
    std::visit([&](const auto& x) {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, std::vector<TomlValue>>) table.insert_or_assign(key, array_node(x));
        else table.insert_or_assign(key, x);
    }, v.value);
}

void push(toml::array& array, const TomlValue& v) {
    std::visit([&](const auto& x) {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, std::vector<TomlValue>>) array.push_back(array_node(x));
        else array.push_back(x);
    }, v.value);
}

toml::array array_node(const std::vector<TomlValue>& values) {
    toml::array array;
    for (const TomlValue& v : values) push(array, v);
    return array;
}

std::optional<TomlValue> from_node(const toml::node& node) {
    if (const auto* b = node.as_boolean()) return TomlValue{b->get()};
    if (const auto* i = node.as_integer()) return TomlValue{i->get()};
    if (const auto* f = node.as_floating_point()) return TomlValue{f->get()};
    if (const auto* s = node.as_string()) return TomlValue{s->get()};
    if (const auto* a = node.as_array()) {
        std::vector<TomlValue> out;
        for (const toml::node& element : *a)
            if (auto v = from_node(element)) out.push_back(std::move(*v));
        return TomlValue{std::move(out)};
    }
    return std::nullopt;  // a table, a date: no value a study sets
}

// "a table", "a number", ... for messages about the path.
std::string kind(const toml::node& node) {
    if (node.is_table()) return "a table";
    if (node.is_array()) return fmt::format("an array of {} elements", node.as_array()->size());
    if (node.is_string()) return "a string";
    if (node.is_boolean()) return "a boolean";
    return "a number";
}

void set_value(toml::table& root, const std::string& source, const std::string& key, const TomlValue& value) {
    const KeyPath path = split_key(source, key);
    toml::table* table = &root;
    std::string prefix;
    for (std::size_t i = 0; i + 1 < path.parts.size(); ++i) {
        prefix += (i ? "." : "") + path.parts[i];
        toml::node* node = table->get(path.parts[i]);
        if (!node) node = &table->insert_or_assign(path.parts[i], toml::table{}).first->second;
        if (!node->is_table())
            refuse(source, key, fmt::format("cannot be set: {} is {}, not a table", escaped(prefix), kind(*node)));
        table = node->as_table();
    }
    const std::string& leaf = path.parts.back();
    if (!path.index) {
        assign(*table, leaf, value);
        return;
    }
    toml::node* node = table->get(leaf);
    toml::array* array = node ? node->as_array() : nullptr;
    const std::string whole = prefix.empty() ? leaf : prefix + "." + leaf;
    if (!array)
        refuse(source, key, fmt::format("cannot set an element: {} is {}", escaped(whole),
                                        node ? kind(*node) : std::string("not in the file")));
    if (*path.index >= array->size())
        refuse(source, key, fmt::format("cannot set element {}: {} has {} elements", *path.index, escaped(whole),
                                        array->size()));
    if (std::holds_alternative<std::vector<TomlValue>>(value.value))
        refuse(source, key, "an element must be a number, a string or a boolean, not an array");
    toml::array replaced;
    for (std::size_t i = 0; i < array->size(); ++i) {
        if (i == *path.index) push(replaced, value);
        else replaced.push_back(*array->get(i));
    }
    *array = std::move(replaced);
}

}  // namespace

MechanismDocument::MechanismDocument(std::string file_text, std::string source, std::string fallback_name,
                                     Changes changes)
    : file_text_(std::move(file_text)), source_(std::move(source)), fallback_name_(std::move(fallback_name)),
      changes_(std::move(changes)) {
    auto table = std::make_shared<Table>(Table{parse_mechanism_toml(file_text_, source_)});
    for (const auto& [key, value] : changes_) set_value(table->root, source_, key, value);
    problem_ = problem_from_table(table->root, source_, fallback_name_);
    table_ = std::move(table);
}

MechanismDocument MechanismDocument::parse(std::string_view toml_text, const std::string& source) {
    return parse(toml_text, source, default_problem_name(source));
}

MechanismDocument MechanismDocument::parse(std::string_view toml_text, const std::string& source,
                                           const std::string& fallback_name) {
    parse_problem(toml_text, source, fallback_name);  // the size check and every message of a file first
    return MechanismDocument(std::string(toml_text), source, fallback_name, {});
}

MechanismDocument MechanismDocument::read(const std::filesystem::path& path) {
    std::string text;
    read_problem(path, &text);  // its messages: no such file, a folder, too large, ...
    const bool standard_input = path.string() == "-";
    const std::string source = standard_input ? "standard input" : path.string();
    return MechanismDocument(std::move(text), source, standard_input ? "stdin" : default_problem_name(source), {});
}

namespace {
constexpr const char* kPaperSource = "paper.toml (embedded)";
}

MechanismDocument MechanismDocument::paper() { return parse(kPaperToml, kPaperSource); }

bool MechanismDocument::is_embedded_paper() const {
    return changes_.empty() && source_ == kPaperSource && file_text_ == kPaperToml;
}

std::vector<std::string> MechanismDocument::changed_keys() const {
    std::vector<std::string> keys;
    for (const auto& [key, value] : changes_)
        if (std::find(keys.begin(), keys.end(), key) == keys.end()) keys.push_back(key);
    return keys;
}

MechanismDocument MechanismDocument::with_values(const std::vector<std::pair<std::string, TomlValue>>& values) const {
    Changes changes = changes_;
    changes.insert(changes.end(), values.begin(), values.end());
    return MechanismDocument(file_text_, source_, fallback_name_, std::move(changes));
}

std::string MechanismDocument::toml() const {
    if (changes_.empty()) return file_text_;
    std::ostringstream text;
    text << table_->root << '\n';
    return std::move(text).str();
}

std::optional<TomlValue> MechanismDocument::value(std::string_view key) const {
    const KeyPath path = split_key(source_, key);
    const toml::node* node = &table_->root;
    for (const std::string& part : path.parts) {
        const toml::table* table = node->as_table();
        node = table ? table->get(part) : nullptr;
        if (!node) return std::nullopt;
    }
    if (path.index) {
        const toml::array* array = node->as_array();
        node = array ? array->get(*path.index) : nullptr;
        if (!node) return std::nullopt;
    }
    return from_node(*node);
}

}  // namespace equibal::io
