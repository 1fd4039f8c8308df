#include "mechanism_file.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <numbers>
#include <span>
#include <sstream>
#include <vector>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "io/paper_toml.hpp"

namespace equibal::io {

namespace {

// ---------------------------------------------------------------------------------------------------------
// The schema: every key a mechanism file may hold. Anything else is a typo and is reported as one.

constexpr std::string_view kMechanismKeys[] = {"crank_length",          "coupler_length", "crank_pivot",
                                               "slider_line_point",     "slider_line_direction",
                                               "speed_rpm",             "triangle_orientation_deg"};
constexpr std::string_view kMassKeys[] = {"crank", "coupler", "slider"};
constexpr std::string_view kDesignKeys[] = {"initial", "lower", "upper"};
constexpr std::string_view kBalancingKeys[] = {"nu", "states"};

struct TableSchema {
    std::string_view name;
    std::span<const std::string_view> keys;
};
constexpr TableSchema kTables[] = {
    {"mechanism", kMechanismKeys}, {"mass", kMassKeys}, {"design", kDesignKeys}, {"balancing", kBalancingKeys}};
constexpr std::string_view kRootValueKeys[] = {"name"};

std::string full_key(std::string_view table, std::string_view leaf) {
    return table.empty() ? std::string(leaf) : fmt::format("{}.{}", table, leaf);
}

// ---------------------------------------------------------------------------------------------------------
// Messages are one line: user text (keys, strings) is escaped before it goes into one.

std::string escaped(std::string_view text, std::size_t max_length = 60) {
    std::string out;
    for (const char c : text.substr(0, max_length)) {
        const auto u = static_cast<unsigned char>(c);
        if (c == '\n') out += "\\n";
        else if (c == '\t') out += "\\t";
        else if (c == '"' || c == '\\') out += fmt::format("\\{}", c);
        else if (u < 0x20 || u == 0x7f) out += fmt::format("\\x{:02x}", u);
        else out += c;
    }
    if (text.size() > max_length) out += "...";
    return out;
}

// What the user wrote, for "got ...".
std::string describe(const toml::node& node) {
    switch (node.type()) {
        case toml::node_type::integer: return fmt::format("{}", node.as_integer()->get());
        case toml::node_type::floating_point: return fmt::format("{}", node.as_floating_point()->get());
        case toml::node_type::string: return fmt::format("a string \"{}\"", escaped(node.as_string()->get()));
        case toml::node_type::boolean: return fmt::format("a boolean ({})", node.as_boolean()->get());
        case toml::node_type::array: {
            const std::size_t n = node.as_array()->size();
            return fmt::format("an array of {} element{}", n, n == 1 ? "" : "s");
        }
        case toml::node_type::table: return "a table";
        case toml::node_type::date: return "a date";
        case toml::node_type::time: return "a time";
        case toml::node_type::date_time: return "a date-time";
        default: return "nothing";
    }
}

// ---------------------------------------------------------------------------------------------------------
// Checks shared by the file and the command line. Each returns the problem, or nothing when the value is fine.

using Complaint = std::optional<std::string>;

Complaint not_finite(double v) {
    if (std::isfinite(v)) return {};
    return fmt::format("must be a finite number, got {}", v);
}

Complaint not_positive(double v) {
    if (v > 0.0) return {};
    return fmt::format("must be a positive number, got {}", v);
}

Complaint negative(double v) {
    if (v >= 0.0) return {};
    return fmt::format("must be a number >= 0, got {}", v);
}

Complaint nu_out_of_range(double nu) {
    if (nu >= 0.0 && nu <= 1.0) return {};
    return fmt::format("must be a number in [0, 1] (0: shaking force only, 1: shaking moment only), got {}", nu);
}

Complaint states_out_of_range(std::int64_t states) {
    if (states >= 3 && states <= kMaxStates) return {};
    return fmt::format("must be an integer in [3, {}] (crank angles over one turn), got {}", kMaxStates, states);
}

// ---------------------------------------------------------------------------------------------------------
// Optimal string alignment distance, case-insensitive: the closest known key is the suggestion for a typo.

std::size_t edit_distance(std::string_view a, std::string_view b) {
    auto same = [](char x, char y) {
        return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
    };
    const std::size_t n = a.size(), m = b.size();
    std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
    for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
    for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
    for (std::size_t i = 1; i <= n; ++i) {
        for (std::size_t j = 1; j <= m; ++j) {
            const std::size_t cost = same(a[i - 1], b[j - 1]) ? 0 : 1;
            d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
            if (i > 1 && j > 1 && same(a[i - 1], b[j - 2]) && same(a[i - 2], b[j - 1]))
                d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
        }
    }
    return d[n][m];
}

// The known key closest to `leaf` written in `table` ("" for the top level). A key of another table costs
// one edit more, so that `crank` in [mechanism] suggests mass.crank.
std::optional<std::string> closest_key(std::string_view table, std::string_view leaf) {
    std::optional<std::string> best;
    std::size_t best_cost = std::max<std::size_t>(1, leaf.size() / 3) + 1;  // anything farther is no typo
    auto consider = [&](std::string_view candidate_table, std::string_view candidate_leaf) {
        const std::size_t cost = edit_distance(leaf, candidate_leaf) + (candidate_table == table ? 0 : 1);
        if (cost < best_cost) {
            best_cost = cost;
            best = full_key(candidate_table, candidate_leaf);
        }
    };
    for (std::string_view key : kRootValueKeys) consider("", key);
    for (const TableSchema& t : kTables) {
        consider("", t.name);
        for (std::string_view key : t.keys) consider(t.name, key);
    }
    return best;
}

// ---------------------------------------------------------------------------------------------------------
// Reading values: each failure names the file, the line (where toml++ knows it), the key and the problem.

template <class T>
struct Read {
    T value;
    const toml::node* node;  // where it was written; null when the default was taken
};

class Reader {
public:
    explicit Reader(const std::string& source) : source_(source) {}

    [[noreturn]] void fail(const toml::source_region* at, std::string_view key, std::string_view problem) const {
        if (at && at->begin.line > 0)
            throw InputError(fmt::format("{}:{}: {}: {}", source_, at->begin.line, key, problem));
        throw InputError(fmt::format("{}: {}: {}", source_, key, problem));
    }
    [[noreturn]] void fail(const toml::node* at, std::string_view key, std::string_view problem) const {
        fail(at ? &at->source() : nullptr, key, problem);
    }
    void check(const toml::node* at, std::string_view key, const Complaint& problem) const {
        if (problem) fail(at, key, *problem);
    }

    // Every key in the document must be in the schema; the first typo in the file is reported.
    void reject_unknown_keys(const toml::table& root) const {
        struct Unknown {
            toml::source_region where;
            std::string table, leaf;
        };
        std::vector<Unknown> unknown;
        auto collect = [&](const toml::table& table, std::string_view name, std::span<const std::string_view> keys) {
            for (auto&& [key, node] : table) {
                (void)node;
                if (std::find(keys.begin(), keys.end(), key.str()) == keys.end())
                    unknown.push_back({key.source(), std::string(name), std::string(key.str())});
            }
        };
        std::vector<std::string_view> root_keys(std::begin(kRootValueKeys), std::end(kRootValueKeys));
        for (const TableSchema& t : kTables) {
            root_keys.push_back(t.name);
            if (const toml::table* sub = root[t.name].as_table()) collect(*sub, t.name, t.keys);
        }
        collect(root, "", root_keys);
        if (unknown.empty()) return;

        const auto first = std::min_element(unknown.begin(), unknown.end(), [](const Unknown& a, const Unknown& b) {
            return a.where.begin.line < b.where.begin.line;
        });
        std::string problem = "unknown key";
        if (const auto suggestion = closest_key(first->table, first->leaf))
            problem += fmt::format(" (did you mean {}?)", *suggestion);
        else if (first->table.empty())
            problem += " (the tables are [mechanism], [mass], [design] and [balancing])";
        fail(&first->where, escaped(full_key(first->table, first->leaf)), problem);
    }

    const toml::table* table(const toml::table& root, std::string_view name, bool required) const {
        const toml::node* node = root.get(name);
        if (!node) {
            if (required) fail(static_cast<const toml::node*>(nullptr), name, fmt::format("missing required table [{}]", name));
            return nullptr;
        }
        if (!node->is_table()) fail(node, name, fmt::format("must be a table, got {}", describe(*node)));
        return node->as_table();
    }

    const toml::node* entry(const toml::table* table, std::string_view table_name, std::string_view leaf,
                            bool required) const {
        const toml::node* node = table ? table->get(leaf) : nullptr;
        if (!node && required) fail(table, full_key(table_name, leaf), "missing required key");
        return node;
    }

    double number(const toml::node& node, std::string_view key) const {
        double value = 0.0;
        if (const auto* i = node.as_integer()) value = static_cast<double>(i->get());
        else if (const auto* f = node.as_floating_point()) value = f->get();
        else fail(&node, key, fmt::format("must be a number, got {}", describe(node)));
        check(&node, key, not_finite(value));
        return value;
    }

    // A fixed-length array of numbers; `element_name(i)` names element i in messages.
    template <int N, class Name>
    Eigen::Matrix<double, N, 1> numbers(const toml::node& node, std::string_view key, Name element_name) const {
        const toml::array* array = node.as_array();
        if (!array || array->size() != static_cast<std::size_t>(N))
            fail(&node, key, fmt::format("must be an array of exactly {} numbers, got {}", N, describe(node)));
        Eigen::Matrix<double, N, 1> out;
        for (int i = 0; i < N; ++i) out(i) = number(*array->get(static_cast<std::size_t>(i)), element_name(i));
        return out;
    }

    Read<double> number(const toml::table* table, std::string_view table_name, std::string_view leaf,
                        std::optional<double> fallback) const {
        const toml::node* node = entry(table, table_name, leaf, !fallback);
        if (!node) return {*fallback, nullptr};
        return {number(*node, full_key(table_name, leaf)), node};
    }

    Read<Vector2d> point(const toml::table* table, std::string_view table_name, std::string_view leaf,
                         const Vector2d& fallback) const {
        const toml::node* node = entry(table, table_name, leaf, false);
        if (!node) return {fallback, nullptr};
        const std::string key = full_key(table_name, leaf);
        return {numbers<2>(*node, key, [&](int i) { return fmt::format("{}[{}]", key, i); }), node};
    }

    Read<DesignVector> design(const toml::table* table, std::string_view leaf) const {
        const toml::node* node = entry(table, "design", leaf, true);
        return {numbers<kDesignSize>(*node, full_key("design", leaf), [&](int i) { return design_key(leaf, i); }),
                node};
    }

    static std::string design_key(std::string_view leaf, int i) {
        return fmt::format("design.{}[{}] ({})", leaf, i, kDesignNames[static_cast<std::size_t>(i)]);
    }

    // An element of an array read by numbers(), for messages about it.
    static const toml::node* element(const toml::node* array, int i) {
        return array ? array->as_array()->get(static_cast<std::size_t>(i)) : nullptr;
    }

private:
    const std::string& source_;
};

// ---------------------------------------------------------------------------------------------------------
// The tables, in the order they appear in the format.

std::string read_name(const Reader& reader, const toml::table& root, const std::string& fallback) {
    const toml::node* node = root.get("name");
    if (!node) return fallback;
    const auto* text = node->as_string();
    if (!text) reader.fail(node, "name", fmt::format("must be a string, got {}", describe(*node)));
    if (!is_plain_file_name(text->get()))
        reader.fail(node, "name",
                    fmt::format("must be a plain file name (it names the output folder output/<name>/), got \"{}\"",
                                escaped(text->get())));
    return text->get();
}

void read_mechanism(const Reader& reader, const toml::table& root, Mechanism& m) {
    const toml::table* t = reader.table(root, "mechanism", true);
    const Mechanism defaults;

    const Read<double> l1 = reader.number(t, "mechanism", "crank_length", std::nullopt);
    reader.check(l1.node, "mechanism.crank_length", not_positive(l1.value));
    const Read<double> l2 = reader.number(t, "mechanism", "coupler_length", std::nullopt);
    reader.check(l2.node, "mechanism.coupler_length", not_positive(l2.value));
    const Read<Vector2d> O = reader.point(t, "mechanism", "crank_pivot", defaults.crank_pivot);
    const Read<Vector2d> A = reader.point(t, "mechanism", "slider_line_point", defaults.slider_line_point);
    const Read<Vector2d> u = reader.point(t, "mechanism", "slider_line_direction", defaults.slider_line_direction);
    if (!(u.value.squaredNorm() > 0.0))
        reader.fail(u.node, "mechanism.slider_line_direction",
                    fmt::format("must be a non-zero vector, got [{}, {}]", u.value.x(), u.value.y()));
    const Read<double> rpm = reader.number(t, "mechanism", "speed_rpm", std::nullopt);
    reader.check(rpm.node, "mechanism.speed_rpm", not_positive(rpm.value));
    const Read<double> orientation = reader.number(t, "mechanism", "triangle_orientation_deg", 0.0);

    // The crank turns a full revolution only if the coupler reaches the slide line from every point of the
    // crank circle: l2 > l1 + e, e the distance from O to the line. At l2 = l1 + e the linkage locks.
    const Vector2d unit = u.value.normalized();
    const double e = std::abs(cross(unit, O.value - A.value));
    if (!(l2.value > l1.value + e))
        reader.fail(l2.node, "mechanism.coupler_length",
                    fmt::format("must be longer than crank_length + the distance from crank_pivot to the slide line "
                                "({} + {} = {}) for the crank to turn a full revolution, got {}",
                                l1.value, e, l1.value + e, l2.value));

    m.crank_length = l1.value;
    m.coupler_length = l2.value;
    m.crank_pivot = O.value;
    m.slider_line_point = A.value;
    m.slider_line_direction = u.value;
    m.speed_rpm = rpm.value;
    m.triangle_orientation = orientation.value * std::numbers::pi / 180.0;
}

void read_mass(const Reader& reader, const toml::table& root, Mechanism& m) {
    const toml::table* t = reader.table(root, "mass", true);
    const Read<double> crank = reader.number(t, "mass", "crank", std::nullopt);
    reader.check(crank.node, "mass.crank", not_positive(crank.value));
    const Read<double> coupler = reader.number(t, "mass", "coupler", std::nullopt);
    reader.check(coupler.node, "mass.coupler", not_positive(coupler.value));
    const Read<double> slider = reader.number(t, "mass", "slider", 0.0);
    reader.check(slider.node, "mass.slider", negative(slider.value));
    m.crank_mass = crank.value;
    m.coupler_mass = coupler.value;
    m.slider_mass = slider.value;
}

void read_design(const Reader& reader, const toml::table& root, DesignSpace& space) {
    const toml::table* t = reader.table(root, "design", true);
    const Read<DesignVector> initial = reader.design(t, "initial");
    const Read<DesignVector> lower = reader.design(t, "lower");
    const Read<DesignVector> upper = reader.design(t, "upper");

    for (int i = 0; i < kDesignSize; ++i) {
        const std::string key = Reader::design_key("lower", i);
        const toml::node* at = Reader::element(lower.node, i);
        if ((i == kCrankBlock || i == kCouplerBlock) && lower.value(i) < 0.0)
            reader.fail(at, key, fmt::format("a radius of gyration cannot be negative: must be >= 0, got {}",
                                             lower.value(i)));
        if (lower.value(i) > upper.value(i))
            reader.fail(at, key,
                        fmt::format("must not exceed {} = {}, got {}", Reader::design_key("upper", i), upper.value(i),
                                    lower.value(i)));
    }
    for (int i = 0; i < kDesignSize; ++i) {
        if (initial.value(i) < lower.value(i) || initial.value(i) > upper.value(i))
            reader.fail(Reader::element(initial.node, i), Reader::design_key("initial", i),
                        fmt::format("must lie within [lower, upper] = [{}, {}], got {}", lower.value(i),
                                    upper.value(i), initial.value(i)));
    }
    space.initial = initial.value;
    space.lower = lower.value;
    space.upper = upper.value;
}

void read_balancing(const Reader& reader, const toml::table& root, Settings& settings) {
    const toml::table* t = reader.table(root, "balancing", false);
    const Settings defaults;
    const Read<double> nu = reader.number(t, "balancing", "nu", defaults.nu);
    reader.check(nu.node, "balancing.nu", nu_out_of_range(nu.value));
    settings.nu = nu.value;

    if (const toml::node* node = reader.entry(t, "balancing", "states", false)) {
        const auto* states = node->as_integer();
        if (!states) {
            std::string hint;
            if (const auto* f = node->as_floating_point(); f && std::isfinite(f->get()) && f->get() == std::floor(f->get()))
                hint = fmt::format(" (write {} without the decimal point)", f->get());
            reader.fail(node, "balancing.states", fmt::format("must be an integer, got {}{}", describe(*node), hint));
        }
        reader.check(node, "balancing.states", states_out_of_range(states->get()));
        settings.states = static_cast<int>(states->get());
    } else {
        settings.states = defaults.states;
    }
}

toml::table parse_toml(std::string_view text, const std::string& source) {
    try {
        return toml::parse(text, source);
    } catch (const toml::parse_error& e) {
        const toml::source_position& at = e.source().begin;
        throw InputError(fmt::format("{}:{}:{}: {}", source, at.line, at.column, e.description()));
    }
}

std::string default_name(const std::string& source) {
    std::string stem = std::filesystem::path(source).stem().string();
    return is_plain_file_name(stem) ? stem : std::string("mechanism");
}

}  // namespace

bool is_plain_file_name(std::string_view name) {
    if (name.empty() || name == "." || name == "..") return false;
    return std::none_of(name.begin(), name.end(), [](char c) {
        const auto u = static_cast<unsigned char>(c);
        return c == '/' || c == '\\' || u < 0x20 || u == 0x7f;
    });
}

Problem parse_problem(std::string_view toml_text, const std::string& source) {
    const toml::table root = parse_toml(toml_text, source);
    const Reader reader(source);
    reader.reject_unknown_keys(root);

    Problem problem;
    problem.mechanism.name = read_name(reader, root, default_name(source));
    read_mechanism(reader, root, problem.mechanism);
    read_mass(reader, root, problem.mechanism);
    read_design(reader, root, problem.design);
    read_balancing(reader, root, problem.settings);
    return problem;
}

Problem read_problem(const std::filesystem::path& path) {
    const std::string source = path.string();
    std::error_code ec;
    const auto status = std::filesystem::status(path, ec);
    if (!std::filesystem::exists(status)) throw InputError(fmt::format("{}: no such file", escaped(source, 200)));
    if (std::filesystem::is_directory(status))
        throw InputError(fmt::format("{}: is a folder, not a mechanism file", escaped(source, 200)));
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(fmt::format("{}: cannot open: {}", escaped(source, 200), std::strerror(errno)));
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) throw InputError(fmt::format("{}: cannot read: {}", escaped(source, 200), std::strerror(errno)));
    return parse_problem(text.str(), source);
}

Problem paper_problem() { return parse_problem(kPaperToml, "paper.toml (embedded)"); }

void apply_overrides(Problem& problem, std::optional<double> nu, std::optional<int> states) {
    // Both are checked before either is applied: a rejected override leaves the problem as it was.
    if (nu)
        if (const Complaint p = nu_out_of_range(*nu)) throw InputError(fmt::format("--nu: {}", *p));
    if (states)
        if (const Complaint p = states_out_of_range(*states)) throw InputError(fmt::format("--states: {}", *p));
    if (nu) problem.settings.nu = *nu;
    if (states) problem.settings.states = *states;
}

void check_nu_steps(int nu_steps) {
    if (nu_steps < 2 || nu_steps > kMaxNuSteps)
        throw InputError(fmt::format("--nu-steps: must be an integer in [2, {}], got {}", kMaxNuSteps, nu_steps));
}

}  // namespace equibal::io
