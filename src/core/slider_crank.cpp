// The slider-crank of Fig. 2 as an instance of the linkage model: ground, crank OB, coupler BC and a slider
// at C on a straight guide; couplings O, B, C (revolute), P (the slide) and M (the motor at O).

#include "kinematics.hpp"
#include "model.hpp"

namespace equibal {

namespace {

enum Body { kGround = 0, kCrank = 1, kCoupler = 2, kSlider = 3 };
enum Point { kO = 0, kB = 1, kC = 2 };

std::vector<Parameter> parameters_of(const Mechanism& mechanism) {
    const SliderCrank& m = mechanism.slider_crank();
    const Vector2d u = m.slide_unit();
    const double offset = cross(u, m.crank_pivot - m.slider_line_point);
    std::vector<Parameter> rows = {
        {"crank_length_m", "l_1", "crank length", "m", {m.crank_length}},
        {"coupler_length_m", "l_2", "coupler length", "m", {m.coupler_length}},
        {"crank_pivot_m", "O", "crank pivot", "m", {m.crank_pivot.x(), m.crank_pivot.y()}},
        {"slider_line_point_m", "A", "point of the slide line", "m", {m.slider_line_point.x(), m.slider_line_point.y()}},
        {"slider_line_direction", "u_AC", "slide line direction", "1",
         {m.slider_line_direction.x(), m.slider_line_direction.y()}},
        {"slide_offset_m", "e", "offset of O from the slide line (left of u_AC positive)", "m", {offset}, true},
    };
    for (Parameter& p : speed_parameters(mechanism)) rows.push_back(std::move(p));
    rows.insert(rows.end(), {
        {"crank_mass_kg", "m_1", "crank mass", "kg", {m.crank_mass}},
        {"coupler_mass_kg", "m_2", "coupler mass", "kg", {m.coupler_mass}},
        {"slider_mass_kg", "m_3", "slider mass", "kg", {m.slider_mass}},
    });
    for (Parameter& p : total_mass_and_triangle_parameters(mechanism)) rows.push_back(std::move(p));
    return rows;
}

// The sweep in q, then every point's motion; Pi1 and Pi2 along the slide, Pi3 of the coupler, x = |OC|.
KinematicData slider_crank_kinematics(const LinkageModel& model, int states) {
    const SliderCrank& m = model.mechanism.slider_crank();
    using L = SliderCrankLinkage;
    const KinematicSweep k = sweep(m, states, model.omega);
    const Vector2d O = m.crank_pivot, u = m.slide_unit();
    const double w = k.omega;
    KinematicData data;
    data.omega = w;
    data.point_count = 3;
    data.crank_angle = k.crank_angle;
    // resize, not assign: every entry is set below (Eigen leaves a resized vector's values unset).
    for (auto* v : {&data.position, &data.velocity, &data.acceleration}) v->resize(3 * static_cast<std::size_t>(k.size()));
    data.kinematic_groups.reserve(states);
    data.characteristic_length.reserve(states);
    for (int j = 0; j < k.size(); ++j) {
        const auto &q = k.q[j], &dq = k.dq[j], &ddq = k.ddq[j];
        Vector2d* p = &data.position[3 * static_cast<std::size_t>(j)];
        Vector2d* v = &data.velocity[3 * static_cast<std::size_t>(j)];
        Vector2d* a = &data.acceleration[3 * static_cast<std::size_t>(j)];
        p[kO] = O, p[kB] = L::B(q), p[kC] = L::C(q);
        v[kO] = Vector2d::Zero(), v[kB] = L::B(dq), v[kC] = L::C(dq);
        a[kO] = Vector2d::Zero(), a[kB] = L::B(ddq), a[kC] = L::C(ddq);
        const double x = (L::C(q) - O).norm();
        const Vector2d d = L::C(q) - L::B(q), dd = L::C(ddq) - L::B(ddq);
        // |d| is constant, so the coupler's angular acceleration is (d x dd) / |d|^2.
        const double alpha = cross(d, dd) / d.squaredNorm();
        data.kinematic_groups.push_back({u.dot(L::C(dq)) / (x * w), u.dot(L::C(ddq)) / (x * w * w), alpha / (w * w), 0.0, 0.0});
        data.characteristic_length.push_back(x);
    }
    return data;
}

LinkageWords words_of(const LinkageModel&, const KinematicData&) {
    return {"A crank $OB$ driven at constant speed by a motor at $O$, a coupler $BC$ and a slider at $C$ on a "
            "straight guide (the paper's Fig. 2).",
            {"x_B", "y_B", "x_C", "y_C", "phi"},
            "the coupler's length, $C$ on the slide line, $B$ on the crank at the angle",
            "the slider's distance",
            {"O", "C"},
            {"the slider's velocity along the slide over x omega", "the slider's acceleration along the slide over x omega^2",
             "the coupler's angular acceleration over omega^2"}};
}

}  // namespace

PlanarLinkage slider_crank_as_planar(const SliderCrank& m) {
    // The pose at crank angle 0, the slider ahead of B: the assembly the compiled sweep keeps.
    const SliderCrankLinkage::Coordinates q = SliderCrankLinkage(m).initial_guess(0.0);
    PlanarLinkage l;
    l.points = {{"O", m.crank_pivot, true}, {"B", SliderCrankLinkage::B(q), false}, {"C", SliderCrankLinkage::C(q), false}};
    l.links = {{"crank", {kO, kB}, m.crank_mass}, {"coupler", {kB, kC}, m.coupler_mass}, {"slider", {kC}, m.slider_mass}};
    l.slides = {{"P", kSlider - 1, kGroundBody, {-1, -1}, m.slider_line_point, m.slide_unit()}};
    l.driver = kCrank - 1;
    l.reference_points = {kO, kC};
    return l;
}

LinkageModel slider_crank_model(const Mechanism& mechanism) {
    const SliderCrank& m = mechanism.slider_crank();
    // The planar model of its points, links and slide; then the preset's own lengths (as given, not as
    // recomputed from the pose), words, Table 1 and its compiled position analysis, which gives the planar
    // path's motion to rounding (tests/test_planar.cpp).
    LinkageModel model = planar_linkage_model(slider_crank_as_planar(m), mechanism);
    model.kind = "slider-crank";
    model.bodies[kCrank].length = m.crank_length;
    model.bodies[kCrank].length_symbol = "l_1";
    model.bodies[kCoupler].length = m.coupler_length;
    model.bodies[kCoupler].length_symbol = "l_2";
    model.guides[0].name = "slide";
    model.guides[0].offset_from = kO;
    model.guides[0].offset_symbol = "e";
    model.design_length = m.coupler_length;
    model.design_length_name = "coupler length";
    model.kinematics = slider_crank_kinematics;
    model.parameters = parameters_of;
    model.words = words_of;
    return model;
}

}  // namespace equibal
