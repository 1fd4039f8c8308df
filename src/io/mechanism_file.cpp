#include "mechanism_file.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <numbers>
#include <span>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <toml++/toml.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "io/paper_toml.hpp"
#include "mechanism_table.hpp"
#include "messages.hpp"
#include "toml_nesting.hpp"

namespace equibal::io {

namespace {

// ---------------------------------------------------------------------------------------------------------
// The schema: every key a mechanism file may hold. Anything else is a typo and is reported as one.

// The linkage's own keys: a slider-crank's file (no `linkage`, or linkage = "slider_crank") and a four-bar's.
constexpr std::string_view kSliderCrankKeys[] = {"linkage",           "crank_length",          "coupler_length",
                                                 "crank_pivot",       "slider_line_point",     "slider_line_direction",
                                                 "speed_rpm",         "triangle_orientation_deg"};
constexpr std::string_view kSliderCrankMassKeys[] = {"crank", "coupler", "slider"};
constexpr std::string_view kFourBarKeys[] = {"linkage",        "crank_pivot",   "rocker_pivot", "crank_length",
                                             "coupler_length", "rocker_length", "assembly",     "speed_rpm",
                                             "triangle_orientation_deg"};
constexpr std::string_view kFourBarMassKeys[] = {"crank", "coupler", "rocker"};
constexpr std::string_view kPlanarKeys[] = {"linkage", "speed_rpm", "driver", "ground", "triangle_orientation_deg", "points"};
constexpr std::string_view kDesignKeys[] = {"initial", "lower", "upper"};
constexpr std::string_view kBalancingKeys[] = {"nu", "states"};
constexpr std::string_view kPlanarBalancingKeys[] = {"nu", "states", "reference_length"};

struct TableSchema {
    std::string_view name;
    std::span<const std::string_view> keys;
};
constexpr TableSchema kSliderCrankTables[] = {{"mechanism", kSliderCrankKeys},
                                              {"mass", kSliderCrankMassKeys},
                                              {"design", kDesignKeys},
                                              {"balancing", kBalancingKeys}};
constexpr TableSchema kFourBarTables[] = {{"mechanism", kFourBarKeys},
                                          {"mass", kFourBarMassKeys},
                                          {"design", kDesignKeys},
                                          {"balancing", kBalancingKeys}};
// [[link]] and [[slide]] are arrays of tables: their keys are checked as they are read.
constexpr TableSchema kPlanarTables[] = {{"mechanism", kPlanarKeys},
                                         {"link", {}},
                                         {"slide", {}},
                                         {"design", kDesignKeys},
                                         {"balancing", kPlanarBalancingKeys}};

// A linkage the format knows: its value of mechanism.linkage and its tables.
struct LinkageSchema {
    std::string_view name;  // "slider_crank", "four_bar"
    std::span<const TableSchema> tables;
};
constexpr LinkageSchema kSliderCrankSchema{"slider_crank", kSliderCrankTables};
constexpr LinkageSchema kFourBarSchema{"four_bar", kFourBarTables};
constexpr LinkageSchema kPlanarSchema{"planar", kPlanarTables};
constexpr std::string_view kRootValueKeys[] = {"name"};

std::string full_key(std::string_view table, std::string_view leaf) {
    return table.empty() ? std::string(leaf) : fmt::format("{}.{}", table, leaf);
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

// Where doubles stop being exact. Absolute ranges keep every product of Eq. 6-8 (m x omega^2, squared, and
// m x^2 omega^2, squared) inside the normal range of doubles with decades to spare; the ranges relative to
// the coupler length l2 keep the relative error of the kinematics (Newton to 1e-8 of the linkage's size,
// then to rounding) below 1e-9. See README "Robustness".
Complaint outside(double v, double low, double high, std::string_view unit) {
    if (std::abs(v) >= low && std::abs(v) <= high) return {};
    return fmt::format("must be between {:g} and {:g} {}, got {}", low, high, unit, v);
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
std::optional<std::string> closest_key(const LinkageSchema& schema, std::string_view table, std::string_view leaf) {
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
    for (const TableSchema& t : schema.tables) {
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
    explicit Reader(const std::string& source) : source_(escaped_path(source)) {}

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

    // Every key in the document must be in the linkage's schema; the first typo in the file is reported, and
    // a key of the other linkage is named as one.
    void reject_unknown_keys(const toml::table& root, const LinkageSchema& schema, const LinkageSchema& other) const {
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
        for (const TableSchema& t : schema.tables) {
            root_keys.push_back(t.name);
            if (const toml::table* sub = root[t.name].as_table()) collect(*sub, t.name, t.keys);
        }
        collect(root, "", root_keys);
        if (unknown.empty()) return;

        const auto first = std::min_element(unknown.begin(), unknown.end(), [](const Unknown& a, const Unknown& b) {
            return a.where.begin.line < b.where.begin.line;
        });
        auto in_other = [&] {
            for (const TableSchema& t : other.tables)
                if (t.name == first->table && std::find(t.keys.begin(), t.keys.end(), first->leaf) != t.keys.end())
                    return true;
            return false;
        };
        std::string problem = "unknown key";
        if (in_other())
            problem = fmt::format("is a key of a {} file, not of a {} (mechanism.linkage = \"{}\")", other.name,
                                  schema.name, schema.name);
        else if (const auto suggestion = closest_key(schema, first->table, first->leaf))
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

    // An array of exactly n numbers; `element_name(i)` names element i in messages.
    template <class Name>
    DesignVector numbers(const toml::node& node, std::string_view key, int n, Name element_name) const {
        const toml::array* array = node.as_array();
        if (!array || array->size() != static_cast<std::size_t>(n))
            fail(&node, key, fmt::format("must be an array of exactly {} numbers, got {}", n, describe(node)));
        DesignVector out(n);
        for (int i = 0; i < n; ++i) out(i) = number(*array->get(static_cast<std::size_t>(i)), element_name(i));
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
        return {Vector2d(numbers(*node, key, 2, [&](int i) { return fmt::format("{}[{}]", key, i); })), node};
    }

    Read<DesignVector> design(const toml::table* table, std::string_view leaf, int size) const {
        const toml::node* node = entry(table, "design", leaf, true);
        return {numbers(*node, full_key("design", leaf), size, [&](int i) { return design_key(leaf, i); }), node};
    }

    static std::string design_key(std::string_view leaf, int i) {
        return fmt::format("design.{}[{}] ({})", leaf, i, design_variable_name(i));
    }

    // An element of an array read by numbers(), for messages about it.
    static const toml::node* element(const toml::node* array, int i) {
        return array ? array->as_array()->get(static_cast<std::size_t>(i)) : nullptr;
    }

private:
    std::string source_;  // escaped for messages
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

// The scale of every length check: the coupler length l2, the longest link (l2 > l1 + e).
constexpr double kMinLength = 1e-9, kMaxLength = 1e9;      // [m]: 1 nm to a million km
constexpr double kMinCrankRatio = 1e-6;                   // l1 / l2: below, the slider's travel is lost in l2
constexpr double kMaxReach = 1e6;                         // |coordinates| in coupler lengths
constexpr double kMaxDesignReach = 1e9;                   // |z| in coupler lengths (tested to 1e10)
constexpr double kMinMass = 1e-20, kMaxMass = 1e20;       // [kg]
constexpr double kMinSpeed = 1e-9, kMaxSpeed = 1e9;       // [rpm]

// Which linkage the file describes: mechanism.linkage, "slider_crank" when absent.
const LinkageSchema& read_linkage(const Reader& reader, const toml::table& root) {
    const toml::table* t = root["mechanism"].as_table();
    const toml::node* node = t ? t->get("linkage") : nullptr;
    if (!node) return kSliderCrankSchema;
    const auto* text = node->as_string();
    for (const LinkageSchema* schema : {&kSliderCrankSchema, &kFourBarSchema, &kPlanarSchema})
        if (text && text->get() == schema->name) return *schema;
    reader.fail(node, "mechanism.linkage",
                fmt::format("must be \"slider_crank\", \"four_bar\" or \"planar\", got {}", describe(*node)));
}

// speed_rpm and triangle_orientation_deg: the keys every linkage has.
void read_speed_and_orientation(const Reader& reader, const toml::table* t, Mechanism& m) {
    const Read<double> rpm = reader.number(t, "mechanism", "speed_rpm", std::nullopt);
    reader.check(rpm.node, "mechanism.speed_rpm", not_positive(rpm.value));
    reader.check(rpm.node, "mechanism.speed_rpm", outside(rpm.value, kMinSpeed, kMaxSpeed, "rpm"));
    const Read<double> orientation = reader.number(t, "mechanism", "triangle_orientation_deg", 0.0);
    if (!(std::abs(orientation.value) <= 360.0))
        reader.fail(orientation.node, "mechanism.triangle_orientation_deg",
                    fmt::format("must be in [-360, 360] deg, got {}", orientation.value));
    m.speed_rpm = rpm.value;
    m.triangle_orientation = orientation.value * std::numbers::pi / 180.0;
}

// A point of [mechanism], within kMaxReach of `scale` from the origin.
Read<Vector2d> read_point(const Reader& reader, const toml::table* t, std::string_view leaf, const Vector2d& fallback,
                          double scale, std::string_view scale_name) {
    const double reach = kMaxReach * scale;
    const Read<Vector2d> p = reader.point(t, "mechanism", leaf, fallback);
    for (int i = 0; i < 2; ++i)
        if (!(std::abs(p.value(i)) <= reach))
            reader.fail(Reader::element(p.node, i), fmt::format("mechanism.{}[{}]", leaf, i),
                        fmt::format("must be within {:g} {}s of the origin (|x| <= {:g} m), got {}", kMaxReach,
                                    scale_name, reach, p.value(i)));
    return p;
}

// A length of [mechanism]: required, positive, in [kMinLength, kMaxLength].
Read<double> read_length(const Reader& reader, const toml::table* t, std::string_view leaf) {
    const std::string key = full_key("mechanism", leaf);
    const Read<double> l = reader.number(t, "mechanism", leaf, std::nullopt);
    reader.check(l.node, key, not_positive(l.value));
    reader.check(l.node, key, outside(l.value, kMinLength, kMaxLength, "m"));
    return l;
}

void read_slider_crank(const Reader& reader, const toml::table& root, Mechanism& mechanism) {
    const toml::table* t = reader.table(root, "mechanism", true);
    const SliderCrank defaults;
    SliderCrank& m = mechanism.linkage.emplace<SliderCrank>();

    const Read<double> l1 = read_length(reader, t, "crank_length");
    const Read<double> l2 = read_length(reader, t, "coupler_length");
    if (!(l1.value >= kMinCrankRatio * l2.value))
        reader.fail(l1.node, "mechanism.crank_length",
                    fmt::format("must be at least {:g} of coupler_length ({:g} m) for the slider's travel to be "
                                "computed exactly, got {}",
                                kMinCrankRatio, kMinCrankRatio * l2.value, l1.value));

    // Positions are absolute: far from the origin their digits go to the distance, not to the motion.
    const Read<Vector2d> O = read_point(reader, t, "crank_pivot", defaults.crank_pivot, l2.value, "coupler length");
    const Read<Vector2d> A =
        read_point(reader, t, "slider_line_point", defaults.slider_line_point, l2.value, "coupler length");
    Read<Vector2d> u = reader.point(t, "mechanism", "slider_line_direction", defaults.slider_line_direction);
    if (!(u.value.cwiseAbs().maxCoeff() > 0.0))
        reader.fail(u.node, "mechanism.slider_line_direction",
                    fmt::format("must be a non-zero vector, got [{}, {}]", u.value.x(), u.value.y()));
    // Any length means the same direction: scaled by a power of two (exact) to a largest component in [1, 2),
    // so that normalising it can neither overflow ([1e200, 0]) nor underflow ([1e-200, 0]).
    const int exponent = std::ilogb(u.value.cwiseAbs().maxCoeff());
    u.value = Vector2d(std::ldexp(u.value.x(), -exponent), std::ldexp(u.value.y(), -exponent));
    read_speed_and_orientation(reader, t, mechanism);

    // The crank turns a full revolution only if the coupler reaches the slide line from every point of the
    // crank circle: l2 > l1 + e, e the distance from O to the line. At l2 = l1 + e the linkage locks, and
    // near it the loads grow without bound and lose digits: their relative error is about 1e-16 / margin
    // (6.5 % at a margin of 1e-15 l2, below 1e-4 from 1e-12 l2 on), so a margin of kDeadPointMargin l2 keeps
    // it below 1e-8, beyond the digits printed. The margin also dwarfs the rounding of e itself (below
    // 1e-15 kMaxReach l2 = 1e-9 l2), so a linkage that only rounding lets through is refused.
    const Vector2d unit = u.value.normalized();
    const double e = std::abs(cross(unit, O.value - A.value));
    const double margin = (l2.value - l1.value) - e;
    if (!(margin > 0.0))
        reader.fail(l2.node, "mechanism.coupler_length",
                    fmt::format("must be longer than crank_length + the distance from crank_pivot to the slide line "
                                "({} + {} = {}) for the crank to turn a full revolution, got {}",
                                l1.value, e, l1.value + e, l2.value));
    if (!(margin >= kDeadPointMargin * l2.value))
        reader.fail(l2.node, "mechanism.coupler_length",
                    fmt::format("must exceed the dead point crank_length + the distance from crank_pivot to the slide "
                                "line ({} + {} = {}) by at least {:g} coupler lengths ({:g} m) for the loads to be "
                                "computed exactly, got {} (a margin of {:g} m)",
                                l1.value, e, l1.value + e, kDeadPointMargin, kDeadPointMargin * l2.value, l2.value,
                                margin));

    m.crank_length = l1.value;
    m.coupler_length = l2.value;
    m.crank_pivot = O.value;
    m.slider_line_point = A.value;
    m.slider_line_direction = u.value;
}

// The four-bar's crank must turn a full revolution without passing the toggle (B, C and D collinear), where
// the dyad B-C-D is singular and the loads grow without bound; the message names the Grashof case.
void read_four_bar(const Reader& reader, const toml::table& root, Mechanism& mechanism) {
    const toml::table* t = reader.table(root, "mechanism", true);
    const FourBar defaults;
    FourBar& f = mechanism.linkage.emplace<FourBar>();
    const Read<double> l1 = read_length(reader, t, "crank_length");
    const Read<double> l2 = read_length(reader, t, "coupler_length");
    const Read<double> l3 = read_length(reader, t, "rocker_length");
    const Read<Vector2d> O = read_point(reader, t, "crank_pivot", defaults.crank_pivot, l2.value, "coupler length");
    const Read<Vector2d> D = read_point(reader, t, "rocker_pivot", defaults.rocker_pivot, l2.value, "coupler length");
    const toml::node* assembly = reader.entry(t, "mechanism", "assembly", false);
    if (assembly) {
        const auto* text = assembly->as_string();
        if (!text || (text->get() != "open" && text->get() != "crossed"))
            reader.fail(assembly, "mechanism.assembly",
                        fmt::format("must be \"open\" (C to the left of the line from B to D) or \"crossed\", got {}",
                                    describe(*assembly)));
        f.assembly = text->get() == "open" ? Assembly::Open : Assembly::Crossed;
    }
    read_speed_and_orientation(reader, t, mechanism);
    f.crank_length = l1.value;
    f.coupler_length = l2.value;
    f.rocker_length = l3.value;
    f.crank_pivot = O.value;
    f.rocker_pivot = D.value;

    const double l0 = f.ground_length();
    if (!(l0 >= kMinCrankRatio * l2.value))
        reader.fail(D.node, "mechanism.rocker_pivot",
                    fmt::format("must be at least {:g} coupler lengths ({:g} m) from crank_pivot, got {} m", kMinCrankRatio,
                                kMinCrankRatio * l2.value, l0));
    if (!(l1.value >= kMinCrankRatio * l2.value))
        reader.fail(l1.node, "mechanism.crank_length",
                    fmt::format("must be at least {:g} of coupler_length ({:g} m), got {}", kMinCrankRatio,
                                kMinCrankRatio * l2.value, l1.value));
    const std::string lengths = fmt::format("l0 = |OD| = {:g}, l1 = {:g}, l2 = {:g}, l3 = {:g} m", l0, l1.value,
                                            l2.value, l3.value);
    switch (mobility(f)) {
        case FourBarMobility::CrankTurns: break;
        case FourBarMobility::NonGrashof:
            reader.fail(l1.node, "mechanism.crank_length",
                        fmt::format("the crank cannot turn fully: a non-Grashof linkage (shortest + longest > the "
                                    "other two; {}), in which no link turns a full revolution", lengths));
        case FourBarMobility::ChangePoint:
            reader.fail(l1.node, "mechanism.crank_length",
                        fmt::format("the crank cannot turn through the toggle: a change-point linkage (shortest + "
                                    "longest = the other two; {}), singular where its links fold flat", lengths));
        case FourBarMobility::CrankRocks:
            reader.fail(l1.node, "mechanism.crank_length",
                        fmt::format("the crank cannot turn fully: the linkage is Grashof ({}), but neither the crank "
                                    "nor the ground link is the shortest (a double-rocker or a rocker-crank), so the "
                                    "crank only rocks", lengths));
    }
    // Near the toggle the transmission angle theta goes to zero; the loads grow as 1 / theta and lose digits
    // as 1 / theta^2, about 1e-16 / (8 margin) of their size for a margin of |D - B| from l2 + l3 (or
    // |l2 - l3|) in units of l2 + l3. kToggleMargin keeps that below 1e-10.
    const double margin = toggle_margin(f);
    if (!(margin >= kToggleMargin))
        reader.fail(l3.node, "mechanism.rocker_length",
                    fmt::format("the linkage comes within {:g} of l2 + l3 of its toggle (B, C and D collinear; {}); "
                                "at least {:g} is needed for the loads to be computed exactly",
                                margin, lengths, kToggleMargin));
}

// ---------------------------------------------------------------------------------------------------------
// A linkage given by its points, links and slides (mechanism.linkage = "planar"; core/planar_linkage.hpp).

// The name of a point, link or the ground in a planar file: a string naming something of `names`.
int named(const Reader& reader, const toml::node* node, std::string_view key, const std::vector<std::string>& names,
          std::string_view what) {
    const auto* text = node ? node->as_string() : nullptr;
    if (!text) reader.fail(node, key, fmt::format("must be the name of a {} (a string), got {}", what, node ? describe(*node) : "nothing"));
    const auto at = std::find(names.begin(), names.end(), text->get());
    if (at == names.end()) reader.fail(node, key, fmt::format("names no {}: \"{}\"", what, escaped(text->get())));
    return static_cast<int>(at - names.begin());
}

// An array of names of `names`, each at most once.
std::vector<int> named_list(const Reader& reader, const toml::node* node, std::string_view key,
                            const std::vector<std::string>& names, std::string_view what) {
    const toml::array* array = node ? node->as_array() : nullptr;
    if (!array || array->empty())
        reader.fail(node, key, fmt::format("must be an array of {} names, got {}", what, node ? describe(*node) : "nothing"));
    std::vector<int> out;
    for (std::size_t i = 0; i < array->size(); ++i) {
        const std::string element = fmt::format("{}[{}]", key, i);
        const int k = named(reader, array->get(i), element, names, what);
        if (std::find(out.begin(), out.end(), k) != out.end())
            reader.fail(array->get(i), element, fmt::format("repeats the {} \"{}\"", what, escaped(names[static_cast<std::size_t>(k)])));
        out.push_back(k);
    }
    return out;
}

constexpr std::string_view kPlanarLinkKeys[] = {"name", "points", "mass"};
constexpr std::string_view kPlanarSlideKeys[] = {"block", "along", "line"};

// The tables of an array of tables [[link]] or [[slide]], each with only the keys of its schema.
std::vector<const toml::table*> table_array(const Reader& reader, const toml::table& root, std::string_view name,
                                            std::span<const std::string_view> keys, bool required) {
    const toml::node* node = root.get(name);
    if (!node) {
        if (required) reader.fail(static_cast<const toml::node*>(nullptr), name, fmt::format("missing required array of tables [[{}]]", name));
        return {};
    }
    const toml::array* array = node->as_array();
    if (!array || !array->is_array_of_tables())
        reader.fail(node, name, fmt::format("must be an array of tables [[{}]], got {}", name, describe(*node)));
    std::vector<const toml::table*> tables;
    for (std::size_t i = 0; i < array->size(); ++i) {
        const toml::table* t = array->get(i)->as_table();
        for (auto&& [key, value] : *t) {
            (void)value;
            if (std::find(keys.begin(), keys.end(), key.str()) == keys.end())
                reader.fail(&key.source(), fmt::format("{}[{}].{}", name, i, escaped(key.str())),
                            fmt::format("unknown key (a [[{}]] has {})", name, fmt::join(keys, ", ")));
        }
        tables.push_back(t);
    }
    return tables;
}

double planar_length_scale(const PlanarLinkage& l) {
    double scale = 0.0;
    for (const PlanarPoint& a : l.points)
        for (const PlanarPoint& b : l.points) scale = std::max(scale, (a.position - b.position).norm());
    return scale;
}

void read_planar(const Reader& reader, const toml::table& root, Problem& problem) {
    Mechanism& mechanism = problem.mechanism;
    const toml::table* t = reader.table(root, "mechanism", true);
    read_speed_and_orientation(reader, t, mechanism);
    PlanarLinkage& l = mechanism.linkage.emplace<PlanarLinkage>();

    // [mechanism.points], in the order they are written.
    const toml::node* points_node = reader.entry(t, "mechanism", "points", true);
    const toml::table* points = points_node->as_table();
    if (!points || points->empty())
        reader.fail(points_node, "mechanism.points", fmt::format("must be a table of named points, got {}", describe(*points_node)));
    std::vector<std::pair<const toml::key*, const toml::node*>> written;
    for (auto&& [key, value] : *points) written.push_back({&key, &value});
    std::stable_sort(written.begin(), written.end(), [](const auto& a, const auto& b) {
        return a.first->source().begin.line < b.first->source().begin.line ||
               (a.first->source().begin.line == b.first->source().begin.line && a.first->source().begin.column < b.first->source().begin.column);
    });
    std::vector<std::string> point_names;
    for (const auto& [key, value] : written) {
        const std::string name(key->str());
        if (name == "ground") reader.fail(&key->source(), "mechanism.points.ground", "\"ground\" names the base, not a point");
        const std::string k = "mechanism.points." + escaped(name);
        const DesignVector xy = reader.numbers(*value, k, 2, [&](int i) { return fmt::format("{}[{}]", k, i); });
        for (int i = 0; i < 2; ++i)
            if (!(std::abs(xy(i)) <= kMaxLength))
                reader.fail(Reader::element(value, i), fmt::format("{}[{}]", k, i),
                            fmt::format("must be within {:g} m of the origin, got {}", kMaxLength, xy(i)));
        l.points.push_back({name, Vector2d(xy(0), xy(1)), false});
        point_names.push_back(name);
    }
    const double scale = planar_length_scale(l);
    const double coincident = 1e-12 * std::max(scale, kMinLength);

    const toml::node* ground_node = reader.entry(t, "mechanism", "ground", true);
    for (int p : named_list(reader, ground_node, "mechanism.ground", point_names, "point")) l.points[static_cast<std::size_t>(p)].ground = true;

    // [[link]]: names unique, points named, masses.
    std::vector<std::string> link_names;
    const std::vector<const toml::table*> links = table_array(reader, root, "link", kPlanarLinkKeys, true);
    std::vector<const toml::node*> mass_nodes;
    for (std::size_t i = 0; i < links.size(); ++i) {
        const std::string at = fmt::format("link[{}]", i);
        const toml::node* name_node = reader.entry(links[i], at, "name", true);
        const auto* name = name_node->as_string();
        if (!name || name->get().empty())
            reader.fail(name_node, at + ".name", fmt::format("must be a non-empty string, got {}", describe(*name_node)));
        if (name->get() == "ground") reader.fail(name_node, at + ".name", "\"ground\" names the base, not a moving link");
        if (std::find(link_names.begin(), link_names.end(), name->get()) != link_names.end())
            reader.fail(name_node, at + ".name", fmt::format("repeats the link name \"{}\"", escaped(name->get())));
        link_names.push_back(name->get());
        PlanarLink link{name->get(), named_list(reader, reader.entry(links[i], at, "points", true), at + ".points", point_names, "point"), 0.0};
        const Read<double> mass = reader.number(links[i], at, "mass", std::nullopt);
        reader.check(mass.node, at + ".mass", negative(mass.value));
        if (mass.value != 0.0) reader.check(mass.node, at + ".mass", outside(mass.value, kMinMass, kMaxMass, "kg"));
        link.mass = mass.value;
        mass_nodes.push_back(mass.node);
        if (link.designed() && (l.points[static_cast<std::size_t>(link.points[1])].position -
                                l.points[static_cast<std::size_t>(link.points[0])].position).norm() <= coincident)
            reader.fail(links[i]->get("points"), at + ".points",
                        fmt::format("its first two points {} and {} coincide, so its frame has no x axis",
                                    point_names[static_cast<std::size_t>(link.points[0])], point_names[static_cast<std::size_t>(link.points[1])]));
        l.links.push_back(std::move(link));
    }
    std::vector<std::string> carrier_names = {"ground"};
    carrier_names.insert(carrier_names.end(), link_names.begin(), link_names.end());

    // [[slide]]: a block on a line of the ground or of a link.
    const std::vector<const toml::table*> slides = table_array(reader, root, "slide", kPlanarSlideKeys, false);
    for (std::size_t i = 0; i < slides.size(); ++i) {
        const std::string at = fmt::format("slide[{}]", i);
        PlanarSlide s;
        const toml::node* block_node = reader.entry(slides[i], at, "block", true);
        s.block = named(reader, block_node, at + ".block", link_names, "link");
        if (l.slide_of_block(s.block) >= 0)
            reader.fail(block_node, at + ".block", fmt::format("the link \"{}\" is already the block of a slide", escaped(link_names[static_cast<std::size_t>(s.block)])));
        const toml::node* along_node = reader.entry(slides[i], at, "along", true);
        s.along = named(reader, along_node, at + ".along", carrier_names, "link (or \"ground\")") - 1;
        if (s.along == s.block) reader.fail(along_node, at + ".along", "a block cannot slide along itself");
        if (s.along != kGroundBody && !l.links[static_cast<std::size_t>(s.along)].designed())
            reader.fail(along_node, at + ".along", "a link with one point carries no line");
        const toml::node* line_node = reader.entry(slides[i], at, "line", true);
        const std::vector<int> line = named_list(reader, line_node, at + ".line", point_names, "point");
        if (line.size() != 2) reader.fail(line_node, at + ".line", fmt::format("must name exactly 2 points, got {}", line.size()));
        for (int k = 0; k < 2; ++k) {
            const int p = line[static_cast<std::size_t>(k)];
            const bool on = s.along == kGroundBody ? l.points[static_cast<std::size_t>(p)].ground
                                                   : std::ranges::find(l.links[static_cast<std::size_t>(s.along)].points, p) !=
                                                         l.links[static_cast<std::size_t>(s.along)].points.end();
            if (!on)
                reader.fail(Reader::element(line_node, k), fmt::format("{}.line[{}]", at, k),
                            fmt::format("{} is not a point of {}", point_names[static_cast<std::size_t>(p)],
                                        s.along == kGroundBody ? std::string("the ground (mechanism.ground)") : "the link \"" + link_names[static_cast<std::size_t>(s.along)] + "\""));
        }
        s.line = {line[0], line[1]};
        const Vector2d e0 = l.points[static_cast<std::size_t>(line[0])].position, e1 = l.points[static_cast<std::size_t>(line[1])].position;
        if (!((e1 - e0).norm() > coincident))
            reader.fail(line_node, at + ".line",
                        fmt::format("the line runs through two coincident points ({} and {} both at [{}, {}])", point_names[static_cast<std::size_t>(line[0])],
                                    point_names[static_cast<std::size_t>(line[1])], e0.x(), e0.y()));
        s.line_point = e0;
        s.line_direction = (e1 - e0).normalized();
        const int P = l.links[static_cast<std::size_t>(s.block)].points[0];
        const double off = cross(s.line_direction, l.points[static_cast<std::size_t>(P)].position - e0);
        if (!(std::abs(off) <= 1e-9 * std::max(scale, kMinLength)))
            reader.fail(block_node, at + ".block",
                        fmt::format("the block's first point {} is {:g} m off its line {}{} at the drawn pose", point_names[static_cast<std::size_t>(P)], off,
                                    point_names[static_cast<std::size_t>(line[0])], point_names[static_cast<std::size_t>(line[1])]));
        s.name = "P_" + link_names[static_cast<std::size_t>(s.block)];
        l.slides.push_back(s);
    }

    // Every point on a body; a one-point link is a block; masses.
    for (std::size_t p = 0; p < l.points.size(); ++p) {
        const bool in_link = std::ranges::any_of(l.links, [&](const PlanarLink& k) { return std::ranges::find(k.points, static_cast<int>(p)) != k.points.end(); });
        if (!in_link && !l.points[p].ground)
            reader.fail(&written[p].first->source(), "mechanism.points." + escaped(l.points[p].name),
                        "is in no link and not on the ground (mechanism.ground)");
    }
    for (std::size_t i = 0; i < l.links.size(); ++i) {
        const std::string at = fmt::format("link[{}]", i);
        if (!l.links[i].designed() && l.slide_of_block(static_cast<int>(i)) < 0)
            reader.fail(links[i]->get("points"), at + ".points",
                        fmt::format("the link \"{}\" has one point but is the block of no [[slide]]", escaped(link_names[i])));
        if (l.links[i].designed()) reader.check(mass_nodes[i], at + ".mass", not_positive(l.links[i].mass));
    }

    const toml::node* driver_node = reader.entry(t, "mechanism", "driver", true);
    l.driver = named(reader, driver_node, "mechanism.driver", link_names, "link");
    const PlanarLink& driver = l.links[static_cast<std::size_t>(l.driver)];
    if (!driver.designed()) reader.fail(driver_node, "mechanism.driver", "the driven link needs two points (a pivot and a crank pin)");
    if (!l.points[static_cast<std::size_t>(driver.points[0])].ground)
        reader.fail(driver_node, "mechanism.driver",
                    fmt::format("the motor turns the {} about its first point {}, which must be a ground point", escaped(driver.name),
                                point_names[static_cast<std::size_t>(driver.points[0])]));
    if (!(mechanism.total_mass() > 0.0)) reader.fail(mass_nodes.front(), "link[0].mass", "the moving links' total mass must be positive");

    const int designed = l.designed_links();
    if (designed > kMaxDesignedLinks)
        reader.fail(root.get("link"), "link",
                    fmt::format("{} links with two or more points; at most {} can be designed", designed, kMaxDesignedLinks));
    if (static_cast<int>(l.links.size()) > kMaxMovingBodies)
        reader.fail(root.get("link"), "link", fmt::format("{} moving links; at most {} are supported", l.links.size(), kMaxMovingBodies));
    const int n = static_cast<int>(l.links.size()), pairs = planar_revolute_pairs(l), slides_count = static_cast<int>(l.slides.size());
    const int mobility = planar_mobility(l);
    if (mobility != 1)
        reader.fail(t, "mechanism",
                    fmt::format("the linkage must have mobility one, got 3 n - 2 (revolute pairs + slides) = 3 * {} - 2 ({} + {}) = {}",
                                n, pairs, slides_count, mobility));
    if (const std::optional<std::string> why = planar_pose_problem(l)) reader.fail(t, "mechanism", *why);

    // x of Eq. 6-7: [balancing].reference_length, else the first two ground points.
    const toml::table* balancing = root["balancing"].as_table();
    if (const toml::node* ref = balancing ? balancing->get("reference_length") : nullptr) {
        const std::vector<int> two = named_list(reader, ref, "balancing.reference_length", point_names, "point");
        if (two.size() != 2) reader.fail(ref, "balancing.reference_length", fmt::format("must name exactly 2 points, got {}", two.size()));
        l.reference_points = {two[0], two[1]};
    } else {
        std::vector<int> ground;
        for (std::size_t p = 0; p < l.points.size(); ++p)
            if (l.points[p].ground) ground.push_back(static_cast<int>(p));
        if (ground.size() < 2)
            reader.fail(ground_node, "mechanism.ground",
                        "names one ground point: give balancing.reference_length, the two points whose distance is x of Eq. 6-7");
        l.reference_points = {ground[0], ground[1]};
    }
    if (!((l.points[static_cast<std::size_t>(l.reference_points[0])].position - l.points[static_cast<std::size_t>(l.reference_points[1])].position).norm() > coincident))
        reader.fail(balancing ? balancing->get("reference_length") : ground_node, "balancing.reference_length",
                    "its two points coincide at the drawn pose, so x of Eq. 6-7 would be 0");

    // The turn: no lock, no toggle, back to the drawn assembly.
    if (const std::optional<PlanarTurnProblem> turn = planar_turn_problem(l)) {
        switch (turn->kind) {
            case PlanarTurnProblem::Kind::Locks:
                reader.fail(driver_node, "mechanism.driver",
                            fmt::format("the linkage locks at crank angle {:.4g} deg (near joint {}): the crank cannot turn fully",
                                        turn->crank_angle_deg, turn->joint));
            case PlanarTurnProblem::Kind::Toggle:
                reader.fail(driver_node, "mechanism.driver",
                            fmt::format("the linkage reaches a toggle at crank angle {:.4g} deg near joint {} (its constraints' "
                                        "conditioning falls to {:.3g}; at least {:g} is needed for the loads to be computed exactly)",
                                        turn->crank_angle_deg, turn->joint, turn->margin, kPlanarToggleMargin));
            case PlanarTurnProblem::Kind::Returns:
                reader.fail(driver_node, "mechanism.driver",
                            "after a full turn of the crank the linkage is in another assembly than the drawn one: it passes a "
                            "toggle within the turn");
        }
    }
}

// A designed link's mass: required, positive, in [kMinMass, kMaxMass].
double read_link_mass(const Reader& reader, const toml::table* t, std::string_view leaf) {
    const std::string key = full_key("mass", leaf);
    const Read<double> mass = reader.number(t, "mass", leaf, std::nullopt);
    reader.check(mass.node, key, not_positive(mass.value));
    reader.check(mass.node, key, outside(mass.value, kMinMass, kMaxMass, "kg"));
    return mass.value;
}

void read_mass(const Reader& reader, const toml::table& root, Mechanism& mechanism) {
    const toml::table* t = reader.table(root, "mass", true);
    if (mechanism.is_four_bar()) {
        FourBar& f = mechanism.four_bar();
        f.crank_mass = read_link_mass(reader, t, "crank");
        f.coupler_mass = read_link_mass(reader, t, "coupler");
        f.rocker_mass = read_link_mass(reader, t, "rocker");
        return;
    }
    SliderCrank& m = mechanism.slider_crank();
    m.crank_mass = read_link_mass(reader, t, "crank");
    m.coupler_mass = read_link_mass(reader, t, "coupler");
    const Read<double> slider = reader.number(t, "mass", "slider", 0.0);
    reader.check(slider.node, "mass.slider", negative(slider.value));
    if (slider.value != 0.0)
        reader.check(slider.node, "mass.slider", outside(slider.value, kMinMass, kMaxMass, "kg (or 0)"));
    m.slider_mass = slider.value;
}

// `length` is the optimiser's unit of length (the coupler's, or a planar file's longest link's), named in
// messages as `lengths_name` ("coupler lengths", "lever lengths").
void read_design(const Reader& reader, const toml::table& root, int size, double length, std::string_view lengths_name,
                 DesignSpace& space) {
    const toml::table* t = reader.table(root, "design", true);
    const Read<DesignVector> initial = reader.design(t, "initial", size);
    const Read<DesignVector> lower = reader.design(t, "lower", size);
    const Read<DesignVector> upper = reader.design(t, "upper", size);

    // The optimiser works in that unit (core/optimize.hpp) and finds the same optimum to rounding in boxes
    // up to 1e10 of them; beyond 1e9, pi = m (r^2 + ...) would hold more than 18 decades of a box.
    const double reach = kMaxDesignReach * length;
    for (const auto* read : {&initial, &lower, &upper}) {
        const std::string_view leaf = read == &initial ? "initial" : read == &lower ? "lower" : "upper";
        for (int i = 0; i < size; ++i)
            if (!(std::abs(read->value(i)) <= reach))
                reader.fail(Reader::element(read->node, i), Reader::design_key(leaf, i),
                            fmt::format("must be within {:g} {} of 0 (|z| <= {:g} m), got {}", kMaxDesignReach,
                                        lengths_name, reach, read->value(i)));
    }
    for (int i = 0; i < size; ++i) {
        const std::string key = Reader::design_key("lower", i);
        const toml::node* at = Reader::element(lower.node, i);
        if (i % 3 == 0 && lower.value(i) < 0.0)  // each link's block starts with its radius
            reader.fail(at, key, fmt::format("a radius of gyration cannot be negative: must be >= 0, got {}",
                                             lower.value(i)));
        if (lower.value(i) > upper.value(i))
            reader.fail(at, key,
                        fmt::format("must not exceed {} = {}, got {}", Reader::design_key("upper", i), upper.value(i),
                                    lower.value(i)));
    }
    for (int i = 0; i < size; ++i) {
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
    // toml++ recurses once per level of the tree it builds: bound the depth before it sees the text.
    if (const TomlNesting nesting = toml_nesting(text); nesting.depth > kMaxTomlNesting)
        throw InputError(fmt::format("{}:{}: nested more than {} levels deep (tables, dotted keys, arrays or inline "
                                     "tables inside each other; a mechanism file needs 3)",
                                     escaped_path(source), nesting.line, kMaxTomlNesting));
    try {
        return toml::parse(text, source);
    } catch (const toml::parse_error& e) {
        const toml::source_position& at = e.source().begin;
        throw InputError(fmt::format("{}:{}:{}: {}", escaped_path(source), at.line, at.column,
                                     one_line(e.description())));
    }
}

// The stem of the file's name, where it can name the output folder; else "mechanism".
std::string default_name(const std::string& source) {
    std::string stem = std::filesystem::path(source).stem().string();
    return is_plain_file_name(stem) ? stem : std::string("mechanism");
}

// A file descriptor, closed on every path out of read_problem().
struct ClosesOnExit {
    int fd;
    explicit ClosesOnExit(int descriptor) : fd(descriptor) {}
    ~ClosesOnExit() { ::close(fd); }
    ClosesOnExit(const ClosesOnExit&) = delete;
    ClosesOnExit& operator=(const ClosesOnExit&) = delete;
};

// Reads at most kMaxFileBytes from `fd`; an InputError naming `label` beyond that or on a read error.
std::string read_bounded(int fd, const std::string& label) {
    std::string text;
    char buffer[65536];
    for (;;) {
        const ssize_t n = ::read(fd, buffer, sizeof buffer);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) throw InputError(fmt::format("{}: cannot read: {}", escaped_path(label), std::strerror(errno)));
        if (n == 0) return text;
        if (text.size() + static_cast<std::size_t>(n) > kMaxFileBytes)
            throw InputError(fmt::format("{}: larger than {} bytes (1 MiB); a mechanism file is a few KB",
                                         escaped_path(label), kMaxFileBytes));
        text.append(buffer, static_cast<std::size_t>(n));
    }
}

}  // namespace

bool is_plain_file_name(std::string_view name) {
    if (name.empty() || name == "." || name == ".." || name.size() > kMaxNameBytes) return false;
    if (!is_valid_utf8(name)) return false;
    // No C1 control either (U+0080 ... U+009F, UTF-8 C2 80 ... C2 9F): U+009B is a terminal's CSI.
    for (std::size_t i = 0; i + 1 < name.size(); ++i)
        if (static_cast<unsigned char>(name[i]) == 0xc2 && static_cast<unsigned char>(name[i + 1]) < 0xa0) return false;
    return std::none_of(name.begin(), name.end(), [](char c) {
        const auto u = static_cast<unsigned char>(c);
        return c == '/' || c == '\\' || u < 0x20 || u == 0x7f;
    });
}

Problem parse_problem(std::string_view toml_text, const std::string& source) {
    return parse_problem(toml_text, source, default_name(source));
}

Problem parse_problem(std::string_view toml_text, const std::string& source, const std::string& fallback_name) {
    if (toml_text.size() > kMaxFileBytes)
        throw InputError(fmt::format("{}: larger than {} bytes (1 MiB); a mechanism file is a few KB",
                                     escaped_path(source), kMaxFileBytes));
    return problem_from_table(parse_toml(toml_text, source), source, fallback_name);
}

Problem problem_from_table(const toml::table& root, const std::string& source, const std::string& fallback_name) {
    const Reader reader(source);
    const LinkageSchema& schema = read_linkage(reader, root);
    reader.reject_unknown_keys(root, schema, &schema == &kSliderCrankSchema ? kFourBarSchema : kSliderCrankSchema);

    Problem problem;
    problem.mechanism.name = read_name(reader, root, fallback_name);
    if (&schema == &kPlanarSchema) {
        read_planar(reader, root, problem);
        double longest = 0.0;  // the design's length scale: the longest designed link
        std::string longest_name;
        const PlanarLinkage& l = problem.mechanism.planar();
        for (const PlanarLink& link : l.links) {
            if (!link.designed()) continue;
            const double length = (l.points[static_cast<std::size_t>(link.points[1])].position -
                                   l.points[static_cast<std::size_t>(link.points[0])].position).norm();
            if (length > longest) longest = length, longest_name = link.name;
        }
        read_design(reader, root, design_size(problem.mechanism), longest, escaped(longest_name) + " lengths",
                    problem.design);
        read_balancing(reader, root, problem.settings);
        return problem;
    }
    if (&schema == &kFourBarSchema) read_four_bar(reader, root, problem.mechanism);
    else read_slider_crank(reader, root, problem.mechanism);
    read_mass(reader, root, problem.mechanism);
    const double coupler_length = problem.mechanism.is_four_bar() ? problem.mechanism.four_bar().coupler_length
                                                                  : problem.mechanism.slider_crank().coupler_length;
    read_design(reader, root, design_size(problem.mechanism), coupler_length, "coupler lengths", problem.design);
    read_balancing(reader, root, problem.settings);
    return problem;
}

toml::table parse_mechanism_toml(std::string_view toml_text, const std::string& source) {
    return parse_toml(toml_text, source);
}

std::string default_problem_name(const std::string& source) { return default_name(source); }

Problem read_problem(const std::filesystem::path& path) { return read_problem(path, nullptr); }

Problem read_problem(const std::filesystem::path& path, std::string* text) {
    // The bytes are read once and parsed from memory: a FIFO or a process substitution cannot be read twice.
    const auto parse = [&](std::string bytes, const std::string& source, const std::string* fallback) {
        Problem problem = fallback ? parse_problem(bytes, source, *fallback) : parse_problem(bytes, source);
        if (text) *text = std::move(bytes);
        return problem;
    };
    const std::string source = path.string();
    if (source.empty())
        throw InputError("the mechanism file's name is empty (give a file, - for standard input, or none for the "
                         "paper's case)");
    if (source == "-") {
        const std::string fallback = "stdin";
        return parse(read_bounded(STDIN_FILENO, "standard input"), "standard input", &fallback);
    }
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY);
    if (fd < 0) {
        const int error = errno;
        if (error == ENOENT) throw InputError(fmt::format("{}: no such file", escaped_path(source)));
        throw InputError(fmt::format("{}: cannot open: {}", escaped_path(source), std::strerror(error)));
    }
    const ClosesOnExit closer{fd};
    struct stat status {};
    if (::fstat(fd, &status) == 0 && S_ISDIR(status.st_mode))
        throw InputError(fmt::format("{}: is a folder, not a mechanism file", escaped_path(source)));
    if (::fstat(fd, &status) == 0 && S_ISREG(status.st_mode) && status.st_size > static_cast<off_t>(kMaxFileBytes))
        throw InputError(fmt::format("{}: larger than {} bytes (1 MiB); a mechanism file is a few KB",
                                     escaped_path(source), kMaxFileBytes));
    return parse(read_bounded(fd, source), source, nullptr);
}

Problem paper_problem() { return parse_problem(kPaperToml, "paper.toml (embedded)"); }

bool is_paper_case(const Problem& p) {
    const Problem paper = paper_problem();
    if (p.mechanism.is_four_bar() || p.mechanism.is_planar()) return false;
    const SliderCrank &a = p.mechanism.slider_crank(), &b = paper.mechanism.slider_crank();
    return a.crank_length == b.crank_length && a.coupler_length == b.coupler_length && a.crank_pivot == b.crank_pivot &&
           a.slider_line_point == b.slider_line_point && a.slide_unit().isApprox(b.slide_unit(), 1e-15) &&
           p.mechanism.speed_rpm == paper.mechanism.speed_rpm && a.crank_mass == b.crank_mass &&
           a.coupler_mass == b.coupler_mass && a.slider_mass == b.slider_mass && p.design.initial == paper.design.initial &&
           p.design.lower == paper.design.lower && p.design.upper == paper.design.upper &&
           p.settings.nu == paper.settings.nu && p.settings.states == paper.settings.states;
}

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
