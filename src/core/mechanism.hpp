#pragma once
// The description of a mechanism as the user gives it: which linkage (the paper's slider-crank, Fig. 2, or a
// four-bar), its geometry and masses, the speed, and the design space of Eq. 1. Plain values: the linkage
// model that the solver loops over is built from them once (core/model.hpp).
#include <string>
#include <variant>
#include <vector>

#include <Eigen/Core>

#include "planar.hpp"
#include "planar_linkage.hpp"

namespace equibal {

// Each designed link has three design variables (r, xC, yC) (Eq. 1); z holds them link after link. Its size
// comes from the linkage (6 for the slider-crank, 9 for the four-bar, 15 for a six-bar); its capacity is
// fixed, so that the optimiser's loop never allocates. A linkage with more designed links is refused by the
// input reader (io/mechanism_file.cpp).
inline constexpr int kMaxDesignedLinks = 8;
inline constexpr int kMaxDesignSize = 3 * kMaxDesignedLinks;
using DesignVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDesignSize, 1>;

// The slider-crank of Fig. 2: a crank OB, a coupler BC and a slider at C on a straight guide. Centres of
// mass are in each link's own frame: x from its first joint to its second (O->B, B->C).
struct SliderCrank {
    double crank_length = 0.25;                 // l1 = |OB| [m]
    double coupler_length = 0.4;                // l2 = |BC| [m]
    Vector2d crank_pivot{0.0, 0.0};             // O [m]
    Vector2d slider_line_point{0.0, 0.0};       // A [m]
    Vector2d slider_line_direction{1.0, 0.0};   // u_AC, any non-zero length
    double crank_mass = 1.64346901;             // m1 [kg]
    double coupler_mass = 2.51946901;           // m2 [kg]
    double slider_mass = 0.0;                   // m3 [kg], a point mass at C

    Vector2d slide_unit() const;  // u_AC normalised
};

// The two assemblies of a four-bar at a crank angle: C on one side of the line from B to D or the other.
enum class Assembly {
    Open,     // cross(D - B, C - B) > 0: C to the left of the directed line from B to D
    Crossed,  // cross(D - B, C - B) < 0
};

// The planar four-bar: ground pivots O and D, a crank OB driven by the motor at O, a coupler BC and a rocker
// DC. Link frames: crank O->B, coupler B->C, rocker D->C.
struct FourBar {
    Vector2d crank_pivot{0.0, 0.0};   // O [m]
    Vector2d rocker_pivot{0.3, 0.0};  // D [m]
    double crank_length = 0.08;       // l1 = |OB| [m]
    double coupler_length = 0.28;     // l2 = |BC| [m]
    double rocker_length = 0.2;       // l3 = |DC| [m]
    Assembly assembly = Assembly::Open;
    double crank_mass = 0.8;          // m1 [kg]
    double coupler_mass = 1.6;        // m2 [kg]
    double rocker_mass = 1.2;         // m3 [kg]

    double ground_length() const { return (rocker_pivot - crank_pivot).norm(); }  // l0 = |OD| [m]
};

// Whether a four-bar's crank turns fully. |D - B| runs over [|l0 - l1|, l0 + l1] as the crank turns; the
// dyad B-C-D closes only while |D - B| is within [|l2 - l3|, l2 + l3], and is singular (B, C, D collinear: the
// toggle) at either end.
enum class FourBarMobility {
    CrankTurns,   // |D - B| stays strictly inside: a crank-rocker or a drag link (double crank)
    NonGrashof,   // s + l > p + q: no link turns fully
    ChangePoint,  // s + l = p + q: the links fold flat once a turn, where the solution is singular
    CrankRocks,   // Grashof, but the driven link is not the shortest or the ground: it only rocks
};
FourBarMobility mobility(const FourBar& linkage);
// The smallest distance, over the turn, of |D - B| from the ends of [|l2 - l3|, l2 + l3], over l2 + l3: how
// near the linkage comes to its toggle (0 at a change point).
double toggle_margin(const FourBar& linkage);

struct Mechanism {
    std::string name = "paper";
    // The paper's slider-crank unless the input says otherwise; a PlanarLinkage is any linkage as data.
    std::variant<SliderCrank, FourBar, PlanarLinkage> linkage;
    double speed_rpm = 500.0;                   // constant crank speed [rpm]
    // Orientation of each point-mass triangle in its link frame [rad]. Free: no result depends on it (Sec. 2).
    double triangle_orientation = 0.0;

    double omega() const;       // crank speed [rad/s]
    double total_mass() const;  // m, the moving mass of Eq. 6-7 [kg]
    // The linkage's own values; they throw std::bad_variant_access for the other kind.
    SliderCrank& slider_crank() { return std::get<SliderCrank>(linkage); }
    const SliderCrank& slider_crank() const { return std::get<SliderCrank>(linkage); }
    FourBar& four_bar() { return std::get<FourBar>(linkage); }
    const FourBar& four_bar() const { return std::get<FourBar>(linkage); }
    bool is_four_bar() const { return std::holds_alternative<FourBar>(linkage); }
    PlanarLinkage& planar() { return std::get<PlanarLinkage>(linkage); }
    const PlanarLinkage& planar() const { return std::get<PlanarLinkage>(linkage); }
    bool is_planar() const { return std::holds_alternative<PlanarLinkage>(linkage); }
};

// The number of design variables of a mechanism's linkage (three per designed link) and the name of z(i):
// r, xC, yC of the first designed link (r1, xC1, yC1), then of the second, and so on.
int design_size(const Mechanism& mechanism);
std::string design_variable_name(int i);
std::vector<std::string> design_variable_names(const Mechanism& mechanism);

// Table 2: bounds and initial guess of z.
struct DesignSpace {
    DesignVector initial = (DesignVector(6) << 0.082151536086865, 0.125, 0.0, 0.125142514390283, 0.2, 0.0).finished();
    DesignVector lower = (DesignVector(6) << 0.0, -0.25, -0.25, 0.0, -0.4, -0.4).finished();
    DesignVector upper = (DesignVector(6) << 0.780044250948621, 0.25, 0.25, 0.630007166350541, 0.4, 0.4).finished();
};

struct Settings {
    double nu = 0.5;   // weight of the torque coefficient in Eq. 8: 0 force only, 1 moment only
    int states = 361;  // crank angles from 0 to 360 degrees inclusive
};

// The paper's case: Table 1, Table 2, 500 rpm, nu = 0.5. The default-constructed values.
struct Problem {
    Mechanism mechanism;
    DesignSpace design;
    Settings settings;
};

}  // namespace equibal
