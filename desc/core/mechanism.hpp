#pragma once
// The description of a slider-crank (Fig. 2): geometry, masses, speed, and the design space of Eq. 1.
// Plain values: the algorithms that use them are free functions elsewhere in core/.
#include <array>
#include <string>
#include <string_view>

#include <Eigen/Core>

#include "planar.hpp"

namespace equibal {

// z = [r1, xC1, yC1, r2, xC2, yC2] (Eq. 1) [m]. Centres of mass are in each link's own frame:
// x axis from the link's first joint to its second (O->B for the crank, B->C for the coupler).
using DesignVector = Eigen::Matrix<double, 6, 1>;
inline constexpr int kDesignSize = 6;
inline constexpr std::array<std::string_view, kDesignSize> kDesignNames = {"r1", "xC1", "yC1", "r2", "xC2", "yC2"};

// Index of each link's block in z: [r, xC, yC].
inline constexpr int kCrankBlock = 0;
inline constexpr int kCouplerBlock = 3;

struct Mechanism {
    std::string name = "paper";
    double crank_length = 0.25;                 // l1 = |OB| [m]
    double coupler_length = 0.4;                // l2 = |BC| [m]
    Vector2d crank_pivot{0.0, 0.0};             // O [m]
    Vector2d slider_line_point{0.0, 0.0};       // A [m]
    Vector2d slider_line_direction{1.0, 0.0};   // u_AC, any non-zero length
    double speed_rpm = 500.0;                   // constant crank speed [rpm]
    double crank_mass = 1.64346901;             // m1 [kg]
    double coupler_mass = 2.51946901;           // m2 [kg]
    double slider_mass = 0.0;                   // m3 [kg], a point mass at C
    // Orientation of each point-mass triangle in its link frame [rad]. Free: no result depends on it (Sec. 2).
    double triangle_orientation = 0.0;

    double omega() const;        // crank speed [rad/s]
    double total_mass() const;   // m = m1 + m2 + m3, the mass of Eq. 6-7 [kg]
    Vector2d slide_unit() const; // u_AC normalised
};

// Table 2: bounds and initial guess of z.
struct DesignSpace {
    DesignVector initial = (DesignVector() << 0.082151536086865, 0.125, 0.0, 0.125142514390283, 0.2, 0.0).finished();
    DesignVector lower = (DesignVector() << 0.0, -0.25, -0.25, 0.0, -0.4, -0.4).finished();
    DesignVector upper = (DesignVector() << 0.780044250948621, 0.25, 0.25, 0.630007166350541, 0.4, 0.4).finished();
};

struct Settings {
    double nu = 0.5;   // weight of the torque coefficient in Eq. 8: 0 force only, 1 moment only
    int states = 361;  // crank angles from 0 to 360 degrees inclusive
};

// A link whose inertia the design vector sets: its block (r, xC, yC) in z, its mass and length.
struct DesignedLink {
    int block;      // index of r in z; xC and yC follow
    double mass;    // [kg]
    double length;  // between its two joints [m]: the scale of its design variables
};
inline constexpr int kDesignedLinks = 2;
// The crank (block 0) and the coupler (block 3), in the order of z.
std::array<DesignedLink, kDesignedLinks> designed_links(const Mechanism& mechanism);

// The paper's case: Table 1, Table 2, 500 rpm, nu = 0.5. The default-constructed values.
struct Problem {
    Mechanism mechanism;
    DesignSpace design;
    Settings settings;
};

}  // namespace equibal
