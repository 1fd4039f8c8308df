#pragma once
// The linkage model, in the manner of a const Model and a per-state Data: built once from the input, it is
// everything the solver loops over (bodies, points, guides, Davies' coupling network, the driver, the design
// variables) and everything the outputs say about the linkage (its words and Table 1). A linkage is an
// instance of it: core/slider_crank.cpp and core/four_bar.cpp each build one and solve its position analysis.
// After the kinematics (KinematicData below) nothing sees the generalised coordinates q.
#include <array>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "davies.hpp"
#include "equimomental.hpp"
#include "mechanism.hpp"
#include "planar_linkage.hpp"
#include "solution.hpp"
#include "values.hpp"

namespace equibal {

// A point of the linkage: a joint, or a ground pivot.
struct PointModel {
    std::string name;  // "O", "B", ...
    bool fixed = false;
};

// A body. Its frame has its origin at points[0] and its x axis towards points[1]; a body with one point is a
// point mass there (the slider). A designed body's inertia is three equal point masses set by its block of z.
struct BodyModel {
    std::string name;         // "ground", "crank", ...
    double mass = 0.0;        // [kg]
    std::vector<int> points;  // indices into LinkageModel::points, frame order
    double length = 0.0;      // |points[1] - points[0]| [m]; 0 for a point mass
    int design_block = -1;    // index in z of its (r, xC, yC); -1 when not designed
    std::string length_symbol;  // the paper's symbol of its length, "l_1"
    bool designed() const { return design_block >= 0; }
};

// A straight line along which a body's point slides: fixed to the ground, or carried by a moving body.
struct GuideModel {
    std::string name;   // "slide"
    int body = -1;      // the body that slides along it
    Vector2d point;     // a point of the line at the drawn pose [m]
    Vector2d direction; // unit, at the drawn pose
    int carrier = 0;    // the body that carries the line: 0, the ground, or a moving body
    std::array<int, 2> line_points{-1, -1};  // the carrier's two points through which the line runs, or -1
    int offset_from = -1;       // the fixed point whose distance from the line the figures dimension
    std::string offset_symbol;  // "e"
};

struct KinematicData;

// One of the kinematic groups of Sec. 3.1, for any linkage: a moving link's angular velocity over omega or
// its angular acceleration over omega^2 (each link with two or more points but the driver, which turns at
// omega), or a slide's block's velocity or acceleration along its line, relative to the line's carrier, over
// x omega or x omega^2 (x of Eq. 6-7 at that state).
struct KinematicGroupModel {
    enum class Kind { AngularVelocity, AngularAcceleration, VelocityAlongLine, AccelerationAlongLine } kind;
    int body = -1;   // the moving body it measures
    int guide = -1;  // a block's guide (index into LinkageModel::guides); -1 for a link's turning
};

struct LinkageModel {
    std::string kind;                 // "slider-crank", "four-bar": the linkage's name in words
    std::vector<BodyModel> bodies;    // [0] is the ground; cut k of Davies' network is around body k + 1
    std::vector<PointModel> points;
    std::vector<GuideModel> guides;
    std::vector<Vector2d> directions;  // the guides' directions at the drawn pose (KinematicData has them per state)
    bool slides_on_ground = true;      // every guide fixed to the ground: the network's slide directions never move
    CouplingNetwork network;          // the couplings between the bodies, named as the outputs name joints
    int motor_unknown = -1;           // index of the motor's torque on the driven body among the unknowns
    std::array<int, 2> characteristic_points{};  // x of Eq. 6-7 is the distance between these two points
    double design_length = 0.0;       // the length the optimiser measures design variables in [m]
    std::string design_length_name;   // what it is, in words: "coupler length" (a preset's), "lever length"
    std::vector<DesignVariable> design;  // one per entry of z: names, units, links and roles (bounds unset)
    double omega = 0.0;               // driver speed [rad/s]
    double total_mass = 0.0;          // m of Eq. 6-7 [kg]
    double triangle_orientation = 0.0;  // of every equimomental triangle in its link frame [rad]
    // The full set of kinematic groups, body by body, and which of them are the coefficients' Pi1, Pi2 and
    // Pi3 (-1: none, the group is 0): for the presets the paper's, the slider's or the rocker's and the
    // coupler's; for a planar file the last link's pair and the first designed link's after the driver.
    std::vector<KinematicGroupModel> kinematic_groups;
    std::array<int, 3> paper_groups{-1, -1, -1};
    Mechanism mechanism;              // the input it was built from: the geometry its functions below read
    PlanarLinkage planar;             // the linkage as points, links and slides: what the planar path solves
    // The linkage's own functions: its position analysis (Eq. 3-4) over one turn in `states` crank angles,
    // its inputs as Table 1 and results.json list them, and its words for the reports. Plain function
    // pointers, and the text built only when a solution is described: the model is built on every solve.
    KinematicData (*kinematics)(const LinkageModel& model, int states) = nullptr;
    std::vector<Parameter> (*parameters)(const Mechanism& mechanism) = nullptr;
    LinkageWords (*words)(const LinkageModel& model, const KinematicData& data) = nullptr;

    int design_size() const { return static_cast<int>(design.size()); }
};

// The model of a mechanism's linkage, built from the input once.
LinkageModel linkage_model(const Mechanism& mechanism);
// The model of a linkage given as points, links and slides (core/planar_model.cpp): its bodies, points,
// guides, Davies' network from its joints, its design variables, and its position analysis by the planar
// path. The presets build theirs with it and then keep their own words, Table 1 and compiled kinematics.
LinkageModel planar_linkage_model(const PlanarLinkage& linkage, const Mechanism& mechanism);
// A mechanism's linkage as points, links and slides: a preset's translation (its pose at crank angle 0), or the
// file's own.
PlanarLinkage preset_as_planar(const Mechanism& mechanism);
// The planar path's position analysis of any model that holds its PlanarLinkage.
KinematicData planar_kinematics(const LinkageModel& model, int states);

// Every point's position, velocity and acceleration at every state, and the kinematic groups Pi1..Pi3 of
// Sec. 3.1: the output of the position analysis, and all that later stages know of the motion.
struct KinematicData {
    double omega = 0.0;               // [rad/s]
    int point_count = 0;
    std::vector<double> crank_angle;  // [rad]
    std::vector<Vector2d> position, velocity, acceleration;  // [state * point_count + point]
    std::vector<DimensionlessState> kinematic_groups;        // Pi1..Pi3 per state (Pi4 = Pi5 = 0)
    std::vector<double> characteristic_length;               // x_j of Eq. 6-7 [m]
    int slide_count = 0;
    std::vector<Vector2d> direction;                         // each slide's unit direction [state * slide_count + slide]

    int size() const { return static_cast<int>(crank_angle.size()); }
    const Vector2d* positions(int j) const { return position.data() + static_cast<std::size_t>(j) * point_count; }
    std::span<const Vector2d> directions(int j) const {
        return {direction.data() + static_cast<std::size_t>(j) * slide_count, static_cast<std::size_t>(slide_count)};
    }
    const Vector2d& position_of(int j, int point) const { return positions(j)[point]; }
    const Vector2d& velocity_of(int j, int point) const {
        return velocity[static_cast<std::size_t>(j) * point_count + point];
    }
    const Vector2d& acceleration_of(int j, int point) const {
        return acceleration[static_cast<std::size_t>(j) * point_count + point];
    }
};

KinematicData kinematics(const LinkageModel& model, int states);

// The full set of a model's kinematic groups: for each moving body in order, its turning (two or more points,
// not the driver), then its sliding along each line it is the block of.
std::vector<KinematicGroupModel> kinematic_group_set(const LinkageModel& model);
// One group's value at state j, from the point motions: the one place every kinematic group is computed.
double kinematic_group(const LinkageModel& model, const KinematicData& data, int j, const KinematicGroupModel& group);
// How a body pivoted to the ground moves over the turn (the direction of its first two points): whether it
// turns fully (a crank) or swings (a rocker), and the angle it swings through [rad].
struct GroundPivotMotion {
    bool turns_fully = false;
    double swing = 0.0;
};
GroundPivotMotion ground_pivot_motion(const LinkageModel& model, const KinematicData& data, int body);

// Pi1, Pi2 and Pi3 at state j as the model's `paper_groups` pick them from the full set (Pi4 = Pi5 = 0).
DimensionlessState paper_kinematic_groups(const LinkageModel& model, const KinematicData& data, int j);

// A body's motion at state j in natural coordinates (its frame's origin and axis, and their accelerations).
// Inline: the regressor calls it for every body at every state.
inline LinkMotion body_motion(const LinkageModel& model, const KinematicData& data, int j, int body) {
    const BodyModel& b = model.bodies[static_cast<std::size_t>(body)];
    const int i = b.points[0], k = b.points[1];
    const Vector2d& ri = data.position_of(j, i);
    const Vector2d& ai = data.acceleration_of(j, i);
    return {ri, data.position_of(j, k) - ri, ai, data.acceleration_of(j, k) - ai, b.length};
}

// The inertial screw -m [p x a; a] of a point-mass body (one point) at state j.
inline Screw point_mass_inertial_screw(const BodyModel& body, const KinematicData& data, int j) {
    const int p = body.points[0];
    return -body.mass * force_screw(data.position_of(j, p), data.acceleration_of(j, p));
}

// A designed body's inertia at design z: its block (r, xC, yC) of z with its mass.
LinkInertia body_inertia(const BodyModel& body, const DesignVector& z);

// Table 1's rows that every linkage has: the speed (n, omega), after its geometry; the total moving mass and
// the triangles' orientation, after its masses. A linkage's `parameters` function puts its own rows around them.
std::vector<Parameter> speed_parameters(const Mechanism& mechanism);
std::vector<Parameter> total_mass_and_triangle_parameters(const Mechanism& mechanism);

// The design variables of a model's designed bodies, in the order of their blocks: (r_i, xC_i, yC_i) for
// the i-th designed body, with its name, unit and role.
std::vector<DesignVariable> design_variables(const LinkageModel& model);

// The inertial screw (Eq. 2) of a body at state j for design z: its equimomental triangle's for a designed
// body, its point mass's otherwise.
Screw body_inertial_screw(const LinkageModel& model, const KinematicData& data, int j, int body, const DesignVector& z);

// The design z read as whole links: their point masses in each designed body's frame (Sec. 2).
std::array<PointMass, 3> body_point_masses(const LinkageModel& model, int body, const DesignVector& z);

}  // namespace equibal
