#pragma once
// The description of a solved problem: the seam between the solver and every output (docs/design.md).
//
// One function in core (describe(), core/describe.hpp) fills it from the prepared problem and the balancing
// result; writers (src/io) and renderers (src/render) read it and nothing else of the solver. It names no
// slider-crank internals: links are an indexed collection with named joints, points are named, joint loads
// are named with the bodies they act between, and the mechanism's inputs are a list of labelled parameters.
// A new linkage changes core (and the input schema), never a writer or a renderer.
//
// Conventions: positions in metres in the global frame; a planar screw is [moment about the global origin,
// fx, fy] (counter-clockwise positive); every per-state series has one entry per state, in the order of
// `crank_angle_deg`, whose first and last states are the same pose (0 and 360 degrees).
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "planar.hpp"
#include "summary.hpp"
#include "values.hpp"

namespace equibal {

// One input of the mechanism, for Table 1 and results.json: e.g. {"crank_length_m", "l_1", "crank length",
// "m", {0.25}}. Points and directions have two values.
struct Parameter {
    std::string key;          // the results.json key (units in the name, as the file has always had them)
    std::string symbol;       // the paper's symbol, plain text with "_" for a subscript: "l_1", "m_3", "u_AC"
    std::string description;  // lowercase words: "crank length"
    std::string unit;         // "m", "kg", "rpm", "rad/s", "deg", "1"
    std::vector<double> values;
    bool derived = false;     // it follows from the other inputs (the offset e, omega, m): not an input itself
};

// A body of the mechanism that moves. Its frame has its x axis from joints[0] to joints[1] (when it has two).
struct Link {
    std::string name;                 // "crank", "coupler", "slider"
    double mass = 0.0;                // [kg]
    std::vector<std::string> joints;  // the named points it carries, in frame order: {"O", "B"}
    double length = 0.0;              // distance between its two joints [m]; 0 for a link with one joint
    int design_block = -1;            // index in z of its (r, xC, yC), or -1 when it is not designed
    std::string length_symbol;        // the paper's symbol of its length, "l_1"; "" for a link with one joint
};

// A point of the linkage, its position at every state (a fixed point repeats its position).
struct NamedPoint {
    std::string name;  // "O", "B", "C"
    bool fixed = false;
    std::vector<Vector2d> positions;  // [m]
};

// A straight guide (a slide's line): a point on it and its unit direction at the drawn pose, and the body
// that carries it. A guide fixed to the ground keeps that line; a slot in a moving link (the shaper's lever)
// turns with it: its line runs through two of the carrier's points at every state, from the first to the
// second, so that a renderer finds it at any pose from the points alone.
struct Guide {
    std::string name;  // "slide"
    std::string link;  // the link that moves along it (its block is at the link's first joint)
    Vector2d point;    // [m], at the first state for a guide on a moving link
    Vector2d direction;  // unit, likewise
    // Where the guide's offset is measured from (a fixed point, e.g. the crank pivot) and its symbol ("e"):
    // the figures dimension it.
    std::string offset_from, offset_symbol;
    std::string carrier;  // the moving link that carries the line, or "" for a guide fixed to the ground
    std::vector<std::string> line_points;  // the carrier's two points the line runs through; may be empty on the ground
    bool fixed() const { return carrier.empty(); }
};

// A coupling whose action the solve gives: the action of body `from` on body `to`. Its components are the
// magnitudes of its unit actions, named: ("fx", "fy") for a revolute, ("normal_force", "couple") for a
// prismatic guide (the force along S u, S the +90 degree rotation), ("torque") for a motor.
struct JointInfo {
    std::string name;  // "O", "B", "C", "P", "M"
    std::string kind;  // "revolute", "prismatic", "motor"
    std::string from;  // "ground", "crank", ...
    std::string to;
    std::string point;  // the named point it acts at (revolute), or "" (the guide acts along its line)
    std::vector<std::string> components;
    std::vector<std::string> units;  // one per component: "N" or "N m"
};

struct DesignVariable {
    std::string name;  // "r1", "xC1", ...
    std::string unit;  // "m"
    std::string link;  // the link whose inertia it sets
    std::string role;  // words: "radius of gyration about the normal axis", ...
    // What it sets, as data for the code that reasons about it (why it has no effect, say).
    enum class Quantity { Radius, CentreX, CentreY } quantity = Quantity::Radius;
    double lower = 0.0, upper = 0.0;
    bool no_effect = false;  // f does not depend on it: kept at its initial value
};

// One point mass of the equimomental system of a link (Sec. 2), followed over the turn.
struct PointMassTrack {
    int link = -1;     // index into Solution::links
    double mass = 0.0;  // [kg]
    std::vector<Vector2d> positions;  // [m], per state
};

// A joint's load at every state: the components in JointInfo's order, and the whole action as a screw.
struct JointLoadSeries {
    std::vector<std::vector<double>> components;  // [component][state]
    std::vector<Screw> action;                    // [state]: [moment about the origin, fx, fy]
    std::vector<double> force_magnitude;          // |(fx, fy)| per state [N]
};

// Everything about one design (the initial guess or the optimum).
struct DesignSolution {
    std::string label;  // "initial" or "balanced"
    std::vector<double> z;                       // the design vector, in the order of Solution::design
    double objective = 0.0;                      // Eq. 8 summed over the states
    std::vector<Screw> shaking;                  // Eq. 5: the load on the base, per state
    std::vector<double> motor_torque;            // the motor's couple on the driven link [N m]
    std::vector<DimensionlessState> coefficients;  // Pi1..Pi5 per state
    std::vector<JointLoadSeries> joint_loads;    // in the order of Solution::joints
    std::vector<PointMassTrack> point_masses;    // three per designed link, then any point links (slider)
    std::vector<Vector2d> centre_of_mass;        // of the whole moving mechanism, per state [m]
    // The peaks and RMS of the curves are in Solution::summary. These two are the objective's own: over
    // all n states, as Eq. 8 sums them, so that f = n ((1 - nu) rms4^2 + nu rms5^2).
    double rms_force_coefficient = 0.0;          // sqrt(mean Pi4^2), all states as in Eq. 8
    double rms_torque_coefficient = 0.0;         // sqrt(mean Pi5^2)
};

// One kinematic group of Sec. 3.1 at every state: the same for every design. A moving link's angular velocity
// over omega or angular acceleration over omega^2 (each link with two or more points but the driver), or a
// slide's block's velocity or acceleration along its line, relative to the line's carrier, over x omega or
// x omega^2 (x of Eq. 6-7 at that state).
struct KinematicGroup {
    std::string name;  // "coupler_angular_velocity": its key in results.json and in Python
    std::string link;  // the link it measures: "coupler"
    std::string kind;  // "angular_velocity", "angular_acceleration", "velocity_along_line", "acceleration_along_line"
    std::string carrier;  // for a block: the link that carries its line, or "" for a line fixed to the ground
    std::string description;  // words: "the coupler's angular velocity over omega"
    std::string paper;  // "Pi1", "Pi2" or "Pi3" when the coefficients carry it as that group, else ""
    std::vector<double> values;  // per state
    bool angular() const { return kind == "angular_velocity" || kind == "angular_acceleration"; }
    bool acceleration() const { return kind == "angular_acceleration" || kind == "acceleration_along_line"; }
};

// The linkage's own words for the reports, so that no writer or renderer knows which linkage it is. In
// prose, $...$ marks a run of symbols (joint names) to be set as a formula: "a coupler $BC$".
struct LinkageWords {
    std::string description;               // one or two sentences: its links, driver and ground
    std::vector<std::string> coordinates;  // the generalised coordinates q, as symbols: "x_B", ..., "phi"
    std::string constraints;               // what Phi(q) = 0 says, in words
    std::string characteristic_length;     // what x of Eq. 6-7 is, in words: "the slider's distance"
    std::vector<std::string> characteristic_points;  // the two points x is the distance between: {"O", "C"}
    std::vector<std::string> kinematic_groups;  // what Pi1, Pi2 and Pi3 are, in words: "the slider's velocity ..."
                                                // (a planar file's: its members' of Solution::kinematic_groups)
};

struct Solution {
    std::string name;      // the mechanism's name (the output folder)
    std::string linkage;   // "slider-crank", "four-bar"
    std::vector<Parameter> parameters;  // the mechanism's inputs (Table 1)
    LinkageWords words;
    double nu = 0.5;       // weight of the torque coefficient in Eq. 8
    int states = 0;
    double omega = 0.0;       // driver speed [rad/s]
    double total_mass = 0.0;  // m of Eq. 6-7 [kg]
    std::vector<double> crank_angle_deg;       // the driver's angle per state [deg]
    std::vector<double> characteristic_length;  // x_j of Eq. 6-7 per state [m]

    std::vector<Link> links;
    std::vector<NamedPoint> points;
    std::vector<Guide> guides;
    std::vector<JointInfo> joints;
    std::vector<DesignVariable> design;
    // The full set of kinematic groups, link by link; Pi1..Pi3 of the coefficients are three of them.
    std::vector<KinematicGroup> kinematic_groups;

    DesignSolution initial, balanced;
    // Peak, RMS and change of every series (the shaking screw, |F_sh|, the motor torque, every joint),
    // computed once by describe(): what every output prints.
    Summary summary;
    OptimizerReport optimizer;

    // Lookups by name; they throw std::out_of_range for a name the description does not have.
    int link_index(const std::string& name) const;
    int point_index(const std::string& name) const;
    int joint_index(const std::string& name) const;
    const NamedPoint& point(const std::string& name) const { return points[point_index(name)]; }
    // A ground point that a link is pivoted at (a revolute pair with the base). A ground point that only
    // gives a fixed guide its line (a planar file's "G1", "G2") is none: it is drawn as a point, not a pivot.
    bool is_ground_pivot(const NamedPoint& p) const;
};

}  // namespace equibal
