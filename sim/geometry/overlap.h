// The exact contact geometry of two overlapping convex polygons.
//
// This is the only place where the shape of a contact is computed; the force
// law (forces/contact_force.h) consumes its result and never looks at corners.
//
// Conventions
//  * Frame: all points are in the world frame, in metres.
//  * Winding: both polygons list their corners counter-clockwise; edge k runs
//    from corner k to corner k+1 (modulo n), interior on its left.
//  * The overlap polygon O = P_i ∩ P_j is convex; its boundary alternates
//    between chains of P_i's outline (inside P_j) and chains of P_j's outline
//    (inside P_i). A "crossing point" is where the boundary of O switches from
//    one outline to the other: the points S1, S2 of the paper's Fig. 2.
//  * Where the two outlines run together along a segment (collinear edges),
//    the crossing point is the midpoint of that common segment.
//  * Sign: `normal` is a unit vector pointing from particle i towards
//    particle j, perpendicular to S1S2; a repulsive force on j is +F*normal.
//    The tangent used by the friction law is perp(normal) (normal rotated by
//    +90 degrees), and s2 - s1 = contact_length * perp(normal).
//
// Two crossing points (the normal case): contact_length = |S1 S2|, the
// contact point is the midpoint of S1 S2, and the normal is perpendicular to
// S1 S2. More crossing points (2k > 2, deep or elongated overlaps): the
// boundary of O splits into 2k chains between consecutive crossings c_m,
// c_m+1; each chain and its chord bound a "cap" of area a_m. Following the
// area weighting of Matuttis' polygon codes, the normal is the unit vector of
// sum_m a_m n_m (n_m the unit normal of chord m, oriented from i to j), the
// contact point is sum_m a_m mid_m / sum_m a_m, and the contact length is half
// the summed chord lengths (for k = 1 the two chords coincide, so all three
// reduce to the two-point rule above). When the caps cancel exactly (a
// symmetric deep overlap, every cap of zero area; in floating point: when
// |sum_m a_m n_m| <= 1e-12 sum_m a_m) the normal falls back to the direction
// between the centres and the contact point to the mean of the chord
// midpoints; should the centres coincide too, the normal is +x or -x, the sign
// set by the lexicographic order of the two corner lists (so still
// antisymmetric). The rule is deterministic and symmetric in i and j.
#pragma once

#include "geometry/vec2.h"

namespace polygran {

// The largest number of corners a polygon may have (buffers are on the stack).
inline constexpr int kMaxCorners = 128;

// A convex polygon as the contact routine sees it. `polar_angle` is a table of
// the corners' polar angles about `centre` in the body frame, ascending and
// unwrapped (polar_angle[0] <= polar_angle[k] < polar_angle[0] + 2 pi); the
// world angle of corner k is polar_angle[k] + rotation. The table lets the
// routine find the corners facing the other polygon in O(log n). It is used
// as a hint only: the window is then settled with exact cross products of the
// world corners, so an inaccurate (or null) table costs time, not accuracy.
// `angle_step` is 2 pi / n when the table is uniform (the corners of a
// regular polygon, see uniform_angle_step): the facing corners then follow
// from one angle divided by the step, with no search, and the table and
// `rotation` are trusted (to within 0.002 rad) instead of being a hint.
struct PolygonView {
  const Vec2* corners = nullptr;  // world frame, counter-clockwise
  int n = 0;
  Vec2 centre = Vec2::Zero();     // a point strictly inside (the centre of mass)
  double radius = 0.0;            // bounding circle: max |corner - centre| (m)
  const double* polar_angle = nullptr;
  double rotation = 0.0;          // body-to-world angle (rad)
  double angle_step = 0.0;        // 2 pi / n for a uniform table, else 0 (rad)
};

// Touching: an overlap whose area is at most 1e-15 (r_i + r_j)^2 (r the
// bounding radii) is rounding noise of the area sum, not an overlap, and is
// reported as separate: for two particles of 1 mm diameter, 1e-21 m^2; for a particle
// against a floor 16 cm long, 6e-18 m^2: a corner of a 15-gon pressed in by
// about a nanometre, a force below 1e-7 N at Y = 1e7 N/m.
enum class OverlapStatus {
  separate,     // no overlap of positive area (or only touching, see above)
  overlapping,  // the fields below describe the contact
  contained,    // one polygon lies entirely inside the other (no crossing)
};

struct Overlap {
  OverlapStatus status = OverlapStatus::separate;
  double overlap_area = 0.0;          // m^2
  Vec2 overlap_centroid = Vec2::Zero();
  int crossing_count = 0;             // points where the outlines cross
  Vec2 s1 = Vec2::Zero(), s2 = Vec2::Zero();  // ends of the contact line
  double contact_length = 0.0;        // m
  Vec2 normal = Vec2::Zero();         // unit, from i to j
  Vec2 contact_point = Vec2::Zero();  // midpoint of S1 S2 (area-weighted for more crossings)
};

// The overlap of polygons i and j. Cost: O(1) for a regular polygon
// (O(log n) otherwise) to find the edges facing the lens where the two
// bounding circles overlap, then O(k_i k_j) for the k edges in those windows
// (one to three for a shallow contact, whatever the number of corners). A
// polygon whose centre lies inside the other's bounding circle (a particle on
// a long wall) faces the other's nearest point instead, found in O(m) for the
// other's m corners. No allocation, no trigonometric function call.
Overlap overlap(const PolygonView& i, const PolygonView& j);

// 2 pi / n if the polar angles (as polar_angles returns them) advance in equal
// steps to within 1e-9 rad, as the corners of a regular polygon about its
// centre do; 0 otherwise.
double uniform_angle_step(const double* angles, int n);

// Fills `angles` (n entries) with the ascending, unwrapped polar angles of the
// corners about `centre`, as PolygonView::polar_angle expects.
void polar_angles(const Vec2* corners, int n, const Vec2& centre, double* angles);

}  // namespace polygran
