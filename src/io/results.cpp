#include "io/results.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <numbers>
#include <random>

#include <fmt/format.h>

namespace equibal::io {

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

json vector_json(const DesignVector& z) { return json(std::vector<double>(z.data(), z.data() + z.size())); }
json point_json(const Vector2d& p) { return json::array({p.x(), p.y()}); }
json peaks_json(const Peaks& p) { return {{"torque", p.torque}, {"force_x", p.force_x}, {"force_y", p.force_y}}; }

json design_point_json(const DesignVector& z, double objective, const Curves& c) {
    return {{"z", vector_json(z)},
            {"objective", objective},
            {"peak", peaks_json(c.peak)},
            {"rms_force_coefficient", c.rms_force_coefficient},
            {"rms_torque_coefficient", c.rms_torque_coefficient}};
}

// One number per state, read off each state's value with `get`.
template <class T, class Get>
std::vector<double> per_state(const std::vector<T>& states, Get get) {
    std::vector<double> out;
    out.reserve(states.size());
    for (const T& state : states) out.push_back(get(state));
    return out;
}

// One component of psi at every state.
std::vector<double> joint_component(const Curves& c, int index) {
    return per_state(c.joint_actions, [index](const JointActions& psi) { return psi(index); });
}

// The joints' unknowns by name, with their places in psi taken from the network itself.
json joints_json(const Curves& c) {
    const CouplingNetwork& network = slider_crank_network();
    auto first = [&](const char* name) { return network.first_unknown(network.coupling_index(name)); };
    json joints = json::object();
    for (const char* name : {"O", "B", "C"})
        joints[name] = {{"fx", joint_component(c, first(name))}, {"fy", joint_component(c, first(name) + 1)}};
    joints["P"] = {{"normal_force", joint_component(c, first("P"))}, {"couple", joint_component(c, first("P") + 1)}};
    return joints;
}

json curves_json(const Curves& c) {
    const auto& d = c.coefficients;
    return {{"torque", c.torque},
            {"force_x", c.force_x},
            {"force_y", c.force_y},
            {"motor_torque", c.motor_torque},
            {"force_coefficient", per_state(d, [](const DimensionlessState& s) { return s.Pi4; })},
            {"torque_coefficient", per_state(d, [](const DimensionlessState& s) { return s.Pi5; })},
            {"joints", joints_json(c)}};
}

// Pi1..Pi3 depend on the kinematics only: the same for the initial and the balanced mechanism.
json kinematic_coefficients_json(const Curves& c) {
    const auto& d = c.coefficients;
    return {{"Pi1", per_state(d, [](const DimensionlessState& s) { return s.Pi1; })},
            {"Pi2", per_state(d, [](const DimensionlessState& s) { return s.Pi2; })},
            {"Pi3", per_state(d, [](const DimensionlessState& s) { return s.Pi3; })}};
}

json mechanism_json(const Mechanism& m) {
    return {{"crank_length_m", m.crank_length},
            {"coupler_length_m", m.coupler_length},
            {"crank_pivot_m", point_json(m.crank_pivot)},
            {"slider_line_point_m", point_json(m.slider_line_point)},
            {"slider_line_direction", point_json(m.slider_line_direction)},
            {"speed_rpm", m.speed_rpm},
            {"omega_rad_per_s", m.omega()},
            {"crank_mass_kg", m.crank_mass},
            {"coupler_mass_kg", m.coupler_mass},
            {"slider_mass_kg", m.slider_mass},
            {"total_mass_kg", m.total_mass()},
            {"triangle_orientation_deg", m.triangle_orientation * 180.0 / std::numbers::pi}};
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

json design_names_json() {
    json names = json::array();
    for (std::string_view name : kDesignNames) names.push_back(std::string(name));
    return names;
}

std::string random_suffix() {
    static std::mt19937_64 generator{std::random_device{}()};
    return fmt::format("{:016x}", generator());
}

void write_whole_file(const fs::path& path, const std::string& content) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    if (!out) throw OutputError(fmt::format("cannot create {}: {}", path.string(), std::strerror(errno)));
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.close();
    if (!out) throw OutputError(fmt::format("cannot write {}: {}", path.string(), std::strerror(errno)));
}

}  // namespace

nlohmann::json results_json(const Problem& problem, const BalancingResult& r) {
    json no_effect = json::array();
    for (int i : r.no_effect) no_effect.push_back(std::string(kDesignNames[static_cast<std::size_t>(i)]));

    return {
        {"name", problem.mechanism.name},
        {"equibal_version", EQUIBAL_VERSION},
        {"design_variables", design_names_json()},
        {"nu", problem.settings.nu},
        {"states", problem.settings.states},
        {"initial", design_point_json(r.z_initial, r.objective_initial, r.initial)},
        {"balanced", design_point_json(r.z_balanced, r.objective_balanced, r.balanced)},
        {"bounds", {{"lower", vector_json(problem.design.lower)}, {"upper", vector_json(problem.design.upper)}}},
        {"reduction_percent", peaks_json(r.reduction_percent)},
        {"no_effect", no_effect},
        {"optimizer", optimizer_json(r.optimizer)},
        {"mechanism", mechanism_json(problem.mechanism)},
        {"units",
         {{"z", "m"},
          {"objective", "1"},
          {"torque", "N m"},
          {"force", "N"},
          {"crank_angle", "deg"},
          {"coefficients", "1"},
          {"reduction", "%"}}},
        {"curves",
         {{"crank_angle_deg", r.crank_angle_deg},
          {"initial", curves_json(r.initial)},
          {"balanced", curves_json(r.balanced)},
          {"dimensionless", kinematic_coefficients_json(r.initial)},
          {"joints_convention",
           "the action of the first body on the second: O ground on crank, B crank on coupler, C coupler on "
           "slider, P ground on slider (normal_force along S u_AC, couple); forces [N], couples [N m]"}}},
    };
}

std::string curves_csv(const BalancingResult& r) {
    std::string out(kCurvesHeader);
    out += '\n';
    for (std::size_t j = 0; j < r.crank_angle_deg.size(); ++j)
        out += fmt::format("{},{},{},{},{},{},{},{},{}\n", r.crank_angle_deg[j], r.initial.torque[j],
                           r.balanced.torque[j], r.initial.force_x[j], r.balanced.force_x[j], r.initial.force_y[j],
                           r.balanced.force_y[j], r.initial.motor_torque[j], r.balanced.motor_torque[j]);
    return out;
}

std::string pareto_csv(const std::vector<ParetoPoint>& front) {
    std::string out(kParetoHeader);
    out += '\n';
    for (const ParetoPoint& p : front)
        out += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{}\n", p.nu, p.objective, p.rms_force_coefficient,
                           p.rms_torque_coefficient, p.reduction_percent.torque, p.reduction_percent.force_x,
                           p.reduction_percent.force_y, p.z(0), p.z(1), p.z(2), p.z(3), p.z(4), p.z(5));
    return out;
}

void check_output_folder(const fs::path& folder) {
    std::error_code ec;
    const fs::file_status status = fs::status(folder, ec);
    if (fs::exists(status) && !fs::is_directory(status))
        throw OutputError(fmt::format("cannot write results to {}: it exists and is not a folder", folder.string()));
}

void write_files(const fs::path& folder, const std::vector<OutputFile>& files) {
    check_output_folder(folder);
    std::error_code ec;
    const bool existed = fs::exists(fs::status(folder, ec));
    if (!existed && !fs::create_directories(folder, ec) && ec)
        throw OutputError(fmt::format("cannot create the output folder {}: {}", folder.string(), ec.message()));

    std::vector<fs::path> temporaries;
    auto clean_up = [&] {
        std::error_code ignored;
        for (const fs::path& t : temporaries) fs::remove(t, ignored);
        if (!existed) fs::remove(folder, ignored);  // only if still empty: nothing of ours made it
    };
    try {
        for (const OutputFile& file : files) {
            temporaries.push_back(folder / fmt::format(".{}.{}.tmp", file.name, random_suffix()));
            write_whole_file(temporaries.back(), file.content);
        }
    } catch (...) {
        clean_up();
        throw;
    }
    // A rename onto a folder would fail half-way through, after earlier files were replaced: refuse first.
    for (const OutputFile& file : files) {
        const fs::path target = folder / file.name;
        if (fs::is_directory(fs::symlink_status(target, ec))) {
            clean_up();
            throw OutputError(fmt::format("cannot write {}: a folder of that name is in the way", target.string()));
        }
    }
    for (std::size_t k = 0; k < files.size(); ++k) {
        const fs::path target = folder / files[k].name;
        fs::rename(temporaries[k], target, ec);
        if (ec) {
            temporaries.erase(temporaries.begin(), temporaries.begin() + static_cast<std::ptrdiff_t>(k));
            clean_up();
            throw OutputError(fmt::format("cannot write {}: {}", target.string(), ec.message()));
        }
    }
}

std::filesystem::path default_output_folder(const Problem& problem) {
    return fs::path("output") / problem.mechanism.name;
}

}  // namespace equibal::io
