#pragma once
// Planar vectors and screws. A planar screw is [tau; fx; fy]: a moment about the
// global origin (counter-clockwise positive) and a force (METHOD.md).
#include <Eigen/Core>

namespace equibal {

using Eigen::Vector2d;
using Screw = Eigen::Vector3d;  // [tau, fx, fy]

// S: rotation by +90 degrees (the paper's S = [0 -1; 1 0]).
inline Vector2d rotate90(const Vector2d& v) { return {-v.y(), v.x()}; }

// z-component of the planar cross product a x b.
inline double cross(const Vector2d& a, const Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// The screw of a force f acting through point p: [p x f; f].
inline Screw force_screw(const Vector2d& p, const Vector2d& f) { return {cross(p, f), f.x(), f.y()}; }

// A pure couple of moment tau.
inline Screw couple_screw(double tau) { return {tau, 0.0, 0.0}; }

}  // namespace equibal
