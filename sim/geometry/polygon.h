// Convex polygons: construction checks, exact mass properties, regular n-gons.
//
// Conventions (used by every routine in sim/):
//  * corners are listed counter-clockwise (positive signed area);
//  * edge k runs from corner k to corner k+1 (indices modulo n), so the
//    polygon's interior is on the left of every edge;
//  * a particle's shape is stored in its body frame, with the centre of mass
//    at the origin; the world position of a corner is x + R(theta) * corner.
#pragma once

#include <string>
#include <vector>

#include "geometry/vec2.h"

namespace polygran {

// The mass properties of a polygon of uniform areal density (kg/m^2).
struct MassProperties {
  double area;     // m^2
  Vec2 centroid;   // m, in the frame the corners were given in
  double mass;     // kg (per unit depth of the 2D system)
  double inertia;  // kg m^2, about the centroid
};

// Exact area, centroid and polar moment of inertia about the centroid, from
// the triangle fan of the corners (the standard shoelace sums).
MassProperties mass_properties(const std::vector<Vec2>& corners, double density);

// Throws std::invalid_argument naming `what` unless the corners form a
// strictly convex polygon listed counter-clockwise with no repeated corners
// (at least 3 corners, every turn strictly to the left).
void check_convex_ccw(const std::vector<Vec2>& corners, const std::string& what);

// Corners of a regular n-gon of circumradius r (m) centred at the origin,
// counter-clockwise, with corner 0 at polar angle `phase` (rad).
std::vector<Vec2> regular_polygon(int n, double r, double phase = 0.0);

// The axis-aligned rectangle [x0, x1] x [y0, y1], counter-clockwise (walls).
inline std::vector<Vec2> rectangle(double x0, double y0, double x1, double y1) {
  return {Vec2(x0, y0), Vec2(x1, y0), Vec2(x1, y1), Vec2(x0, y1)};
}

// Signed area (positive for counter-clockwise corners).
double signed_area(const Vec2* corners, int n);

}  // namespace polygran
