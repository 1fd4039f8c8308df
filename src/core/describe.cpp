#include "describe.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "dynamics.hpp"

namespace equibal {

namespace {

// The moving bodies as the description's links: Solution::links[k] is body k + 1.
std::vector<Link> links_of(const LinkageModel& model) {
    std::vector<Link> links;
    for (std::size_t b = 1; b < model.bodies.size(); ++b) {
        const BodyModel& body = model.bodies[b];
        Link link{body.name, body.mass, {}, body.length, body.design_block, body.length_symbol};
        for (int p : body.points) link.joints.push_back(model.points[static_cast<std::size_t>(p)].name);
        links.push_back(std::move(link));
    }
    return links;
}

std::vector<JointInfo> joints_of(const LinkageModel& model) {
    auto body_name = [&](int body) { return model.bodies[static_cast<std::size_t>(body)].name; };
    std::vector<JointInfo> joints;
    for (const Coupling& c : model.network.couplings()) {
        JointInfo j{c.name, "", body_name(c.from), body_name(c.to), "", {}, {}};
        switch (c.kind) {
            case CouplingKind::Revolute:
                j.kind = "revolute";
                j.point = model.points[static_cast<std::size_t>(c.point)].name;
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

std::vector<DesignVariable> design_of(const LinkageModel& model, const DesignSpace& space, const std::vector<int>& no_effect) {
    std::vector<DesignVariable> design = model.design;
    for (std::size_t i = 0; i < design.size(); ++i) {
        const int k = static_cast<int>(i);
        design[i].lower = space.lower(k);
        design[i].upper = space.upper(k);
        design[i].no_effect = std::find(no_effect.begin(), no_effect.end(), k) != no_effect.end();
    }
    return design;
}

// The full set of kinematic groups, named and said from the model, with their values at every state.
std::vector<KinematicGroup> kinematic_groups_of(const LinkageModel& model, const KinematicData& data) {
    using Kind = KinematicGroupModel::Kind;
    std::vector<KinematicGroup> groups;
    for (std::size_t k = 0; k < model.kinematic_groups.size(); ++k) {
        const KinematicGroupModel& g = model.kinematic_groups[k];
        KinematicGroup out;
        out.link = model.bodies[static_cast<std::size_t>(g.body)].name;
        const std::string whose = "the " + out.link + "'s ";
        std::string line;
        if (g.guide >= 0) {
            const GuideModel& guide = model.guides[static_cast<std::size_t>(g.guide)];
            if (guide.carrier != 0) out.carrier = model.bodies[static_cast<std::size_t>(guide.carrier)].name;
            line = out.carrier.empty() ? " along its guide"
                                       : " along the " + out.carrier + "'s line, relative to the " + out.carrier + ",";
        }
        switch (g.kind) {
            case Kind::AngularVelocity:
                out.kind = "angular_velocity", out.description = whose + "angular velocity over omega";
                break;
            case Kind::AngularAcceleration:
                out.kind = "angular_acceleration", out.description = whose + "angular acceleration over omega^2";
                break;
            case Kind::VelocityAlongLine:
                out.kind = "velocity_along_line", out.description = whose + "velocity" + line + " over x omega";
                break;
            case Kind::AccelerationAlongLine:
                out.kind = "acceleration_along_line", out.description = whose + "acceleration" + line + " over x omega^2";
                break;
        }
        out.name = out.link + "_" + out.kind;
        for (std::size_t p = 0; p < 3; ++p)
            if (model.paper_groups[p] == static_cast<int>(k)) out.paper = "Pi" + std::to_string(p + 1);
        out.values.reserve(static_cast<std::size_t>(data.size()));
        for (int j = 0; j < data.size(); ++j) out.values.push_back(kinematic_group(model, data, j, g));
        groups.push_back(std::move(out));
    }
    return groups;
}

// One design's description: its curves, and the geometry and joint loads of every state.
DesignSolution design_solution(const PreparedProblem& p, const std::string& label, const DesignVector& z,
                               double objective, const Curves& c) {
    const LinkageModel& model = p.linkage;
    const KinematicData& data = p.kinematics;
    const CouplingNetwork& network = model.network;
    const int n = data.size();

    DesignSolution d;
    d.label = label;
    d.z.assign(z.data(), z.data() + z.size());
    d.objective = objective;
    d.motor_torque = c.motor_torque;
    d.coefficients = c.coefficients;
    d.rms_force_coefficient = c.rms_force_coefficient;
    d.rms_torque_coefficient = c.rms_torque_coefficient;

    // The point masses of each designed body in its frame (Sec. 2), then every point mass body with mass
    // (the slider) at its point. Solution::links[k] is body k + 1.
    struct LocalMasses {
        int body;
        std::array<PointMass, 3> masses;
    };
    std::vector<LocalMasses> local;
    std::vector<int> point_bodies;
    for (int body = 1; body < static_cast<int>(model.bodies.size()); ++body) {
        const BodyModel& b = model.bodies[static_cast<std::size_t>(body)];
        if (!b.designed()) continue;
        local.push_back({body, body_point_masses(model, body, z)});
        for (const PointMass& pm : local.back().masses) d.point_masses.push_back({body - 1, pm.mass, {}});
    }
    for (int body = 1; body < static_cast<int>(model.bodies.size()); ++body) {
        const BodyModel& b = model.bodies[static_cast<std::size_t>(body)];
        if (b.designed() || !(b.mass > 0.0)) continue;
        point_bodies.push_back(body);
        d.point_masses.push_back({body - 1, b.mass, {}});
    }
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
        d.shaking.emplace_back(c.torque[j], c.force_x[j], c.force_y[j]);

        // Geometry: each point mass carried by its body's motion; a point mass body's at its point.
        std::size_t track = 0;
        Vector2d first_moment = Vector2d::Zero();
        for (const LocalMasses& lm : local) {
            const LinkMotion motion = body_motion(model, data, j, lm.body);
            for (const PointMass& pm : lm.masses) {
                const Vector2d position = motion.point(pm.position);
                d.point_masses[track++].positions.push_back(position);
                first_moment += pm.mass * position;
            }
        }
        for (int body : point_bodies) {
            const BodyModel& b = model.bodies[static_cast<std::size_t>(body)];
            const Vector2d& position = data.position_of(j, b.points.at(0));
            d.point_masses[track++].positions.push_back(position);
            first_moment += b.mass * position;
        }
        d.centre_of_mass.push_back(first_moment / model.total_mass);

        // Joint loads: each coupling's unknowns and the screw of its action.
        const Eigen::Map<const Eigen::VectorXd> psi = c.joint_actions_at(j);
        const NetworkPose pose = network_pose(model, data, j);
        for (std::size_t k = 0; k < network.couplings().size(); ++k) {
            JointLoadSeries& s = d.joint_loads[k];
            const int first = network.first_unknown(static_cast<int>(k));
            for (std::size_t i = 0; i < s.components.size(); ++i) s.components[i][j] = psi(first + static_cast<int>(i));
            const Screw action = network.coupling_action(static_cast<int>(k), pose, psi);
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
    const LinkageModel& model = p.linkage;
    const KinematicData& data = p.kinematics;
    const int n = data.size();

    Solution s;
    s.name = p.problem.mechanism.name;
    s.linkage = model.kind;
    s.parameters = model.parameters(model.mechanism);
    s.words = model.words(model, data);
    s.nu = r.nu;
    s.states = n;
    s.omega = model.omega;
    s.total_mass = model.total_mass;
    s.crank_angle_deg = r.crank_angle_deg;
    s.characteristic_length = data.characteristic_length;
    s.links = links_of(model);
    for (std::size_t k = 0; k < model.points.size(); ++k) {
        NamedPoint point{model.points[k].name, model.points[k].fixed, {}};
        point.positions.reserve(n);
        for (int j = 0; j < n; ++j) point.positions.push_back(data.position_of(j, static_cast<int>(k)));
        s.points.push_back(std::move(point));
    }
    // Every guide: fixed to the ground, or a slot in a moving link given by two of its points.
    for (const GuideModel& g : model.guides) {
        Guide guide{g.name, model.bodies[static_cast<std::size_t>(g.body)].name, g.point, g.direction,
                    g.offset_from >= 0 ? model.points[static_cast<std::size_t>(g.offset_from)].name : "",
                    g.offset_symbol, g.carrier == 0 ? "" : model.bodies[static_cast<std::size_t>(g.carrier)].name, {}};
        if (g.line_points[0] >= 0)
            for (int k : g.line_points) guide.line_points.push_back(model.points[static_cast<std::size_t>(k)].name);
        s.guides.push_back(std::move(guide));
    }
    s.joints = joints_of(model);
    s.design = design_of(model, p.problem.design, r.no_effect);
    s.kinematic_groups = kinematic_groups_of(model, data);
    // A preset says Pi1..Pi3 in the paper's words; any other linkage as the members of the full set they are
    // (Pi_k = 0 when no member is, say a linkage whose only moving link is its crank).
    if (s.words.kinematic_groups.empty())
        for (const char* pi : {"Pi1", "Pi2", "Pi3"}) {
            const auto member = std::find_if(s.kinematic_groups.begin(), s.kinematic_groups.end(),
                                             [&](const KinematicGroup& g) { return g.paper == pi; });
            s.words.kinematic_groups.push_back(member == s.kinematic_groups.end() ? "zero" : member->description);
        }

    s.initial = design_solution(p, "initial", r.z_initial, r.objective_initial, r.initial);
    s.balanced = design_solution(p, "balanced", r.z_balanced, r.objective_balanced, r.balanced);
    s.summary = summary_of(s);
    s.optimizer = r.optimizer;
    return s;
}

}  // namespace equibal
