// Symmetries of the contact geometry: swapping i and j, translating both
// polygons, rotating both polygons.
//
// Tolerances, derived from double precision for each pair. Let X be the
// largest coordinate magnitude of the two configurations compared and
// eps = 2^-52. The motions round every corner by at most ~2 eps X, and
// overlap() rounds its few dozen operations on coordinates of magnitude <= X
// by eps/2 each; 64 eps X bounds the displacement of every straight-line
// datum (corner, edge line). A crossing point is the intersection of two edge
// lines meeting at angle theta, so it moves by at most
//     dp = 64 eps X (1 + 2 / sin theta_min)
// (theta_min: the smallest crossing angle of the pair, from the exact
// overlap). Then: the area by at most dp times the overlap's perimeter; a
// chord length by 2 dp; the normal of a two-crossing contact (the direction of
// the chord, length L) by 2 dp / L; for more crossings the normal
// sum_m a_m n_m / |.| by 2 sum_m (dA + a_m 2 dp / chord_m) / |sum_m a_m n_m|
// and the contact point by dp + sum_m dA |mid_m - P| / sum_m a_m, with
// dA = dp * perimeter and |mid_m - P| <= the overlap's perimeter / 2.
#include <gtest/gtest.h>

#include <iostream>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "geometry/overlap.h"
#include "geometry/polygon.h"
#include "geometry_support.h"

namespace polygran::test {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

struct Family {
  const char* name;
  std::uint64_t seed;
  bool slivers;  // elongated random hulls (multi-crossing deep overlaps)
  double min_depth, max_depth;  // penetration along the approach line, in units of r
};
std::ostream& operator<<(std::ostream& os, const Family& f) { return os << f.name; }

struct Pair {
  Shape i, j;
  std::vector<Vec2> body_i, body_j;
};

std::vector<Vec2> random_body(const Family& f, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double r = 0.75e-3 + 0.5e-3 * unit(rng);
  if (!f.slivers) {
    std::uniform_int_distribution<int> n(3, 63);
    return regular_polygon(n(rng), r, 2 * M_PI * unit(rng));
  }
  const double aspect = 0.05 + 0.2 * unit(rng), phase = 2 * M_PI * unit(rng);
  // A random convex polygon: an ellipse sampled at sorted random angles.
  for (;;) {
    std::vector<double> t(5 + static_cast<int>(10 * unit(rng)));
    for (double& x : t) x = 2 * M_PI * unit(rng);
    std::sort(t.begin(), t.end());
    std::vector<Vec2> c;
    for (double a : t) c.push_back(rotate(Vec2(r * std::cos(a), aspect * r * std::sin(a)), std::cos(phase), std::sin(phase)));
    try {
      check_convex_ccw(c, "random ellipse polygon");
      return c;
    } catch (const std::invalid_argument&) {
    }
  }
}

std::vector<Pair> pairs(const Family& f, int count) {
  std::mt19937_64 rng(f.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Pair> out;
  while (static_cast<int>(out.size()) < count) {
    Pair p;
    p.body_i = random_body(f, rng);
    p.body_j = random_body(f, rng);
    const double rot_j = 2 * M_PI * unit(rng);
    p.i = place(p.body_i, Vec2(2e-3 * unit(rng) - 1e-3, 2e-3 * unit(rng) - 1e-3), 2 * M_PI * unit(rng));
    const double phi = 2 * M_PI * unit(rng);
    const Vec2 u(std::cos(phi), std::sin(phi));
    const double r = std::min(p.i.radius, place(p.body_j, Vec2::Zero(), 0).radius);
    const double depth = r * (f.min_depth * std::pow(f.max_depth / f.min_depth, unit(rng)));
    p.j = place(p.body_j, p.i.position + (touching_distance(p.i, p.body_j, rot_j, u) - depth) * u, rot_j);
    out.push_back(p);
  }
  return out;
}

double largest_coordinate(const Shape& a, const Shape& b) {
  double x = 0.0;
  for (const Shape* s : {&a, &b})
    for (const Vec2& c : s->world) x = std::max({x, std::abs(c.x()), std::abs(c.y())});
  return x;
}

struct Bounds {
  double point, area, length, normal, contact;
};

// The bounds of the header comment, for a pair whose exact overlap is e and
// whose configurations have coordinates up to X.
Bounds bounds(const ExactOverlap& e, double X, double centre_distance) {
  Bounds b;
  b.point = 64 * kEps * X * (1 + 2 / e.min_crossing_sine);
  b.area = b.point * e.perimeter;
  const int k = static_cast<int>(e.crossings.size());
  b.length = k * b.point;
  if (k == 2) {
    b.normal = 2 * b.point / e.contact_length;
    b.contact = b.point;
  } else if (e.cap_sum == 0.0) {  // the rule's fallback: the centres' direction
    b.normal = 2 * 64 * kEps * X / centre_distance;
    b.contact = b.point;
  } else {
    double dn = 0.0;
    for (int m = 0; m < k; ++m) dn += b.area + e.caps[m] * 2 * b.point / e.chords[m];
    b.normal = 2 * dn / e.cap_vector_norm;
    b.contact = b.point + k * b.area * 0.5 * e.perimeter / e.cap_sum;
  }
  return b;
}

class OverlapSymmetry : public ::testing::TestWithParam<Family> {};

// The largest fraction of its bound a difference reached (printed: a test
// whose differences sit far below their bounds still checks the law, but the
// margin is worth seeing).
struct Margin {
  double worst = 0.0;
  // Expects diff <= bound and records how close it came.
  void check(double diff, double bound, const std::string& where) {
    EXPECT_LE(diff, bound) << where;
    worst = std::max(worst, diff / bound);
  }
  ~Margin() { std::cout << "[ margin   ] largest difference / bound: " << worst << "\n"; }
};

constexpr int kPairs = 150;

// overlap(j, i) is overlap(i, j) seen from j: the same area, contact length,
// contact point and crossing points, the normal reversed (S1 and S2 trade
// places, since s2 - s1 = contact_length * perp(normal)).
TEST_P(OverlapSymmetry, SwappingIAndJReversesOnlyTheNormal) {
  Margin margin;
  int compared = 0;
  for (const Pair& p : pairs(GetParam(), kPairs)) {
    const ExactOverlap e = exact_overlap(p.i, p.j);
    if (e.empty || e.contained || !e.general_position) continue;
    ++compared;
    const Bounds b = bounds(e, largest_coordinate(p.i, p.j), (p.j.position - p.i.position).norm());
    const Overlap a = overlap(p.i.view(), p.j.view()), s = overlap(p.j.view(), p.i.view());
    const std::string where = "i = " + describe(p.i) + "\nj = " + describe(p.j) +
                              "\n(i, j) -> " + describe(a) + "\n(j, i) -> " + describe(s);
    ASSERT_EQ(a.status, OverlapStatus::overlapping) << where;
    ASSERT_EQ(s.status, a.status) << where;
    ASSERT_EQ(s.crossing_count, a.crossing_count) << where;
    margin.check(std::abs(s.overlap_area - a.overlap_area), b.area, where);
    margin.check(std::abs(s.contact_length - a.contact_length), b.length, where);
    margin.check((s.contact_point - a.contact_point).norm(), b.contact, where);
    margin.check((s.normal + a.normal).norm(), b.normal, where);
    margin.check((s.overlap_centroid - a.overlap_centroid).norm(), b.point, where);
    if (a.crossing_count == 2) {
      margin.check((s.s1 - a.s2).norm(), b.point, where);
      margin.check((s.s2 - a.s1).norm(), b.point, where);
    }
  }
  EXPECT_GT(compared, kPairs / 2);
}

// Translating both polygons by T moves the contact by T and changes nothing else.
TEST_P(OverlapSymmetry, TranslatingBothPolygonsMovesTheContactWithThem) {
  const Vec2 T(0.0371, -0.0529);  // m: a few hundred radii
  Margin margin;
  int compared = 0;
  for (const Pair& p : pairs(GetParam(), kPairs)) {
    const ExactOverlap e = exact_overlap(p.i, p.j);
    if (e.empty || e.contained || !e.general_position) continue;
    ++compared;
    const Shape ti = place(p.body_i, p.i.position + T, p.i.rotation);
    const Shape tj = place(p.body_j, p.j.position + T, p.j.rotation);
    const Bounds b = bounds(e, largest_coordinate(ti, tj), (p.j.position - p.i.position).norm());
    const Overlap a = overlap(p.i.view(), p.j.view()), t = overlap(ti.view(), tj.view());
    const std::string where = "i = " + describe(p.i) + "\nj = " + describe(p.j) + "\nat the origin -> " +
                              describe(a) + "\ntranslated -> " + describe(t);
    ASSERT_EQ(t.status, a.status) << where;
    ASSERT_EQ(t.crossing_count, a.crossing_count) << where;
    margin.check(std::abs(t.overlap_area - a.overlap_area), b.area, where);
    margin.check(std::abs(t.contact_length - a.contact_length), b.length, where);
    margin.check((t.contact_point - (a.contact_point + T)).norm(), b.contact, where);
    margin.check((t.normal - a.normal).norm(), b.normal, where);
    margin.check((t.overlap_centroid - (a.overlap_centroid + T)).norm(), b.point, where);
    if (a.crossing_count == 2) {
      margin.check((t.s1 - (a.s1 + T)).norm(), b.point, where);
      margin.check((t.s2 - (a.s2 + T)).norm(), b.point, where);
    }
  }
  EXPECT_GT(compared, kPairs / 2);
}

// Rotating both polygons by phi about the origin (positions rotated, body
// angles increased by phi, world corners rebuilt from the body frame, as the
// integrator does) rotates the contact and keeps area and length.
TEST_P(OverlapSymmetry, RotatingBothPolygonsRotatesTheContactWithThem) {
  Margin margin;
  for (const double phi : {1.234, -2.9, 40.0}) {
    const double c = std::cos(phi), sn = std::sin(phi);
    auto R = [&](const Vec2& v) { return rotate(v, c, sn); };
    int compared = 0;
    for (const Pair& p : pairs(GetParam(), kPairs)) {
      const ExactOverlap e = exact_overlap(p.i, p.j);
      if (e.empty || e.contained || !e.general_position) continue;
      ++compared;
      const Shape ri = place(p.body_i, R(p.i.position), p.i.rotation + phi);
      const Shape rj = place(p.body_j, R(p.j.position), p.j.rotation + phi);
      const Bounds b = bounds(e, std::max(largest_coordinate(ri, rj), largest_coordinate(p.i, p.j)),
                              (p.j.position - p.i.position).norm());
      const Overlap a = overlap(p.i.view(), p.j.view()), r = overlap(ri.view(), rj.view());
      const std::string where = "phi = " + std::to_string(phi) + "\ni = " + describe(p.i) + "\nj = " +
                                describe(p.j) + "\nunrotated -> " + describe(a) + "\nrotated -> " + describe(r);
      ASSERT_EQ(r.status, a.status) << where;
      ASSERT_EQ(r.crossing_count, a.crossing_count) << where;
      margin.check(std::abs(r.overlap_area - a.overlap_area), b.area, where);
      margin.check(std::abs(r.contact_length - a.contact_length), b.length, where);
      margin.check((r.contact_point - R(a.contact_point)).norm(), b.contact, where);
      margin.check((r.normal - R(a.normal)).norm(), b.normal, where);
      margin.check((r.overlap_centroid - R(a.overlap_centroid)).norm(), b.point, where);
      if (a.crossing_count == 2) {
        margin.check((r.s1 - R(a.s1)).norm(), b.point, where);
        margin.check((r.s2 - R(a.s2)).norm(), b.point, where);
      }
    }
    EXPECT_GT(compared, kPairs / 2);
  }
}

// Bit-for-bit equality of two results.
void expect_same(const Overlap& b, const Overlap& a, const std::string& where) {
  EXPECT_EQ(b.status, a.status) << where;
  EXPECT_EQ(b.overlap_area, a.overlap_area) << where;
  EXPECT_EQ(b.overlap_centroid, a.overlap_centroid) << where;
  EXPECT_EQ(b.crossing_count, a.crossing_count) << where;
  EXPECT_EQ(b.s1, a.s1) << where;
  EXPECT_EQ(b.s2, a.s2) << where;
  EXPECT_EQ(b.contact_length, a.contact_length) << where;
  EXPECT_EQ(b.normal, a.normal) << where;
  EXPECT_EQ(b.contact_point, a.contact_point) << where;
}

// overlap.h: for a polygon without uniform steps the polar-angle table is a
// hint for the window search, which is settled by exact comparisons. Without
// the table, or with one that is off by a radian, the result is the same to
// the last bit.
TEST_P(OverlapSymmetry, ThePolarAngleTableIsOnlyAHintForTheSearch) {
  for (const Pair& p : pairs(GetParam(), kPairs)) {
    PolygonView ui = p.i.view(), uj = p.j.view();
    ui.angle_step = uj.angle_step = 0.0;  // the search, for every shape
    const Overlap a = overlap(ui, uj);
    PolygonView vi = ui, vj = uj;
    vi.polar_angle = nullptr;
    vj.rotation += 1.0;
    expect_same(overlap(vi, vj), a, "i = " + describe(p.i) + "\nj = " + describe(p.j));
  }
}

// overlap.h: the closed-form window of a regular polygon (an angle divided by
// the step) may hold an edge more than the exact search's, never one less,
// and an edge that meets nothing changes nothing: the result is the same to
// the last bit as with the search.
TEST_P(OverlapSymmetry, ClosedFormWindowOfRegularPolygonsGivesTheSearchedResult) {
  int regular = 0;
  for (const Pair& p : pairs(GetParam(), kPairs)) {
    const PolygonView vi = p.i.view(), vj = p.j.view();
    if (vi.angle_step > 0.0 && vj.angle_step > 0.0) ++regular;
    PolygonView si = vi, sj = vj;
    si.angle_step = sj.angle_step = 0.0;
    expect_same(overlap(vi, vj), overlap(si, sj), "i = " + describe(p.i) + "\nj = " + describe(p.j));
  }
  if (!GetParam().slivers) {
    EXPECT_EQ(regular, kPairs);  // the families of regular n-gons
  }
}

INSTANTIATE_TEST_SUITE_P(
    RandomPairs, OverlapSymmetry,
    ::testing::Values(Family{"ngons_shallow", 2001, false, 1e-5, 1e-2},
                      Family{"ngons_deep", 2002, false, 1e-2, 0.5},
                      Family{"slivers_deep", 2003, true, 0.05, 0.5}),
    [](const ::testing::TestParamInfo<Family>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace polygran::test
