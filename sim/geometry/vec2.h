// Two-dimensional vector algebra shared by every layer of the simulation.
//
// Vectors are Eigen's fixed-size Vector2d; the few 2D-specific operations
// that Eigen does not name (the scalar cross product, the perpendicular,
// rotation by an angle) live here so that the formulas in the contact code
// read like the paper.
#pragma once

#include <Eigen/Core>

namespace polygran {

using Vec2 = Eigen::Vector2d;

// z-component of the 3D cross product of (a, 0) and (b, 0).
inline double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// a rotated by +90 degrees (counter-clockwise).
inline Vec2 perp(const Vec2& a) { return Vec2(-a.y(), a.x()); }

// omega x r for an angular velocity omega along z (rad/s): the velocity of a
// point at offset r from the rotation centre.
inline Vec2 cross(double omega, const Vec2& r) { return Vec2(-omega * r.y(), omega * r.x()); }

// The rotation R(theta) applied to a, given cos(theta) and sin(theta).
inline Vec2 rotate(const Vec2& a, double c, double s) {
  return Vec2(c * a.x() - s * a.y(), s * a.x() + c * a.y());
}

}  // namespace polygran
