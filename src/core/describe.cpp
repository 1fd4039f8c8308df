#include "describe.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "dynamics.hpp"

namespace equibal {

namespace {

std::string name_of(Body body) { return std::string(kBodyNames[body]); }

std::vector<Parameter> parameters_of(const Mechanism& m) {
    const Vector2d u = m.slide_unit();
    const double offset = cross(u, m.crank_pivot - m.slider_line_point);
    return {
        {"crank_length_m", "l_1", "crank length", "m", {m.crank_length}},
        {"coupler_length_m", "l_2", "coupler length", "m", {m.coupler_length}},
        {"crank_pivot_m", "O", "crank pivot", "m", {m.crank_pivot.x(), m.crank_pivot.y()}},
        {"slider_line_point_m", "A", "point of the slide line", "m", {m.slider_line_point.x(), m.slider_line_point.y()}},
        {"slider_line_direction", "u_AC", "slide line direction", "1",
         {m.slider_line_direction.x(), m.slider_line_direction.y()}},
        {"slide_offset_m", "e", "offset of O from the slide line (left of u_AC positive)", "m", {offset}},
        {"speed_rpm", "n", "crank speed", "rpm", {m.speed_rpm}},
        {"omega_rad_per_s", "omega", "crank angular speed", "rad/s", {m.omega()}},
        {"crank_mass_kg", "m_1", "crank mass", "kg", {m.crank_mass}},
        {"coupler_mass_kg", "m_2", "coupler mass", "kg", {m.coupler_mass}},
        {"slider_mass_kg", "m_3", "slider mass", "kg", {m.slider_mass}},
        {"total_mass_kg", "m", "total moving mass (Eq. 6-7)", "kg", {m.total_mass()}},
        {"triangle_orientation_deg", "gamma", "orientation of the point-mass triangles", "deg",
         {m.triangle_orientation * 180.0 / std::numbers::pi}},
    };
}

std::vector<Link> links_of(const Mechanism& m) {
    const auto designed = designed_links(m);
    return {{name_of(kCrank), m.crank_mass, {"O", "B"}, m.crank_length, designed[0].block, "l_1"},
            {name_of(kCoupler), m.coupler_mass, {"B", "C"}, m.coupler_length, designed[1].block, "l_2"},
            {name_of(kSlider), m.slider_mass, {"C"}, 0.0, -1, ""}};
}

std::vector<JointInfo> joints_of() {
    const CouplingNetwork& network = slider_crank_network();
    std::vector<JointInfo> joints;
    for (const Coupling& c : network.couplings()) {
        JointInfo j{c.name, "", name_of(static_cast<Body>(c.from)), name_of(static_cast<Body>(c.to)), "", {}, {}};
        switch (c.kind) {
            case CouplingKind::Revolute:
                j.kind = "revolute";
                j.point = std::string(kPointNames[static_cast<std::size_t>(c.point)]);
                j.components = {"fx", "fy"};
                j.units = {"N", "N"};
                break;
            case CouplingKind::Prismatic:
                j.kind = "prismatic";
                j.components = {"normal_force", "couple"};
                j.units = {"N", "N m"};
                break;
            case CouplingKind::Couple:
                j.kind = "motor";
                j.components = {"torque"};
                j.units = {"N m"};
                break;
        }
        joints.push_back(std::move(j));
    }
    return joints;
}

std::vector<DesignVariable> design_of(const Problem& p, const std::vector<int>& no_effect) {
    static constexpr std::array<const char*, 3> kRoles = {"radius of gyration about the normal axis",
                                                          "centre of mass x in the link frame",
                                                          "centre of mass y in the link frame"};
    static constexpr std::array<DesignVariable::Quantity, 3> kQuantities = {
        DesignVariable::Quantity::Radius, DesignVariable::Quantity::CentreX, DesignVariable::Quantity::CentreY};
    std::vector<DesignVariable> design;
    for (const DesignedLink& link : designed_links(p.mechanism)) {
        const char* link_name = link.block == kCrankBlock ? "crank" : "coupler";
        for (int k = 0; k < 3; ++k) {
            const int i = link.block + k;
            const bool without = std::find(no_effect.begin(), no_effect.end(), i) != no_effect.end();
            design.push_back({std::string(kDesignNames[static_cast<std::size_t>(i)]), "m", link_name, kRoles[k],
                              kQuantities[k], p.design.lower(i), p.design.upper(i), without});
        }
    }
    return design;
}

// One design's description: its curves, and the geometry and joint loads of every state.
DesignSolution design_solution(const PreparedProblem& p, const std::string& label, const DesignVector& z,
                               double objective, const Curves& c) {
    const Mechanism& m = p.problem.mechanism;
    const CouplingNetwork& network = slider_crank_network();
    const int n = p.kinematics.size();

    DesignSolution d;
    d.label = label;
    d.z.assign(z.data(), z.data() + z.size());
    d.objective = objective;
    d.motor_torque = c.motor_torque;
    d.coefficients = c.coefficients;
    d.rms_force_coefficient = c.rms_force_coefficient;
    d.rms_torque_coefficient = c.rms_torque_coefficient;

    // The point masses of each designed link in its frame (Sec. 2), then the slider's mass at C.
    struct LocalMasses {
        int link;  // index into links_of()
        std::array<PointMass, 3> masses;
    };
    std::vector<LocalMasses> local;
    const auto designed = designed_links(m);
    for (std::size_t k = 0; k < designed.size(); ++k) {
        local.push_back({static_cast<int>(k), equimomental_triangle(link_inertia(designed[k], z), m.triangle_orientation)});
        for (const PointMass& pm : local.back().masses) d.point_masses.push_back({static_cast<int>(k), pm.mass, {}});
    }
    const bool slider_has_mass = m.slider_mass > 0.0;
    if (slider_has_mass) d.point_masses.push_back({kSlider - 1,  // links are the moving bodies in order
                                                    m.slider_mass, {}});
    for (PointMassTrack& t : d.point_masses) t.positions.reserve(n);

    d.shaking.reserve(n);
    d.centre_of_mass.reserve(n);
    d.joint_loads.resize(network.couplings().size());
    for (std::size_t k = 0; k < network.couplings().size(); ++k) {
        JointLoadSeries& s = d.joint_loads[k];
        s.components.assign(network.couplings()[k].unknowns(), std::vector<double>(n));
        s.action.reserve(n);
        s.force_magnitude.reserve(n);
    }

    for (int j = 0; j < n; ++j) {
        const SliderCrankState state = state_at(m, p.kinematics, j);
        d.shaking.emplace_back(c.torque[j], c.force_x[j], c.force_y[j]);

        // Geometry: each point mass carried by its link's motion; the slider's at C.
        std::size_t track = 0;
        Vector2d first_moment = Vector2d::Zero();
        for (const LocalMasses& lm : local) {
            const LinkMotion& motion = lm.link == 0 ? state.crank : state.coupler;
            for (const PointMass& pm : lm.masses) {
                const Vector2d position = motion.point(pm.position);
                d.point_masses[track++].positions.push_back(position);
                first_moment += pm.mass * position;
            }
        }
        if (slider_has_mass) {
            d.point_masses[track].positions.push_back(state.points[kPointC]);
            first_moment += m.slider_mass * state.points[kPointC];
        }
        d.centre_of_mass.push_back(first_moment / m.total_mass());

        // Joint loads: each coupling's unknowns and the screw of its action.
        const JointActions& psi = c.joint_actions[j];
        for (std::size_t k = 0; k < network.couplings().size(); ++k) {
            JointLoadSeries& s = d.joint_loads[k];
            const int first = network.first_unknown(static_cast<int>(k));
            for (std::size_t i = 0; i < s.components.size(); ++i) s.components[i][j] = psi(first + static_cast<int>(i));
            const Screw action = network.coupling_action(static_cast<int>(k), state.pose(), psi);
            s.action.push_back(action);
            s.force_magnitude.push_back(action.tail<2>().norm());
        }
    }
    return d;
}

// The series of one design that the summary covers, in the summary's order.
struct SummarySeries {
    std::vector<double> force;  // |F_sh| per state
    std::vector<std::vector<double>> joints;  // per joint: |force| (or the motor's torque) per state
};

SummarySeries summary_series(const DesignSolution& d, const std::vector<JointInfo>& joints) {
    SummarySeries out;
    out.force.reserve(d.shaking.size());
    for (const Screw& w : d.shaking) out.force.push_back(w.tail<2>().norm());
    for (std::size_t k = 0; k < joints.size(); ++k)
        out.joints.push_back(joints[k].kind == "motor" ? d.joint_loads[k].components[0] : d.joint_loads[k].force_magnitude);
    return out;
}

std::vector<double> component(const std::vector<Screw>& shaking, int k) {
    std::vector<double> out;
    out.reserve(shaking.size());
    for (const Screw& w : shaking) out.push_back(w(k));
    return out;
}

Summary summary_of(const Solution& s) {
    double longest = 0.0;
    for (const Link& l : s.links) longest = std::max(longest, l.length);
    Summary out;
    out.scales = rounding_scales(s.total_mass, longest, s.omega);
    const double F = out.scales.force, T = out.scales.torque;
    const DesignSolution &a = s.initial, &b = s.balanced;
    out.torque = summarize("torque", "N m", T, component(a.shaking, 0), component(b.shaking, 0));
    out.force_x = summarize("force_x", "N", F, component(a.shaking, 1), component(b.shaking, 1));
    out.force_y = summarize("force_y", "N", F, component(a.shaking, 2), component(b.shaking, 2));
    const SummarySeries sa = summary_series(a, s.joints), sb = summary_series(b, s.joints);
    out.force = summarize("force", "N", F, sa.force, sb.force);
    out.motor_torque = summarize("motor_torque", "N m", T, a.motor_torque, b.motor_torque);
    for (std::size_t k = 0; k < s.joints.size(); ++k) {
        const bool motor = s.joints[k].kind == "motor";
        out.joints.push_back(summarize(s.joints[k].name, motor ? "N m" : "N", motor ? T : F, sa.joints[k], sb.joints[k]));
    }
    out.peak_power_initial = peak_delivered_power(a.motor_torque, s.omega);
    out.peak_power_balanced = peak_delivered_power(b.motor_torque, s.omega);
    return out;
}

}  // namespace

Solution describe(const PreparedProblem& p, const BalancingResult& r) {
    const Problem& problem = p.problem;
    const Mechanism& m = problem.mechanism;
    const int n = p.kinematics.size();

    Solution s;
    s.name = m.name;
    s.linkage = "slider-crank";
    s.parameters = parameters_of(m);
    s.words = {"A crank $OB$ driven at constant speed by a motor at $O$, a coupler $BC$ and a slider at $C$ on a "
               "straight guide (the paper's Fig. 2).",
               {"x_B", "y_B", "x_C", "y_C", "phi"},
               "the coupler's length, $C$ on the slide line, $B$ on the crank at the angle",
               "the slider's distance",
               {"O", "C"}};
    s.nu = r.nu;
    s.states = n;
    s.omega = m.omega();
    s.total_mass = m.total_mass();
    s.crank_angle_deg = r.crank_angle_deg;
    s.characteristic_length = p.model.slider_distance;
    s.links = links_of(m);

    using L = SliderCrankLinkage;
    NamedPoint O{"O", true, std::vector<Vector2d>(n, m.crank_pivot)}, B{"B", false, {}}, C{"C", false, {}};
    B.positions.reserve(n);
    C.positions.reserve(n);
    for (const auto& q : p.kinematics.q) {
        B.positions.push_back(L::B(q));
        C.positions.push_back(L::C(q));
    }
    s.points = {std::move(O), std::move(B), std::move(C)};
    s.guides = {{"slide", name_of(kSlider), m.slider_line_point, m.slide_unit(), "O", "e"}};
    s.joints = joints_of();
    s.design = design_of(problem, r.no_effect);

    s.initial = design_solution(p, "initial", r.z_initial, r.objective_initial, r.initial);
    s.balanced = design_solution(p, "balanced", r.z_balanced, r.objective_balanced, r.balanced);
    s.summary = summary_of(s);
    s.optimizer = r.optimizer;
    return s;
}

}  // namespace equibal
