// Hard cases of the contact geometry, each a named test whose exact answer is
// derived by hand in its comment. Every case runs in several rigid motions
// (the expected answer moved with it): the identity, quarter turns with dyadic
// shifts (which move the dyadic corners exactly, so even touching contacts
// keep their exact meaning) and, for the cases that are not degenerate,
// general rotations and shifts to 5 cm from the origin.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "geometry/overlap.h"
#include "geometry/polygon.h"
#include "geometry_support.h"

namespace polygran::test {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
// Unit of length of the cases: 2^-10 m (about a millimetre), so that the
// corners below are dyadic rationals, exact in binary.
constexpr double s = 1.0 / 1024.0;

struct Motion {
  const char* name;
  int quarter_turns;  // exact rotation by multiples of 90 degrees, or ...
  double angle;       // ... a general rotation (rad) when quarter_turns < 0
  Vec2 shift;         // m, applied after the rotation
};

std::ostream& operator<<(std::ostream& os, const Motion& m) { return os << m.name; }

Vec2 turn(const Motion& m, const Vec2& v) {
  switch (m.quarter_turns) {
    case 0: return v;
    case 1: return Vec2(-v.y(), v.x());
    case 2: return Vec2(-v.x(), -v.y());
    case 3: return Vec2(v.y(), -v.x());
    default: return rotate(v, std::cos(m.angle), std::sin(m.angle));
  }
}
Vec2 apply(const Motion& m, const Vec2& x) { return turn(m, x) + m.shift; }
double rotation_of(const Motion& m) { return m.quarter_turns >= 0 ? 0.5 * M_PI * m.quarter_turns : m.angle; }

// A wall-like polygon given by its corners (in units of s), moved.
Shape polygon(const Motion& m, const std::vector<Vec2>& corners_in_s) {
  std::vector<Vec2> w;
  for (const Vec2& c : corners_in_s) w.push_back(apply(m, s * c));
  return world_polygon(w);
}
Shape box(const Motion& m, double x0, double y0, double x1, double y1) {
  return polygon(m, {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}});
}

// Tolerances. Each input corner is exact or carries one rounding of the
// motion; overlap() then spends a few dozen floating-point operations on
// coordinates of magnitude at most X (the largest coordinate of the moved
// case), each rounding by at most eps/2 relative. The cases are well
// conditioned (the outlines cross at 45 to 90 degrees), so a computed point
// is right to within 256 eps X; an area to that times the perimeter of the
// overlap (moving every vertex by d changes the area by at most d times the
// perimeter); a normal, the direction of a chord of length L, to 2 * 256 eps X / L.
struct Tolerance {
  double point, length;
  double area(double perimeter) const { return point * perimeter; }
  double normal(double lever) const { return 2.0 * point / lever; }
};
Tolerance tolerance(const Motion& m) {
  const double X = 4.0 * s + std::abs(m.shift.x()) + std::abs(m.shift.y());
  return {256.0 * kEps * X, 4 * 256.0 * kEps * X};
}

#define EXPECT_POINT_NEAR(got, want, tol)                                                   \
  EXPECT_LE(((got) - (want)).norm(), (tol)) << #got << " = (" << (got).x() << ", " << (got).y() \
                                          << "), expected (" << (want).x() << ", " << (want).y() << ")"

class HardCase : public ::testing::TestWithParam<Motion> {};
// The degenerate (touching) cases: exact motions only. A general rotation
// rounds the corners, and the rounded polygons genuinely overlap (or miss) by
// ~eps X: the exact answer of the moved input is no longer "touching".
class TouchingCase : public ::testing::TestWithParam<Motion> {};
// Overlaps of 1e-12 r: only turns without shifts, which keep every corner
// exact (a shift of 0.25 m rounds the non-dyadic corners by ~eps 0.25 m, the
// size of the overlap itself).
class SliverCase : public ::testing::TestWithParam<Motion> {};

// A corner deep inside the other polygon.
// i: the square [-a, a]^2, a = s/2. j: the diamond of half-diagonal b = a
// centred at (a - d + b, 0), d = 3a/8, so its left corner (a - d, 0) lies
// inside i at depth d behind i's right edge x = a. The diamond's edges from
// that corner, (a - d + t, +-t), meet x = a at t = d: the crossings are
// (a, -d) and (a, d) (|d| < a, so on i's edge). The overlap is the triangle
// (a - d, 0), (a, -d), (a, d): area d^2, centroid (a - d/3, 0). Contact line
// from (a, -d) to (a, d): length 2d, midpoint (a, 0), normal +x (from i to j),
// and s2 - s1 = 2d * perp(+x) = (0, 2d): s1 = (a, -d), s2 = (a, d).
TEST_P(HardCase, CornerDeepInsideTheOtherPolygon) {
  const Motion& m = GetParam();
  const Tolerance tol = tolerance(m);
  const double a = 0.5, b = 0.5, d = 0.375 * a, c = a - d + b;  // in units of s
  const Shape i = box(m, -a, -a, a, a);
  const Shape j = polygon(m, {{c - b, 0}, {c, -b}, {c + b, 0}, {c, b}});
  // (j, i): the normal turned, the contact line run the other way.
  for (bool swapped : {false, true}) {
    SCOPED_TRACE(swapped ? "j, i" : "i, j");
    const Overlap o = swapped ? overlap(j.view(), i.view()) : overlap(i.view(), j.view());
    ASSERT_EQ(o.status, OverlapStatus::overlapping) << describe(o);
    EXPECT_EQ(o.crossing_count, 2);
    const double perimeter = (2 * d + 2 * std::sqrt(2.0) * d) * s;
    EXPECT_NEAR(o.overlap_area, d * d * s * s, tol.area(perimeter));
    EXPECT_POINT_NEAR(o.overlap_centroid, apply(m, s * Vec2(a - d / 3, 0)), tol.point);
    EXPECT_NEAR(o.contact_length, 2 * d * s, tol.length);
    EXPECT_POINT_NEAR(o.contact_point, apply(m, s * Vec2(a, 0)), tol.point);
    EXPECT_POINT_NEAR(o.normal, turn(m, Vec2(swapped ? -1 : 1, 0)), tol.normal(2 * d * s));
    const Vec2 low = apply(m, s * Vec2(a, -d)), high = apply(m, s * Vec2(a, d));
    EXPECT_POINT_NEAR(o.s1, swapped ? high : low, tol.point);
    EXPECT_POINT_NEAR(o.s2, swapped ? low : high, tol.point);
  }
}

// Parallel edges that are not collinear.
// i: [0, 1]^2, j: [1 - d, 2 - d] x [e, 1 + e] (units of s), d = 1/4, e = 1/8.
// The overlap is the rectangle [1 - d, 1] x [e, 1]: area d (1 - e). Its
// corners: j's corner (1 - d, e) inside i, the crossing (1, e) of i's right
// edge with j's bottom edge, i's corner (1, 1) inside j, the crossing
// (1 - d, 1) of i's top edge with j's left edge. The chain of i runs from
// (1, e) over (1, 1) to (1 - d, 1), so the normal is the chord t = (-d, 1 - e)
// turned clockwise: (1 - e, d) / L, L = sqrt(d^2 + (1 - e)^2), pointing up
// and right into j; contact point the chord's midpoint (1 - d/2, (1 + e)/2);
// s1 = (1, e), s2 = (1 - d, 1) (s2 - s1 = L perp(normal) = (-d, 1 - e)).
TEST_P(HardCase, ParallelEdgesOffsetByLessThanASide) {
  const Motion& m = GetParam();
  const Tolerance tol = tolerance(m);
  const double d = 0.25, e = 0.125;
  const Shape i = box(m, 0, 0, 1, 1);
  const Shape j = box(m, 1 - d, e, 2 - d, 1 + e);
  // (j, i): the normal turned, the contact line run the other way.
  for (bool swapped : {false, true}) {
    SCOPED_TRACE(swapped ? "j, i" : "i, j");
    const Overlap o = swapped ? overlap(j.view(), i.view()) : overlap(i.view(), j.view());
    ASSERT_EQ(o.status, OverlapStatus::overlapping) << describe(o);
    EXPECT_EQ(o.crossing_count, 2);
    const double L = std::hypot(d, 1 - e);
    EXPECT_NEAR(o.overlap_area, d * (1 - e) * s * s, tol.area(2 * (d + 1 - e) * s));
    EXPECT_NEAR(o.contact_length, L * s, tol.length);
    EXPECT_POINT_NEAR(o.contact_point, apply(m, s * Vec2(1 - d / 2, (1 + e) / 2)), tol.point);
    EXPECT_POINT_NEAR(o.normal, turn(m, (swapped ? -1.0 : 1.0) * Vec2(1 - e, d) / L), tol.normal(L * s));
    const Vec2 first = apply(m, s * Vec2(1, e)), second = apply(m, s * Vec2(1 - d, 1));
    EXPECT_POINT_NEAR(o.s1, swapped ? second : first, tol.point);
    EXPECT_POINT_NEAR(o.s2, swapped ? first : second, tol.point);
  }
}

// Collinear edges: two squares side by side, bottom (and top) edges collinear.
// i: [0, 1]^2, j: [1 - d, 2 - d] x [0, 1], d = 3/8. The overlap is
// [1 - d, 1] x [0, 1] (area d). Its bottom and top edges lie on both outlines,
// so by overlap.h's convention the crossing points are the midpoints of those
// shared segments: (1 - d/2, 0) and (1 - d/2, 1). Contact length 1 (the side),
// contact point (1 - d/2, 1/2), normal +x; s1 = (1 - d/2, 0), s2 = (1 - d/2, 1).
TEST_P(HardCase, CollinearEdgesCrossAtTheMiddleOfTheSharedSegments) {
  const Motion& m = GetParam();
  const Tolerance tol = tolerance(m);
  const double d = 0.375;
  const Shape i = box(m, 0, 0, 1, 1);
  const Shape j = box(m, 1 - d, 0, 2 - d, 1);
  for (bool swapped : {false, true}) {
    SCOPED_TRACE(swapped ? "j, i" : "i, j");
    const Overlap o = swapped ? overlap(j.view(), i.view()) : overlap(i.view(), j.view());
    ASSERT_EQ(o.status, OverlapStatus::overlapping) << describe(o);
    EXPECT_EQ(o.crossing_count, 2);
    const double sign = swapped ? -1.0 : 1.0;
    EXPECT_NEAR(o.overlap_area, d * s * s, tol.area(2 * (1 + d) * s));
    EXPECT_NEAR(o.contact_length, s, tol.length);
    EXPECT_POINT_NEAR(o.contact_point, apply(m, s * Vec2(1 - d / 2, 0.5)), tol.point);
    EXPECT_POINT_NEAR(o.normal, turn(m, Vec2(sign, 0)), tol.normal(s));
    const Vec2 low = apply(m, s * Vec2(1 - d / 2, 0)), high = apply(m, s * Vec2(1 - d / 2, 1));
    EXPECT_POINT_NEAR(o.s1, swapped ? high : low, tol.point);
    EXPECT_POINT_NEAR(o.s2, swapped ? low : high, tol.point);
  }
}

// Touching at a corner: i = [0, 1]^2 and j = [1, 2]^2 share only the point
// (1, 1). The overlap has zero area: separate, no contact (and so no force).
TEST_P(TouchingCase, TouchingAtACornerIsSeparate) {
  const Motion& m = GetParam();
  const Shape i = box(m, 0, 0, 1, 1), j = box(m, 1, 1, 2, 2);
  for (const Overlap& o : {overlap(i.view(), j.view()), overlap(j.view(), i.view())}) {
    EXPECT_EQ(o.status, OverlapStatus::separate) << describe(o);
    EXPECT_EQ(o.overlap_area, 0.0);
    EXPECT_EQ(o.contact_length, 0.0);
  }
}

// A corner touching an edge: the diamond with left corner (1, 1/2) on the
// right edge of [0, 1]^2. Common set: that point. Separate.
TEST_P(TouchingCase, CornerTouchingAnEdgeIsSeparate) {
  const Motion& m = GetParam();
  const Shape i = box(m, 0, 0, 1, 1);
  const Shape j = polygon(m, {{1, 0.5}, {1.5, 0}, {2, 0.5}, {1.5, 1}});
  for (const Overlap& o : {overlap(i.view(), j.view()), overlap(j.view(), i.view())}) {
    EXPECT_EQ(o.status, OverlapStatus::separate) << describe(o);
    EXPECT_EQ(o.overlap_area, 0.0);
  }
}

// Edges touching along a segment: [0, 1]^2 and [1, 2] x [1/4, 5/4] share the
// segment x = 1, 1/4 <= y <= 1. Zero area: separate.
TEST_P(TouchingCase, EdgesTouchingAlongASegmentAreSeparate) {
  const Motion& m = GetParam();
  const Shape i = box(m, 0, 0, 1, 1), j = box(m, 1, 0.25, 2, 1.25);
  for (const Overlap& o : {overlap(i.view(), j.view()), overlap(j.view(), i.view())}) {
    EXPECT_EQ(o.status, OverlapStatus::separate) << describe(o);
    EXPECT_EQ(o.overlap_area, 0.0);
  }
}

// Flat faces overlapping by far less than the on-edge tolerance of
// overlap.cpp (1e-11 of the summed radii), the first steps of a head-on
// collision of two regular n-gons. i has an edge (corners at +-pi/n) facing
// +x, j the same edge facing -x, the centres 2 a - d apart (apothem a, depth
// d). The overlap is a sliver of width d along the face of length
// l = 2 r sin(pi/n); for n > 4 its two ends are closed by the neighbouring
// edges (turned by 2 pi/n from the face), which cross at
// (a - d/2, +-(l/2 + d / (2 tan(2 pi/n)))): the contact line has length
// l + d / tan(2 pi/n), normal +x, and the area is l d (to O(d^2)). For n = 4
// the neighbouring edges are collinear, the crossing points the midpoints of
// the shared stretches: the same answer (1 / tan(pi/2) = 0).
// It is not a containment (World stops the run on one) nor a miss.
TEST_P(SliverCase, FacesOverlappingFarLessThanTheToleranceStillCross) {
  const Motion& m = GetParam();
  for (int n : {4, 15, 63}) {
    for (double depth : {1e-12, 1e-11, 1e-10}) {
      SCOPED_TRACE("n = " + std::to_string(n) + ", depth " + std::to_string(depth / 1e-10) + "e-10 r");
      const double r = s, a = r * std::cos(M_PI / n), l = 2 * r * std::sin(M_PI / n);
      std::vector<Vec2> ci = regular_polygon(n, r, M_PI / n), cj = regular_polygon(n, r, M_PI / n + M_PI);
      for (Vec2& x : cj) x += Vec2(2 * a - depth * r, 0);
      // The depth the rounded corners realise: between the two faces (corners
      // 0 and n-1 of both polygons).
      const double realised = std::min(ci[0].x(), ci[n - 1].x()) - std::max(cj[0].x(), cj[n - 1].x());
      for (Vec2& x : ci) x = apply(m, x);
      for (Vec2& x : cj) x = apply(m, x);
      const Shape i = world_polygon(ci), j = world_polygon(cj);
      for (bool swapped : {false, true}) {
        SCOPED_TRACE(swapped ? "j, i" : "i, j");
        const Overlap o = swapped ? overlap(j.view(), i.view()) : overlap(i.view(), j.view());
        ASSERT_EQ(o.status, OverlapStatus::overlapping) << describe(o);
        EXPECT_EQ(o.crossing_count, 2);
        EXPECT_NEAR(o.contact_length, l + realised / std::tan(2 * M_PI / n), 1e-9 * l);
        EXPECT_POINT_NEAR(o.normal, turn(m, Vec2(swapped ? -1 : 1, 0)), 1e-9);
        // 1e-2: the faces' corners are rounded by ~eps r, 1e-4 of the smallest depth.
        EXPECT_NEAR(o.overlap_area, l * realised, 1e-2 * l * realised);
      }
    }
  }
}

// Four crossings: two long thin rectangles crossing at right angles.
// i = [-2, 2] x [-w, w], j = [x0 - v, x0 + v] x [y0 - 2, y0 + 2] with
// w = 1/8, v = 3/16, (x0, y0) = (5/16, 3/16). The overlap is the rectangle
// [x0 - v, x0 + v] x [-w, w] (area 4 v w), whose four corners are all
// crossings: the boundary switches outline at every corner, every chain is a
// single edge and every cap has zero area. overlap.h's rule then falls back:
// normal = direction between the centres, (x0, y0) / |(x0, y0)|; contact point
// = mean of the chord midpoints = the rectangle's centre (x0, 0); contact
// length = half the summed chords = half the perimeter = 2 (v + w). Swapping
// i and j negates the normal and keeps the rest.
TEST_P(HardCase, TwoThinRectanglesCrossFourTimes) {
  const Motion& m = GetParam();
  const Tolerance tol = tolerance(m);
  const double w = 0.125, v = 0.1875, x0 = 0.3125, y0 = 0.1875;
  const Shape i = box(m, -2, -w, 2, w);
  const Shape j = box(m, x0 - v, y0 - 2, x0 + v, y0 + 2);
  const Vec2 centre_direction = Vec2(x0, y0).normalized();
  for (bool swapped : {false, true}) {
    SCOPED_TRACE(swapped ? "j, i" : "i, j");
    const Overlap o = swapped ? overlap(j.view(), i.view()) : overlap(i.view(), j.view());
    ASSERT_EQ(o.status, OverlapStatus::overlapping) << describe(o);
    EXPECT_EQ(o.crossing_count, 4);
    EXPECT_NEAR(o.overlap_area, 4 * v * w * s * s, tol.area(4 * (v + w) * s));
    EXPECT_NEAR(o.contact_length, 2 * (v + w) * s, tol.length);
    EXPECT_POINT_NEAR(o.contact_point, apply(m, s * Vec2(x0, 0)), tol.point);
    EXPECT_POINT_NEAR(o.normal, turn(m, (swapped ? -1.0 : 1.0) * centre_direction),
                      tol.normal(Vec2(x0, y0).norm() * s));
  }
}

// Six crossings: a hexagram. i and j are equilateral triangles of
// circumradius R = s about the same centre, i pointing up, j down. Each
// triangle's edges lie at the inradius rho = R/2 from the centre, with outward
// normals 60 degrees apart between the two, so the overlap is the regular
// hexagon of inradius rho: area 2 sqrt(3) rho^2 = (sqrt(3)/2) R^2, side
// 2 rho / sqrt(3) = R / sqrt(3), and all six corners are crossings (chains of
// one edge, caps of zero area). Contact length = half the perimeter = sqrt(3) R;
// contact point = mean of the edge midpoints = the centre. The centres
// coincide, so there is no direction between them either: the normal is a
// fixed axis whose sign is decided by the order of the two corner lists, so
// it is a unit vector and swapping i and j negates it exactly.
TEST_P(HardCase, ConcentricHexagramHasSixCrossingsAndAnAntisymmetricNormal) {
  const Motion& m = GetParam();
  const Tolerance tol = tolerance(m);
  const double R = s;
  const Vec2 centre = apply(m, Vec2::Zero());
  const Shape i = place(regular_polygon(3, R, 0.5 * M_PI), centre, rotation_of(m));
  const Shape j = place(regular_polygon(3, R, -0.5 * M_PI), centre, rotation_of(m));
  const Overlap a = overlap(i.view(), j.view()), b = overlap(j.view(), i.view());
  for (const Overlap& o : {a, b}) {
    ASSERT_EQ(o.status, OverlapStatus::overlapping) << describe(o);
    EXPECT_EQ(o.crossing_count, 6);
    EXPECT_NEAR(o.overlap_area, 0.5 * std::sqrt(3.0) * R * R, tol.area(2 * std::sqrt(3.0) * R));
    EXPECT_NEAR(o.contact_length, std::sqrt(3.0) * R, tol.length);
    EXPECT_POINT_NEAR(o.contact_point, centre, tol.point);
    EXPECT_TRUE(std::isfinite(o.normal.x()) && std::isfinite(o.normal.y())) << describe(o);
    EXPECT_NEAR(o.normal.norm(), 1.0, 4 * kEps);
  }
  EXPECT_EQ(b.normal, Vec2(-a.normal));
}

// The hexagram with j shifted by e = R/10 along x. j's three edges have
// outward normals at 90, -30 and 210 degrees; the shift moves their support
// numbers to rho, rho + g, rho - g with g = e cos 30 = e sqrt(3)/2 (i's stay
// rho). For a hexagon whose edge normals are 60 degrees apart the edge
// lengths are L_k = (h_k-1 + h_k+1 - h_k) / sin 60, which gives the six
// lengths (rho + g, rho, rho - g, rho + g, rho, rho - g) / sin 60: still six
// crossings (g < rho), perimeter 6 rho / sin 60 (unchanged: contact length
// sqrt(3) R), area (1/2) sum h_k L_k = (3 rho^2 - g^2) / sin 60. Caps are zero
// again, so the normal is the direction between the centres: +x.
TEST_P(HardCase, ShiftedHexagramNormalFollowsTheCentres) {
  const Motion& m = GetParam();
  const Tolerance tol = tolerance(m);
  const double R = s, e = 0.1 * R, rho = 0.5 * R, g = e * std::sqrt(3.0) / 2;
  const double sin60 = std::sqrt(3.0) / 2;
  const Shape i = place(regular_polygon(3, R, 0.5 * M_PI), apply(m, Vec2::Zero()), rotation_of(m));
  const Shape j = place(regular_polygon(3, R, -0.5 * M_PI), apply(m, Vec2(e, 0)), rotation_of(m));
  for (bool swapped : {false, true}) {
    SCOPED_TRACE(swapped ? "j, i" : "i, j");
    const Overlap o = swapped ? overlap(j.view(), i.view()) : overlap(i.view(), j.view());
    ASSERT_EQ(o.status, OverlapStatus::overlapping) << describe(o);
    EXPECT_EQ(o.crossing_count, 6);
    EXPECT_NEAR(o.overlap_area, (3 * rho * rho - g * g) / sin60, tol.area(6 * rho / sin60));
    EXPECT_NEAR(o.contact_length, std::sqrt(3.0) * R, tol.length);
    EXPECT_POINT_NEAR(o.normal, turn(m, Vec2(swapped ? -1 : 1, 0)), tol.normal(e));
  }
}

// More than two crossings with caps of different areas: overlap.h's
// area-weighted rule. i is the kite (1, 0), (0, 1), (-1/2, 0), (0, -1); j the
// strip [-3, 3] x [-h, h], h = 1/2 (units of s). The kite's right corner
// (1, 0) and left corner (-1/2, 0) lie inside the strip; its edges meet
// y = +-h at x = 1 - h = 1/2 and x = -(1 - h)/2 = -1/4: four crossings
// (1/2, +-1/2), (-1/4, +-1/2). Going round the overlap: the chain along the
// strip's top (one edge, cap 0), i's chain over (-1/2, 0) (cap: the triangle
// (-1/4, 1/2), (-1/2, 0), (-1/4, -1/2), area 1/8), the strip's bottom (cap 0),
// i's chain over (1, 0) (triangle (1/2, -1/2), (1, 0), (1/2, 1/2), area 1/4).
// The two i-chords are vertical with normals turned towards their chains,
// -x and +x, so sum a_m n_m = (1/4 - 1/8, 0): normal +x; contact point
// (1/4 (1/2, 0) + 1/8 (-1/4, 0)) / (3/8) = (1/4, 0) (the unweighted mean of
// the chord midpoints would be (1/8, 0)); contact length = half the summed
// chords = (3/4 + 3/4 + 1 + 1) / 2 = 7/4; area = kite (3/2) minus the two
// tips cut off by the strip (2 * 3/32) = 9/8. Swapped: the same caps and
// midpoints, every chord normal reversed: normal -x, the same point and length.
TEST_P(HardCase, FourCrossingsFollowTheAreaWeightedRule) {
  const Motion& m = GetParam();
  const Tolerance tol = tolerance(m);
  const double h = 0.5;
  const Shape i = polygon(m, {{1, 0}, {0, 1}, {-0.5, 0}, {0, -1}});
  const Shape j = box(m, -3, -h, 3, h);
  for (bool swapped : {false, true}) {
    SCOPED_TRACE(swapped ? "j, i" : "i, j");
    const Overlap o = swapped ? overlap(j.view(), i.view()) : overlap(i.view(), j.view());
    ASSERT_EQ(o.status, OverlapStatus::overlapping) << describe(o);
    EXPECT_EQ(o.crossing_count, 4);
    EXPECT_NEAR(o.overlap_area, 9.0 / 8 * s * s, tol.area(5 * s));
    EXPECT_NEAR(o.contact_length, 7.0 / 4 * s, tol.length);
    EXPECT_POINT_NEAR(o.contact_point, apply(m, s * Vec2(0.25, 0)), 8 * tol.point);
    EXPECT_POINT_NEAR(o.normal, turn(m, Vec2(swapped ? -1 : 1, 0)), 8 * tol.normal(s / 8));
  }
}

// One polygon entirely inside the other: [3/8, 5/8]^2 inside [0, 1]^2, and a
// 15-gon inside a concentric 63-gon of twice its circumradius. No outline
// crosses the other: status contained, in either order.
TEST_P(HardCase, OnePolygonInsideTheOtherIsContained) {
  const Motion& m = GetParam();
  const Shape outer = box(m, 0, 0, 1, 1), inner = box(m, 0.375, 0.375, 0.625, 0.625);
  EXPECT_EQ(overlap(outer.view(), inner.view()).status, OverlapStatus::contained);
  EXPECT_EQ(overlap(inner.view(), outer.view()).status, OverlapStatus::contained);
  const Vec2 c = apply(m, s * Vec2(0.1, -0.2));
  const Shape big = place(regular_polygon(63, 2 * s), c, rotation_of(m) + 0.3);
  const Shape small = place(regular_polygon(15, s), c + turn(m, Vec2(0.2 * s, 0.1 * s)), rotation_of(m));
  EXPECT_EQ(overlap(big.view(), small.view()).status, OverlapStatus::contained);
  EXPECT_EQ(overlap(small.view(), big.view()).status, OverlapStatus::contained);
}

// Inside and touching: [0, 1/4] x [3/8, 5/8] lies in [0, 1]^2 with its left
// edge on the outer square's left edge. The overlap is the inner square, its
// outline is the inner square's own (one edge shared): contained.
TEST_P(TouchingCase, InsideAndTouchingTheBoundaryIsContained) {
  const Motion& m = GetParam();
  const Shape outer = box(m, 0, 0, 1, 1), inner = box(m, 0, 0.375, 0.25, 0.625);
  EXPECT_EQ(overlap(outer.view(), inner.view()).status, OverlapStatus::contained);
  EXPECT_EQ(overlap(inner.view(), outer.view()).status, OverlapStatus::contained);
}

// Disjoint polygons whose bounding circles overlap: [0, 1]^2 and
// [1 + g, 2 + g] x [0, 1] with g = 1/16 have circumradii sqrt(2)/2 and centres
// 1 + g < sqrt(2) apart, but a gap g between them; likewise two triangles
// whose corners point past each other, and a near miss by 2^-30 s.
TEST_P(HardCase, DisjointPolygonsWithOverlappingBoundingCirclesAreSeparate) {
  const Motion& m = GetParam();
  const double g = 1.0 / 16;
  const Shape a = box(m, 0, 0, 1, 1), b = box(m, 1 + g, 0, 2 + g, 1);
  ASSERT_LT((b.position - a.position).norm(), a.radius + b.radius);
  const Shape t = polygon(m, {{0, 0}, {1, 0}, {0, 1}});
  const Shape u = polygon(m, {{1, 1}, {0.0625, 1}, {1, 0.0625}});  // the gap: x + y between 1 and 1.0625
  const Shape near = box(m, 1 + std::ldexp(1.0, -30), 0.25, 2, 1.25);
  for (const Shape* q : {&b, &u, &near}) {
    const Shape& p = q == &u ? t : a;
    ASSERT_LT((q->position - p.position).norm(), p.radius + q->radius);
    for (const Overlap& o : {overlap(p.view(), q->view()), overlap(q->view(), p.view())}) {
      EXPECT_EQ(o.status, OverlapStatus::separate) << describe(o);
      EXPECT_EQ(o.overlap_area, 0.0);
    }
  }
}

const Motion kExactMotions[] = {
    {"identity", 0, 0.0, Vec2(0, 0)},
    {"quarter_turn_shifted", 1, 0.0, Vec2(0.25, -0.125)},
    {"half_turn_shifted", 2, 0.0, Vec2(-0.0625, 3.0)},
    {"three_quarter_turn", 3, 0.0, Vec2(0, 0)},
};
const Motion kGeneralMotions[] = {
    {"rotated_0_7", -1, 0.7, Vec2(0, 0)},
    {"rotated_minus_2_3_shifted_5cm", -1, -2.3, Vec2(0.05, -0.03)},
};

auto motion_name = [](const ::testing::TestParamInfo<Motion>& info) { return std::string(info.param.name); };

INSTANTIATE_TEST_SUITE_P(ExactMotions, HardCase, ::testing::ValuesIn(kExactMotions), motion_name);
INSTANTIATE_TEST_SUITE_P(GeneralMotions, HardCase, ::testing::ValuesIn(kGeneralMotions), motion_name);
INSTANTIATE_TEST_SUITE_P(ExactMotions, TouchingCase, ::testing::ValuesIn(kExactMotions), motion_name);
const Motion kTurns[] = {
    {"identity", 0, 0.0, Vec2(0, 0)},
    {"quarter_turn", 1, 0.0, Vec2(0, 0)},
    {"half_turn", 2, 0.0, Vec2(0, 0)},
    {"three_quarter_turn", 3, 0.0, Vec2(0, 0)},
};
INSTANTIATE_TEST_SUITE_P(Turns, SliverCase, ::testing::ValuesIn(kTurns), motion_name);

}  // namespace
}  // namespace polygran::test
