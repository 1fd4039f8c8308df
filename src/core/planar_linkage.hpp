#pragma once
// Any planar linkage given as data: named points at one pose, moving links through them, slides, a driver.
// Its position analysis in natural coordinates (Eq. 3-4): the unknowns are the moving points' x and y; the
// constraints are rigid links (a distance, and each further point fixed in the link frame), a block's point
// on its line, a block that keeps its line's direction, and the driver at the crank angle. Newton-Raphson
// per state, continued from the drawn pose, keeps the assembly the drawing shows over the whole turn.
//
// A slide's direction needs no coordinate of its own: on the ground it is a constant; on a moving carrier it
// is (E1 - E0) / |E1 - E0|, with E0 and E1 points of the carrier, a rigid distance: linear in the coordinates.
//
// Plain values and Eigen only (the description library): the input reader checks a file's linkage with the
// same functions the solver runs (mobility, rank, the turn).
#include <array>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "planar.hpp"

namespace equibal {

struct PlanarPoint {
    std::string name;
    Vector2d position;  // at the drawn pose [m]
    bool ground = false;
};

// A moving link. Its frame: origin at points[0], x axis towards points[1]. With one point it is a slide's
// block: a point mass there.
struct PlanarLink {
    std::string name;
    std::vector<int> points;  // indices into PlanarLinkage::points
    double mass = 0.0;        // [kg]
    bool designed() const { return points.size() >= 2; }
};

inline constexpr int kGroundBody = -1;
// The most moving links a linkage may have: Davies' network is sized for them (core/davies.hpp).
inline constexpr int kMaxMovingBodies = 16;  // PlanarSlide::along for a line fixed to the base

// A prismatic pair: the block's first point stays on a line fixed in `along`, and the block keeps the line's
// direction.
struct PlanarSlide {
    std::string name;           // the joint's name in every output
    int block = -1;             // index into PlanarLinkage::links
    int along = kGroundBody;    // kGroundBody, or the index of the carrying link
    std::array<int, 2> line{-1, -1};  // two points of `along` (indices into points); -1: given by point and direction
    Vector2d line_point{0.0, 0.0};    // a ground line's point and unit direction (from `line` when it names points)
    Vector2d line_direction{1.0, 0.0};
};

struct PlanarLinkage {
    std::vector<PlanarPoint> points;
    std::vector<PlanarLink> links;
    std::vector<PlanarSlide> slides;
    int driver = 0;                              // index into links; turned about its first point, a ground point
    std::array<int, 2> reference_points{-1, -1};  // x of Eq. 6-7 is their distance at each state
    std::string motor_name = "M";

    int designed_links() const;
    double total_mass() const;
    // The slide whose block is link `link`, or -1.
    int slide_of_block(int link) const;
};

// ---------------------------------------------------------------------------------------------------------
// The constraint system Phi(q; phi) = 0.

// One scalar constraint, with the point whose joint it belongs to (for messages: "near joint C").
struct PlanarConstraint {
    enum class Kind {
        Distance,     // |P1 - P0|^2 = l^2 of a link
        FixedInLinkX, // P = P0 + a d + b S d, its x and y rows (d = P1 - P0)
        FixedInLinkY,
        DriverX,      // P1 = P0 + l (cos phi, sin phi): the driver's second point at the crank angle
        DriverY,
        OnLine,       // the block's point on the line: (line direction) x (P - line point) = 0
        KeepsDirection,  // the block's axis at its drawn angle to the line
    } kind;
    int point = -1;           // the point it constrains (P, or P1)
    int origin = -1, axis = -1;  // P0 and P1 of the link (Distance, FixedInLink, Driver)
    double a = 0.0, b = 0.0;  // FixedInLink: local coordinates over l; Distance, Driver: l; KeepsDirection: cos, sin
    int slide = -1;           // OnLine, KeepsDirection
};

struct PlanarMotionState;

class PlanarConstraints {
public:
    explicit PlanarConstraints(const PlanarLinkage& linkage);

    int coordinates() const { return static_cast<int>(2 * moving_.size()); }
    int equations() const { return static_cast<int>(constraints_.size()); }
    const std::vector<PlanarConstraint>& constraints() const { return constraints_; }
    // The coordinate index of point p's x (its y follows), or -1 for a ground point.
    int coordinate_of(int point) const { return coordinate_[static_cast<std::size_t>(point)]; }
    // Every point's position from q (ground points at their place).
    void positions(const Eigen::VectorXd& q, std::vector<Vector2d>& out) const;
    Eigen::VectorXd coordinates_at(std::span<const Vector2d> positions) const;
    double length_scale() const { return scale_; }
    double crank_angle_at_pose() const { return phi0_; }

    // Phi and Phi_q at positions p and crank angle phi.
    void evaluate(std::span<const Vector2d> p, double phi, Eigen::VectorXd& Phi, Eigen::MatrixXd& Phi_q) const;
    // The right-hand sides of the velocity equations, Phi_q dq = -(d Phi / d phi) omega (the driver's rows),
    // and of Eq. 4, Phi_q ddq = -(dPhi_q/dt) dq, at the points' velocities v, into rhs (no allocation once
    // it has the size).
    void driver_rate(double phi, double omega, Eigen::VectorXd& rhs) const;
    void acceleration_rhs(std::span<const Vector2d> v, double phi, double omega, Eigen::VectorXd& rhs) const;
    // A slide's line at positions p: a point of it and its unit direction.
    Vector2d line_point(int slide, std::span<const Vector2d> p) const;
    Vector2d line_direction(int slide, std::span<const Vector2d> p) const;

    const PlanarLinkage& linkage() const { return linkage_; }

private:
    Vector2d line_vector(int slide, std::span<const Vector2d> p) const;  // E1 - E0 (or the ground's unit)

    const PlanarLinkage& linkage_;
    std::vector<PlanarConstraint> constraints_;
    std::vector<int> moving_;      // the moving points, in point order
    std::vector<int> coordinate_;  // per point
    double scale_ = 1.0;           // the sum of the links' lengths [m]
    double phi0_ = 0.0;
};

// Every point's position, velocity and acceleration at one crank angle, and each slide's unit direction.
struct PlanarMotionState {
    double crank_angle = 0.0;  // [rad]
    std::vector<Vector2d> position, velocity, acceleration;  // per point
    std::vector<Vector2d> direction;                          // per slide, unit
};

// The smallest singular value of the row-normalised constraint Jacobian over its largest: 1 for well separated
// constraints, 0 at a toggle. Below this along the turn the linkage is refused (as kToggleMargin for the four-bar).
inline constexpr double kPlanarToggleMargin = 1e-6;

// What stops a linkage from being solved over a whole turn.
struct PlanarTurnProblem {
    enum class Kind { Locks, Toggle, Returns } kind;  // Returns: the turn ends in another assembly
    double crank_angle_deg = 0.0;
    std::string joint;     // the point nearest the trouble
    double margin = 0.0;   // Toggle: the Jacobian's conditioning there
};

// Structural checks (counts, rank at the pose); each returns the problem in words, or nothing.
// 3 n - 2 (revolute pairs + slides): the mobility the file's joints give.
int planar_revolute_pairs(const PlanarLinkage& linkage);
int planar_mobility(const PlanarLinkage& linkage);
// At the pose: the constraints independent (rank = equations) and consistent (Phi = 0 to rounding)?
std::optional<std::string> planar_pose_problem(const PlanarLinkage& linkage);
// Over one turn from the pose, in steps of `step_deg`: locking, a toggle within kPlanarToggleMargin, or a
// return to another assembly.
std::optional<PlanarTurnProblem> planar_turn_problem(const PlanarLinkage& linkage, double step_deg = 0.5);

// The motion at the crank angles `angles` [rad] (any order, any values) at constant speed omega, continued
// from the drawn pose counter-clockwise; throws std::runtime_error where Newton-Raphson fails.
std::vector<PlanarMotionState> planar_sweep(const PlanarLinkage& linkage, std::span<const double> angles, double omega);

}  // namespace equibal
