// The four-bar as an instance of the linkage model: ground with pivots O and D, a crank OB driven by the motor
// at O, a coupler BC and a rocker DC, all three designed; couplings O, B, C, D (revolute) and M (the motor):
// 9 unknowns for three moving bodies.

#include "kinematics.hpp"
#include "model.hpp"

namespace equibal {

namespace {

enum Body { kGround = 0, kCrank = 1, kCoupler = 2, kRocker = 3 };
enum Point { kO = 0, kB = 1, kC = 2, kD = 3 };

std::vector<Parameter> parameters_of(const Mechanism& mechanism) {
    const FourBar& f = mechanism.four_bar();
    std::vector<Parameter> rows = {
        {"crank_length_m", "l_1", "crank length", "m", {f.crank_length}},
        {"coupler_length_m", "l_2", "coupler length", "m", {f.coupler_length}},
        {"rocker_length_m", "l_3", "rocker length", "m", {f.rocker_length}},
        {"ground_length_m", "l_0", "ground link length |OD|", "m", {f.ground_length()}, true},
        {"crank_pivot_m", "O", "crank pivot", "m", {f.crank_pivot.x(), f.crank_pivot.y()}},
        {"rocker_pivot_m", "D", "rocker pivot", "m", {f.rocker_pivot.x(), f.rocker_pivot.y()}},
    };
    for (Parameter& p : speed_parameters(mechanism)) rows.push_back(std::move(p));
    rows.insert(rows.end(), {
        {"crank_mass_kg", "m_1", "crank mass", "kg", {f.crank_mass}},
        {"coupler_mass_kg", "m_2", "coupler mass", "kg", {f.coupler_mass}},
        {"rocker_mass_kg", "m_3", "rocker mass", "kg", {f.rocker_mass}},
    });
    for (Parameter& p : total_mass_and_triangle_parameters(mechanism)) rows.push_back(std::move(p));
    return rows;
}

// The sweep in q, then every point's motion. Pi1 and Pi2 are the rocker's angular velocity over omega and
// its angular acceleration over omega^2, Pi3 the coupler's angular acceleration over omega^2; x = |OD|.
KinematicData four_bar_kinematics(const LinkageModel& model, int states) {
    const FourBar& f = model.mechanism.four_bar();
    using L = FourBarLinkage;
    const KinematicSweep k = sweep(f, states, model.omega);
    const Vector2d O = f.crank_pivot, D = f.rocker_pivot;
    const double w = k.omega, x = f.ground_length();
    KinematicData data;
    data.omega = w;
    data.point_count = 4;
    data.crank_angle = k.crank_angle;
    // resize, not assign: every entry is set below (Eigen leaves a resized vector's values unset).
    for (auto* v : {&data.position, &data.velocity, &data.acceleration}) v->resize(4 * static_cast<std::size_t>(k.size()));
    data.kinematic_groups.reserve(states);
    data.characteristic_length.assign(states, x);
    for (int j = 0; j < k.size(); ++j) {
        const auto &q = k.q[j], &dq = k.dq[j], &ddq = k.ddq[j];
        Vector2d* p = &data.position[4 * static_cast<std::size_t>(j)];
        Vector2d* v = &data.velocity[4 * static_cast<std::size_t>(j)];
        Vector2d* a = &data.acceleration[4 * static_cast<std::size_t>(j)];
        p[kO] = O, p[kB] = L::B(q), p[kC] = L::C(q), p[kD] = D;
        v[kO] = Vector2d::Zero(), v[kB] = L::B(dq), v[kC] = L::C(dq), v[kD] = Vector2d::Zero();
        a[kO] = Vector2d::Zero(), a[kB] = L::B(ddq), a[kC] = L::C(ddq), a[kD] = Vector2d::Zero();
        // A link of constant length d turning at w_i: d x dd = w_i |d|^2 and d x ddd = alpha_i |d|^2.
        const Vector2d e = L::C(q) - D, d = L::C(q) - L::B(q);
        const double rocker_speed = cross(e, L::C(dq)) / e.squaredNorm();
        const double rocker_acceleration = cross(e, L::C(ddq)) / e.squaredNorm();
        const double coupler_acceleration = cross(d, Vector2d(L::C(ddq) - L::B(ddq))) / d.squaredNorm();
        data.kinematic_groups.push_back({rocker_speed / w, rocker_acceleration / (w * w), coupler_acceleration / (w * w), 0.0, 0.0});
    }
    return data;
}

// A crank-rocker's DC swings; a drag link's (the ground link the shortest) turns fully, as the crank does:
// said from its motion over the turn.
LinkageWords words_of(const LinkageModel& model, const KinematicData& data) {
    const std::string assembly = model.mechanism.four_bar().assembly == Assembly::Open ? "open" : "crossed";
    const bool drag_link = ground_pivot_motion(model, data, kRocker).turns_fully;
    return {drag_link ? "A crank $OB$ driven at constant speed by a motor at $O$, a coupler $BC$ and a second crank $DC$ "
                        "pivoted to the ground at $D$ (the link the tables call the rocker), which turns fully too: a "
                        "four-bar drag link (a double crank) in its " + assembly + " assembly."
                      : "A crank $OB$ driven at constant speed by a motor at $O$, a coupler $BC$ and a rocker $DC$ pivoted "
                        "to the ground at $D$: a four-bar linkage in its " + assembly + " assembly.",
            {"x_B", "y_B", "x_C", "y_C", "phi"},
            "the coupler's and the rocker's lengths, $B$ on the crank at the angle",
            "the ground link's length",
            {"O", "D"},
            {"the rocker's angular velocity over omega", "the rocker's angular acceleration over omega^2",
             "the coupler's angular acceleration over omega^2"}};
}

}  // namespace

PlanarLinkage four_bar_as_planar(const FourBar& f) {
    // The pose at crank angle 0 in the linkage's assembly.
    const FourBarLinkage::Coordinates q = FourBarLinkage(f).initial_guess(0.0);
    PlanarLinkage l;
    l.points = {{"O", f.crank_pivot, true}, {"B", FourBarLinkage::B(q), false}, {"C", FourBarLinkage::C(q), false},
                {"D", f.rocker_pivot, true}};
    l.links = {{"crank", {kO, kB}, f.crank_mass}, {"coupler", {kB, kC}, f.coupler_mass}, {"rocker", {kD, kC}, f.rocker_mass}};
    l.driver = kCrank - 1;
    l.reference_points = {kO, kD};
    return l;
}

LinkageModel four_bar_model(const Mechanism& mechanism) {
    const FourBar& f = mechanism.four_bar();
    // As the slider-crank: the planar model, then the preset's lengths, words, Table 1 and compiled sweep.
    LinkageModel model = planar_linkage_model(four_bar_as_planar(f), mechanism);
    model.kind = "four-bar";
    const double lengths[] = {f.crank_length, f.coupler_length, f.rocker_length};
    for (int body = kCrank; body <= kRocker; ++body) {
        model.bodies[static_cast<std::size_t>(body)].length = lengths[body - 1];
        model.bodies[static_cast<std::size_t>(body)].length_symbol = "l_" + std::to_string(body);
    }
    model.design_length = f.coupler_length;
    model.design_length_name = "coupler length";
    model.kinematics = four_bar_kinematics;
    model.parameters = parameters_of;
    model.words = words_of;
    return model;
}

}  // namespace equibal
