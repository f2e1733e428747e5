// Shared helpers of the geometry tests: polygons held the way the simulation
// holds them (body-frame polar-angle table, world corners), an exact oracle of
// the overlap built on CGAL, and the placement of random pairs at a chosen
// penetration depth.
#pragma once

#include <string>
#include <vector>

#include "geometry/overlap.h"
#include "geometry/vec2.h"

namespace polygran::test {

// A polygon with the data a PolygonView points to.
struct Shape {
  std::vector<Vec2> body;      // body frame, centroid at the origin
  std::vector<double> angles;  // polar angles of `body` about the origin
  std::vector<Vec2> world;     // position + R(rotation) * body
  Vec2 position = Vec2::Zero();
  double rotation = 0.0;
  double radius = 0.0;
  double angle_step = 0.0;     // uniform_angle_step(angles), as the World sets it

  PolygonView view() const {
    PolygonView v;
    v.corners = world.data();
    v.n = static_cast<int>(world.size());
    v.centre = position;
    v.radius = radius;
    v.polar_angle = angles.data();
    v.rotation = rotation;
    v.angle_step = angle_step;
    return v;
  }
};

// A particle: `body` (counter-clockwise, any frame) is shifted so that its
// centroid is the origin, then rotated by `rotation` and moved to `position`,
// exactly as World::add_particle and the drift do it.
Shape place(const std::vector<Vec2>& body, const Vec2& position, double rotation);

// A wall: corners given in the world frame, rotation 0, polar angles about the
// centroid (World::add_wall).
Shape world_polygon(const std::vector<Vec2>& corners);

// Every corner, position and rotation with 17 significant digits: enough to
// rebuild the failing case bit for bit.
std::string describe(const Shape& s);
std::string describe(const Overlap& o);

// The overlap of two shapes computed by CGAL in exact arithmetic from the very
// same double corners, and the contact quantities of overlap.h's rule
// evaluated on the exact overlap polygon (only the final normalisations and
// square roots are rounded).
struct ExactOverlap {
  bool empty = true;                 // no overlap of positive area
  bool contained = false;            // the overlap is one of the two polygons
  double area = 0.0;
  Vec2 centroid = Vec2::Zero();
  std::vector<Vec2> boundary;        // vertices of the overlap, counter-clockwise
  std::vector<Vec2> crossings;       // vertices that are corners of neither polygon, in order
  bool general_position = true;      // every crossing is a proper crossing of two edges
  // overlap.h's rule (caps between consecutive crossings, area-weighted).
  Vec2 normal = Vec2::Zero();
  Vec2 contact_point = Vec2::Zero();
  double contact_length = 0.0;
  double cap_sum = 0.0;              // sum of the cap areas
  double cap_vector_norm = 0.0;      // |sum_m a_m n_m|
  std::vector<double> caps, chords;  // a_m and |c_m+1 - c_m|, m = 0 .. crossings-1
  double perimeter = 0.0;            // of the overlap polygon
  double min_crossing_sine = 1.0;    // smallest |sin| of the angle between the outlines at a crossing
};
ExactOverlap exact_overlap(const Shape& i, const Shape& j);

// The offset D along the unit vector u at which j placed at i.position + D u
// just touches i (the largest D with a common point), for the given
// orientations: the ray cast of the Minkowski difference i - j. `j_body` is
// j's body shape rotated by `j_rotation`.
double touching_distance(const Shape& i, const std::vector<Vec2>& j_body, double j_rotation,
                         const Vec2& u);

// Regular n-gon and the convex hull of random points (CGAL), both with their
// centroid at the origin.
std::vector<Vec2> centred(const std::vector<Vec2>& corners);

}  // namespace polygran::test
