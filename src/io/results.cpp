#include "results.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <optional>
#include <iterator>

#include <fcntl.h>
#include <linux/capability.h>
#include <linux/fs.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "messages.hpp"
#include "output_transaction.hpp"

namespace equibal::io {

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

// The name of column `index` of a CSV header.
std::string column_name(std::string_view header, std::size_t index) {
    std::size_t begin = 0;
    for (std::size_t i = 0; i < index; ++i) begin = header.find(',', begin) + 1;
    return std::string(header.substr(begin, header.find(',', begin) - begin));
}

json point_json(const Vector2d& p) { return json::array({p.x(), p.y()}); }

json points_json(const std::vector<Vector2d>& points) {
    json out = json::array();
    for (const Vector2d& p : points) out.push_back(point_json(p));
    return out;
}

// A percentage, or null where it has no value (a rise from zero to rounding: no ratio).
json percent_json(double percent) { return std::isnan(percent) ? json(nullptr) : json(percent); }

const char* trend_name(Trend t) { return t == Trend::Fall ? "fall" : t == Trend::Rise ? "rise" : "unchanged"; }

// One design's peaks and RMS of the shaking screw, read from the summary (`of` picks the design).
template <class Of>
json design_point_json(const DesignSolution& d, const Summary& summary, Of of) {
    auto stats = [&](double SeriesStats::*field) {
        return json{{"torque", of(summary.torque).*field},
                    {"force_x", of(summary.force_x).*field},
                    {"force_y", of(summary.force_y).*field}};
    };
    return {{"z", d.z},
            {"objective", d.objective},
            {"peak", stats(&SeriesStats::peak)},
            {"rms", stats(&SeriesStats::rms)},
            {"rms_force_coefficient", d.rms_force_coefficient},
            {"rms_torque_coefficient", d.rms_torque_coefficient}};
}

json series_summary_json(const SeriesSummary& s) {
    auto stats = [](const SeriesStats& v) { return json{{"peak", v.peak}, {"rms", v.rms}}; };
    return {{"unit", s.unit},
            {"rounding_below", kRoundingFraction * s.scale},
            {"initial", stats(s.initial)},
            {"balanced", stats(s.balanced)},
            {"peak_change_percent", percent_json(s.peak_change.percent)},
            {"peak_trend", trend_name(s.peak_change.trend)},
            {"rms_change_percent", percent_json(s.rms_change.percent)},
            {"rms_trend", trend_name(s.rms_change.trend)}};
}

// The summary of every series: peaks, RMS over one turn (each pose once) and the changes, as every output
// prints them.
json summary_json(const Summary& s) {
    json joints = json::object();
    for (const SeriesSummary& j : s.joints) joints[j.name] = series_summary_json(j);
    return {{"rms_over", "one turn, each pose once: the last state, the same pose as the first, left out"},
            {"torque", series_summary_json(s.torque)},
            {"force_x", series_summary_json(s.force_x)},
            {"force_y", series_summary_json(s.force_y)},
            {"force", series_summary_json(s.force)},
            {"motor_torque", series_summary_json(s.motor_torque)},
            {"joints", joints},
            {"peak_delivered_power_w", {{"initial", s.peak_power_initial}, {"balanced", s.peak_power_balanced}}}};
}

// One number per state, read off each state's value with `get`.
template <class T, class Get>
std::vector<double> per_state(const std::vector<T>& states, Get get) {
    std::vector<double> out;
    out.reserve(states.size());
    for (const T& state : states) out.push_back(get(state));
    return out;
}

// Every joint's load by name, its components named as the description names them.
json joints_json(const Solution& s, const DesignSolution& d) {
    json joints = json::object();
    for (std::size_t k = 0; k < s.joints.size(); ++k) {
        json components = json::object();
        for (std::size_t i = 0; i < s.joints[k].components.size(); ++i)
            components[s.joints[k].components[i]] = d.joint_loads[k].components[i];
        joints[s.joints[k].name] = components;
    }
    return joints;
}

json curves_json(const Solution& s, const DesignSolution& d) {
    const auto& c = d.coefficients;
    return {{"torque", per_state(d.shaking, [](const Screw& w) { return w(0); })},
            {"force_x", per_state(d.shaking, [](const Screw& w) { return w(1); })},
            {"force_y", per_state(d.shaking, [](const Screw& w) { return w(2); })},
            {"motor_torque", d.motor_torque},
            {"force_coefficient", per_state(c, [](const DimensionlessState& x) { return x.Pi4; })},
            {"torque_coefficient", per_state(c, [](const DimensionlessState& x) { return x.Pi5; })},
            {"joints", joints_json(s, d)}};
}

// Pi1..Pi3 depend on the kinematics only: the same for the initial and the balanced mechanism.
json kinematic_coefficients_json(const DesignSolution& d) {
    const auto& c = d.coefficients;
    return {{"Pi1", per_state(c, [](const DimensionlessState& x) { return x.Pi1; })},
            {"Pi2", per_state(c, [](const DimensionlessState& x) { return x.Pi2; })},
            {"Pi3", per_state(c, [](const DimensionlessState& x) { return x.Pi3; })}};
}

// The full set of kinematic groups by name: what each measures (a block's line carried by "ground" or a
// link), which of Pi1..Pi3 it is (the key only when it is one), its values.
json kinematic_groups_json(const Solution& s) {
    json groups = json::object();
    for (const KinematicGroup& g : s.kinematic_groups) {
        json group = {{"link", g.link}, {"kind", g.kind}, {"description", g.description}, {"values", g.values}};
        if (!g.angular()) group["carrier"] = g.carrier.empty() ? "ground" : g.carrier;
        if (!g.paper.empty()) group["paper"] = g.paper;
        groups[g.name] = std::move(group);
    }
    return groups;
}

// "O ground on crank (fx, fy); ...": which body acts on which, and in which components.
std::string joints_convention(const Solution& s) {
    std::string text = "the action of the first body on the second:";
    for (const JointInfo& j : s.joints) {
        std::string components;
        for (std::size_t i = 0; i < j.components.size(); ++i)
            components += fmt::format("{}{} [{}]", i ? ", " : "", j.components[i], j.units[i]);
        text += fmt::format(" {} {} on {} ({});", j.name, j.from, j.to, components);
    }
    // A slide's normal force is along its guide's direction turned by +90 degrees.
    for (const Guide& g : s.guides)
        if (g.fixed())
            text += fmt::format(" normal_force of {} is along S u = [{}, {}] (u its direction turned +90 deg);", g.name,
                                0.0 - g.direction.y(), g.direction.x());
        else
            text += fmt::format(" normal_force of {} is along S u (u the unit vector from {} to {} of {} at each state, "
                                "turned +90 deg);",
                                g.name, g.line_points.at(0), g.line_points.at(1), g.carrier);
    text += " couples counter-clockwise positive";
    return text;
}

json mechanism_json(const Solution& s) {
    json m = json::object();
    for (const Parameter& p : s.parameters)
        m[p.key] = p.values.size() == 1 ? json(p.values[0]) : json(p.values);
    return m;
}

json geometry_json(const Solution& s) {
    json joints = json::object();
    for (const NamedPoint& p : s.points) joints[p.name] = points_json(p.positions);
    json links = json::array();
    for (const Link& l : s.links) links.push_back({{"name", l.name}, {"joints", l.joints}});
    auto design = [&](const DesignSolution& d) {
        json masses = json::array();
        for (const PointMassTrack& t : d.point_masses)
            masses.push_back({{"link", s.links[static_cast<std::size_t>(t.link)].name},
                              {"mass", t.mass},
                              {"positions", points_json(t.positions)}});
        return json{{"point_masses", masses}, {"centre_of_mass", points_json(d.centre_of_mass)}};
    };
    json geometry = {{"joints", joints}, {"links", links}, {"initial", design(s.initial)}, {"balanced", design(s.balanced)}};
    // A fixed guide's line; a slot's carrier and the two of its points its line runs through (their positions
    // are under "joints").
    for (const Guide& g : s.guides)
        geometry[g.name] = g.fixed() ? json{{"point", point_json(g.point)}, {"direction", point_json(g.direction)}}
                                     : json{{"carrier", g.carrier}, {"line_points", g.line_points}};
    return geometry;
}

json optimizer_json(const OptimizerReport& r) {
    return {{"algorithm", r.algorithm},
            {"status", r.status},
            {"evaluations", r.evaluations},
            {"starts", r.starts},
            {"seconds", r.seconds},
            {"objective", r.objective},
            {"projected_gradient_norm", r.projected_gradient_norm},
            {"global", r.global},
            {"flat_directions", r.flat_directions}};
}

// Every number written must be finite: JSON has no inf or NaN (nlohmann writes null), and a CSV cell "inf"
// is no result. A non-finite number means the input checks let through a mechanism that doubles cannot
// compute; the run fails (exit 1) and nothing is written.
void require_finite(const json& value, const std::string& where) {
    if (value.is_number_float() && !std::isfinite(value.get<double>()))
        throw NumericError(fmt::format("results.json: {} is {}, not a finite number", where, value.get<double>()));
    if (value.is_object())
        for (auto it = value.begin(); it != value.end(); ++it) require_finite(it.value(), where + "." + it.key());
    if (value.is_array())
        for (std::size_t i = 0; i < value.size(); ++i) require_finite(value[i], fmt::format("{}[{}]", where, i));
}

// `value`, checked; `column()` names its column, only when needed.
template <class Column>
double finite(double value, std::string_view file, std::size_t row, Column column) {
    if (!std::isfinite(value))
        throw NumericError(fmt::format("{}: {} in row {} is {}, not a finite number", file, column(), row + 1, value));
    return value;
}

}  // namespace

std::string results_json(const Solution& s) {
    json names = json::array(), no_effect = json::array(), lower = json::array(), upper = json::array();
    for (const DesignVariable& v : s.design) {
        names.push_back(v.name);
        if (v.no_effect) no_effect.push_back(v.name);
        lower.push_back(v.lower);
        upper.push_back(v.upper);
    }
    const json results = {
        {"name", s.name},
        {"equibal_version", EQUIBAL_VERSION},
        {"linkage", s.linkage},
        {"design_variables", names},
        {"nu", s.nu},
        {"states", s.states},
        {"initial", design_point_json(s.initial, s.summary, [](const SeriesSummary& q) { return q.initial; })},
        {"balanced", design_point_json(s.balanced, s.summary, [](const SeriesSummary& q) { return q.balanced; })},
        {"bounds", {{"lower", lower}, {"upper", upper}}},
        {"reduction_percent",
         {{"torque", percent_json(s.summary.torque.peak_change.reduction())},
          {"force_x", percent_json(s.summary.force_x.peak_change.reduction())},
          {"force_y", percent_json(s.summary.force_y.peak_change.reduction())}}},
        {"summary", summary_json(s.summary)},
        {"no_effect", no_effect},
        {"optimizer", optimizer_json(s.optimizer)},
        {"mechanism", mechanism_json(s)},
        {"units",
         {{"z", "m"},
          {"objective", "1"},
          {"torque", "N m"},
          {"force", "N"},
          {"crank_angle", "deg"},
          {"coefficients", "1"},
          {"reduction", "%"},
          {"geometry", "m, kg"}}},
        {"curves",
         {{"crank_angle_deg", s.crank_angle_deg},
          {"initial", curves_json(s, s.initial)},
          {"balanced", curves_json(s, s.balanced)},
          {"dimensionless", kinematic_coefficients_json(s.initial)},
          {"kinematic_groups", kinematic_groups_json(s)},
          {"joints_convention", joints_convention(s)}}},
        {"geometry", geometry_json(s)},
    };
    for (auto it = results.begin(); it != results.end(); ++it) require_finite(it.value(), it.key());
    // Strings are valid UTF-8 here (the name is checked on input); replace rather than throw if one is not.
    return results.dump(2, ' ', false, json::error_handler_t::replace) + "\n";
}

std::string curves_csv(const Solution& s) {
    std::string out(kCurvesHeader);
    out += '\n';
    const DesignSolution &a = s.initial, &b = s.balanced;
    for (std::size_t j = 0; j < s.crank_angle_deg.size(); ++j) {
        const double row[] = {s.crank_angle_deg[j], a.shaking[j](0),   b.shaking[j](0),
                              a.shaking[j](1),      b.shaking[j](1),   a.shaking[j](2),
                              b.shaking[j](2),      a.motor_torque[j], b.motor_torque[j]};
        for (std::size_t c = 0; c < std::size(row); ++c)
            out += fmt::format("{}{}", c ? "," : "",
                               finite(row[c], "curves.csv", j, [&] { return column_name(kCurvesHeader, c); }));
        out += '\n';
    }
    return out;
}

std::string pareto_csv(const std::vector<ParetoPoint>& front, const std::vector<std::string>& design_names) {
    std::string out(kParetoHeader);
    for (const std::string& name : design_names) out += "," + name;
    out += '\n';
    for (const ParetoPoint& p : front) {
        std::vector<double> row = {p.nu,
                                   p.objective,
                                   p.rms_force_coefficient,
                                   p.rms_torque_coefficient,
                                   p.reduction_percent.torque,
                                   p.reduction_percent.force_x,
                                   p.reduction_percent.force_y};
        row.insert(row.end(), p.z.begin(), p.z.end());
        const std::size_t k = static_cast<std::size_t>(&p - front.data());
        for (std::size_t c = 0; c < row.size(); ++c) {
            auto column = [&] { return c < 7 ? column_name(kParetoHeader, c) : design_names.at(c - 7); };
            // A reduction from zero to rounding has no ratio (NaN): an empty cell.
            if (c >= 4 && c < 7 && std::isnan(row[c])) out += c ? "," : "";
            else out += fmt::format("{}{}", c ? "," : "", finite(row[c], "pareto.csv", k, column));
        }
        out += '\n';
    }
    return out;
}

namespace {

// Whether this process has Linux capability `cap` in its effective set (CAP_FOWNER lets it link and replace
// any file): read from /proc/self/status; without /proc, as root has it.
bool has_capability(int cap) {
    std::FILE* status = std::fopen("/proc/self/status", "re");
    if (status == nullptr) return ::geteuid() == 0;
    char line[256];
    unsigned long long effective = 0;
    bool found = false;
    while (!found && std::fgets(line, sizeof line, status) != nullptr)
        found = std::sscanf(line, "CapEff: %llx", &effective) == 1;
    std::fclose(status);
    return found ? ((effective >> cap) & 1u) != 0 : ::geteuid() == 0;
}

// fs.protected_hardlinks, as Debian sets it (1) where it cannot be read.
bool hardlinks_protected() {
    std::FILE* setting = std::fopen("/proc/sys/fs/protected_hardlinks", "re");
    if (setting == nullptr) return true;
    int value = 1;
    if (std::fscanf(setting, "%d", &value) != 1) value = 1;
    std::fclose(setting);
    return value != 0;
}

// Why the commit (io/output_transaction.hpp) could not replace or remove `name` in the folder open as
// `folder`, or nothing. The commit hard-links the old file into its staging folder, then renames the new one
// over it (or unlinks it): link(2) and rename(2) refuse with EPERM an immutable or append-only file, link(2)
// under fs.protected_hardlinks a file of another user that this one may not both read and write (or that is
// set-user-ID, or set-group-ID and group-executable), and rename(2) in a sticky folder a file that neither
// it nor the folder belongs to; CAP_FOWNER (root) overrides the ownership rules, not the attributes.
struct Rights {
    bool fowner = has_capability(CAP_FOWNER);
    bool protected_hardlinks = hardlinks_protected();
};
std::optional<std::string> replace_problem(int folder, const std::string& name, const Rights& rights) {
    const std::size_t slash = name.rfind('/');
    const std::string parent = slash == std::string::npos ? "." : name.substr(0, slash);
    const std::string leaf = name.substr(slash + 1);
    const int at = ::openat(folder, parent.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    if (at < 0) return std::nullopt;  // no such subfolder yet: nothing there to replace
    struct stat parent_status {}, s{};
    std::optional<std::string> problem;
    if (::fstat(at, &parent_status) == 0 && ::fstatat(at, leaf.c_str(), &s, AT_SYMLINK_NOFOLLOW) == 0) {
        const bool others = s.st_uid != ::geteuid() && !rights.fowner;
        if (S_ISDIR(s.st_mode)) {
            problem = "a folder of that name is in the way";
        } else if (const int fd = S_ISREG(s.st_mode) ? ::openat(at, leaf.c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK |
                                                                                     O_NOCTTY | O_CLOEXEC)
                                                      : -1;
                   fd >= 0) {
            int flags = 0;
            if (::ioctl(fd, FS_IOC_GETFLAGS, &flags) == 0 && (flags & (FS_IMMUTABLE_FL | FS_APPEND_FL)) != 0)
                problem = (flags & FS_IMMUTABLE_FL) ? "it is immutable (chattr +i; lsattr shows it)"
                                                    : "it is append-only (chattr +a; lsattr shows it)";
            ::close(fd);
        }
        const bool safe_to_link = S_ISREG(s.st_mode) && (s.st_mode & S_ISUID) == 0 &&
                                  (s.st_mode & (S_ISGID | S_IXGRP)) != (S_ISGID | S_IXGRP) &&
                                  ::faccessat(at, leaf.c_str(), R_OK | W_OK, AT_EACCESS) == 0;
        if (!problem && others && rights.protected_hardlinks && !safe_to_link)
            problem = fmt::format("it belongs to another user (uid {}), and fs.protected_hardlinks lets this one "
                                  "neither link nor replace it",
                                  s.st_uid);
        if (!problem && others && (parent_status.st_mode & S_ISVTX) != 0 && parent_status.st_uid != ::geteuid())
            problem = fmt::format("it belongs to another user (uid {}) in a sticky folder of another user", s.st_uid);
    }
    ::close(at);
    return problem;
}

}  // namespace

void check_output_folder(const fs::path& folder, const std::vector<std::string>& files,
                         const std::vector<StaleFiles>& stale) {
    std::error_code ec;
    const fs::file_status status = fs::status(folder, ec);
    if (fs::is_symlink(fs::symlink_status(folder, ec)) && !fs::exists(status))
        throw OutputError(fmt::format("cannot write results to {}: a symlink to {}, which does not exist (make that "
                                      "folder, or choose another --out)",
                                      escaped_path(folder.string()),
                                      escaped_path(fs::read_symlink(folder, ec).string())));
    if (fs::exists(status) && !fs::is_directory(status))
        throw OutputError(fmt::format("cannot write results to {}: it exists and is not a folder",
                                      escaped_path(folder.string())));
    // A folder name the file system cannot hold fails now, not after the computation.
    for (const fs::path& part : folder)
        if (part.native().size() > 255)
            throw OutputError(fmt::format("cannot write results to {}: a folder name longer than 255 bytes",
                                          escaped_path(folder.string())));
    // The folder, or the nearest existing folder above it that the run would create it in, must take a new
    // file (issue 14: a read-only folder failed only after minutes of computing). An unnamed temporary file
    // (O_TMPFILE) tests that without leaving anything; where the file system has none, access(2) says.
    fs::path existing = folder;
    while (!existing.empty() && !fs::exists(fs::symlink_status(existing, ec)) && existing.has_parent_path() &&
           existing.parent_path() != existing)
        existing = existing.parent_path();
    if (existing.empty() || !fs::exists(fs::symlink_status(existing, ec))) existing = ".";
    if (existing != folder && fs::is_symlink(fs::symlink_status(existing, ec)) && !fs::exists(fs::status(existing, ec)))
        throw OutputError(fmt::format("cannot write results to {}: {} is a symlink to {}, which does not exist",
                                      escaped_path(folder.string()), escaped_path(existing.string()),
                                      escaped_path(fs::read_symlink(existing, ec).string())));
    if (fs::is_directory(fs::status(existing, ec))) {
        int error = 0;
        const int fd = ::open(existing.c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, 0600);
        if (fd >= 0)
            ::close(fd);
        else if (errno != EOPNOTSUPP && errno != EISDIR && errno != EINVAL)
            error = errno;
        else if (::access(existing.c_str(), W_OK | X_OK) != 0)
            error = errno;
        if (error != 0)
            throw OutputError(fmt::format("cannot write results to {}: {} cannot be written: {}",
                                          escaped_path(folder.string()), escaped_path(existing.string()),
                                          std::strerror(error)));
    }
    // Subfolders the run writes into (frames/) must be real folders of it, or absent: a symlink there is
    // refused by the commit, so refuse it now.
    std::vector<std::string> replaced = files;
    for (const StaleFiles& s : stale) {
        const fs::path path = folder / s.subfolder;
        const fs::file_status sub = fs::symlink_status(path, ec);
        if (fs::is_symlink(sub))
            throw OutputError(fmt::format("cannot write {}: it is a symlink (the files go into a real folder there; "
                                          "remove it or choose another --out)",
                                          escaped_path(path.string())));
        if (fs::exists(sub) && !fs::is_directory(sub))
            throw OutputError(
                fmt::format("cannot write {}: a file of that name is in the way", escaped_path(path.string())));
        for (fs::directory_iterator it(path, ec), end; !ec && it != end; it.increment(ec))
            if (!it->is_symlink(ec) && it->is_regular_file(ec) && s.is_ours(it->path().filename().string()))
                replaced.push_back(s.subfolder + "/" + it->path().filename().string());
    }
    // Each file the commit replaces or removes, as the commit will find it.
    const int folder_fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (folder_fd < 0) return;  // not there yet: it holds nothing to replace
    const Rights rights;
    for (const std::string& name : replaced)
        if (const std::optional<std::string> problem = replace_problem(folder_fd, name, rights)) {
            ::close(folder_fd);
            throw OutputError(fmt::format("cannot replace {}: {}", escaped_path((folder / name).string()), *problem));
        }
    ::close(folder_fd);
}

void write_files(const fs::path& folder, const std::vector<OutputFile>& files, const std::vector<StaleFiles>& stale) {
    OutputTransaction transaction(folder);
    for (const OutputFile& file : files) transaction.add(file.name, file.content);
    for (const StaleFiles& s : stale) transaction.remove_stale(s.subfolder, s.is_ours);
    transaction.commit();
}

std::filesystem::path default_output_folder(const Problem& problem) {
    return fs::path("output") / problem.mechanism.name;
}

}  // namespace equibal::io
