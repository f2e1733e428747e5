// OverlapMatchesCgal: the contact geometry of overlap() agrees with CGAL's
// exact intersection of the same double corners, for random pairs of regular
// n-gons and random convex polygons at shallow, deep and near-miss placements,
// and for particles against wall-like rectangles (along their faces and at
// their corners).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/convex_hull_2.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "geometry/overlap.h"
#include "geometry/polygon.h"
#include "geometry_support.h"

namespace polygran::test {
namespace {

// Relative tolerance of every comparison with the exact result: areas and
// lengths relative to themselves, points relative to the smaller circumradius.
constexpr double kRel = 1e-9;

// Against a wall, the side of a particle's corner is computed from a corner
// of the wall's edge, up to half the wall's length L away: the cross product
// of two vectors of length ~L cancels down to ~L depth, so its rounding, and
// the relative error of the crossings and the area, grow as eps L / depth
// (measured: 1.3e-8 at a depth of 1e-6 r on a wall of 40 r, the same before
// and after the facing windows of overlap.cpp). Only exact predicates would
// do better; for walls the tolerance is that bound, 4 eps L / depth, where it
// exceeds kRel (from a depth of 4e-5 r on a wall of 40 r it is kRel again).
double wall_tolerance(const Shape& wall, double depth) {
  double longest = 0.0;
  for (std::size_t k = 0; k < wall.world.size(); ++k)
    longest = std::max(longest, (wall.world[(k + 1) % wall.world.size()] - wall.world[k]).norm());
  return std::max(kRel, 4.0 * std::numeric_limits<double>::epsilon() * longest / depth);
}

enum class Kind { n15, n63, mixed, few, hull, sliver, wall };
enum class Depth { shallow, deep, near_miss };

struct Family {
  const char* name;
  int pairs;
  std::uint64_t seed;
  Kind kind_i, kind_j;
  Depth depth;
  double box;  // half-width (m) of the square the first polygon's centre is drawn from
};

std::ostream& operator<<(std::ostream& os, const Family& f) { return os << f.name; }

// Body-frame corners (about the origin) of a random polygon of kind k.
std::vector<Vec2> random_body(Kind k, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> radius(0.75e-3, 1.25e-3), phase(0.0, 2.0 * M_PI);
  const double r = radius(rng);
  switch (k) {
    case Kind::n15: return regular_polygon(15, r, phase(rng));
    case Kind::n63: return regular_polygon(63, r, phase(rng));
    case Kind::mixed: {
      // Mostly uniform in 3..63, with 15 and 63 drawn often.
      std::uniform_int_distribution<int> n(3, 63), pick(0, 3);
      const int p = pick(rng);
      return regular_polygon(p == 0 ? 15 : (p == 1 ? 63 : n(rng)), r, phase(rng));
    }
    case Kind::wall: {
      // A floor or wall 40 particle radii long and 3 thick: a particle's
      // centre lies inside its bounding circle, unless it sits off the end.
      const double hx = 20.0 * r, hy = 1.5 * r;
      return {Vec2(-hx, -hy), Vec2(hx, -hy), Vec2(hx, hy), Vec2(-hx, hy)};
    }
    case Kind::few: {  // triangles to hexagons: deep overlaps cross 4 or 6 times
      std::uniform_int_distribution<int> n(3, 6);
      return regular_polygon(n(rng), r, phase(rng));
    }
    case Kind::hull:
    case Kind::sliver: {
      // Convex hull of random points in an ellipse (elongated shapes give
      // more than two crossings in deep overlaps).
      using E = CGAL::Exact_predicates_inexact_constructions_kernel;
      std::uniform_int_distribution<int> count(4, 30);
      std::uniform_real_distribution<double> unit(-1.0, 1.0);
      std::uniform_real_distribution<double> aspect(k == Kind::hull ? 0.25 : 0.05,
                                                    k == Kind::hull ? 1.0 : 0.25);
      const double a = aspect(rng);
      for (;;) {
        std::vector<E::Point_2> pts, hull;
        const int m = count(rng);
        while (static_cast<int>(pts.size()) < m) {
          const double x = unit(rng), y = unit(rng);
          if (x * x + y * y <= 1.0) pts.emplace_back(r * x, a * r * y);
        }
        CGAL::convex_hull_2(pts.begin(), pts.end(), std::back_inserter(hull));
        if (hull.size() < 3) continue;
        std::vector<Vec2> c;
        for (const auto& p : hull) c.emplace_back(p.x(), p.y());
        try {
          check_convex_ccw(c, "random hull");
        } catch (const std::invalid_argument&) {
          continue;  // a nearly straight corner; draw again
        }
        return c;
      }
    }
  }
  return {};
}

struct Stats {
  double area = 0, crossing = 0, length = 0, normal = 0, point = 0, centroid = 0;
  int overlapping = 0, separate = 0, touching = 0, contained = 0, near_miss_circles_overlap = 0, multi = 0, ill_conditioned = 0;
  int crossing_histogram[9] = {};
};

class OverlapMatchesCgal : public ::testing::TestWithParam<Family> {};

TEST_P(OverlapMatchesCgal, AreaCrossingPointsAndContactLineAgreeWithExactIntersection) {
  const Family& f = GetParam();
  std::mt19937_64 rng(f.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0), pos(-f.box, f.box);
  Stats st;
  int failures = 0;
  for (int pair = 0; pair < f.pairs && failures < 5; ++pair) {
    const std::vector<Vec2> bi = random_body(f.kind_i, rng), bj = random_body(f.kind_j, rng);
    const double rot_i = 40.0 * unit(rng) - 20.0, rot_j = 40.0 * unit(rng) - 20.0;
    const Shape si = place(bi, Vec2(pos(rng), pos(rng)), rot_i);
    const double phi = 2.0 * M_PI * unit(rng);
    const Vec2 u(std::cos(phi), std::sin(phi));
    const double r = std::min(si.radius, place(bj, Vec2::Zero(), 0.0).radius);
    double depth = 0.0;
    switch (f.depth) {
      case Depth::shallow: depth = r * std::pow(10.0, -6.0 + 4.0 * unit(rng)); break;
      case Depth::deep: depth = r * (0.01 + 0.49 * unit(rng)); break;
      case Depth::near_miss: depth = -r * std::pow(10.0, -6.0 + 4.0 * unit(rng)); break;
    }
    const double touch = touching_distance(si, bj, rot_j, u);
    const Shape sj = place(bj, si.position + (touch - depth) * u, rot_j);

    const Overlap o = overlap(si.view(), sj.view());
    const double rel = f.kind_i == Kind::wall   ? wall_tolerance(si, std::abs(depth))
                       : f.kind_j == Kind::wall ? wall_tolerance(sj, std::abs(depth))
                                                : kRel;
    const ExactOverlap e = exact_overlap(si, sj);
    std::ostringstream context;
    context << f.name << " pair " << pair << " (depth " << depth / r << " r)\n  i = " << describe(si)
            << "\n  j = " << describe(sj) << "\n  overlap() = " << describe(o)
            << "\n  exact: area = " << e.area << ", crossings = " << e.crossings.size();
    const std::string where = context.str();
    bool pair_failed = false;
    // EXPECT_LT that also remembers that this pair failed.
    auto expect_below = [&](double value, double bound, const char* what) {
      if (value < bound) return;
      pair_failed = true;
      ADD_FAILURE() << what << " = " << value << ", expected below " << bound << "\n" << where;
    };

    if (f.depth == Depth::near_miss && (sj.position - si.position).norm() < si.radius + sj.radius)
      ++st.near_miss_circles_overlap;
    // overlap.h: an overlap of area at most 1e-15 (r_i + r_j)^2 counts as
    // touching, i.e. separate (a corner pressed a nanometre into a long wall).
    const double touching = 1e-15 * (si.radius + sj.radius) * (si.radius + sj.radius);
    const bool below_touching = !e.empty && !e.contained && e.area < touching * (1.0 - 1e-6);
    const bool at_touching = !e.empty && !e.contained && !below_touching && e.area <= touching * (1.0 + 1e-6);
    if (at_touching) continue;  // either answer is right within the rounding of the area
    if (below_touching) {
      ++st.touching;
      if (o.status != OverlapStatus::separate || o.overlap_area != 0.0) {
        pair_failed = true;
        ADD_FAILURE() << "expected separate (an overlap below the touching area " << touching << ")\n" << where;
      }
    } else if (e.empty) {
      ++st.separate;
      if (o.status != OverlapStatus::separate || o.overlap_area != 0.0) {
        pair_failed = true;
        ADD_FAILURE() << "expected separate with zero area\n" << where;
      }
    } else if (e.contained) {
      ++st.contained;
      if (o.status != OverlapStatus::contained) {
        pair_failed = true;
        ADD_FAILURE() << "expected status contained\n" << where;
      }
    } else {
      ++st.overlapping;
      ASSERT_TRUE(e.general_position) << "the random pair is degenerate; change the seed\n" << where;
      if (o.status != OverlapStatus::overlapping) {
        pair_failed = true;
        ADD_FAILURE() << "expected status overlapping\n" << where;
      }
      const double area_err = std::abs(o.overlap_area - e.area) / e.area;
      expect_below(area_err, rel, "relative area error");
      const double centroid_err = (o.overlap_centroid - e.centroid).norm() / r;
      expect_below(centroid_err, rel, "centroid error / r");
      st.area = std::max(st.area, area_err);
      st.centroid = std::max(st.centroid, centroid_err);
      const int nc = static_cast<int>(e.crossings.size());
      ++st.crossing_histogram[std::min(nc, 8)];
      ASSERT_EQ(o.crossing_count, nc) << where;
      const double length_err = std::abs(o.contact_length - e.contact_length) / e.contact_length;
      expect_below(length_err, rel, "relative contact length error");
      st.length = std::max(st.length, length_err);
      if (nc == 2) {
        // S1, S2 against the two exact crossing points, as a set.
        const Vec2 &c0 = e.crossings[0], &c1 = e.crossings[1];
        const double same = std::max((o.s1 - c0).norm(), (o.s2 - c1).norm());
        const double swapped = std::max((o.s1 - c1).norm(), (o.s2 - c0).norm());
        const double crossing_err = std::min(same, swapped) / r;
        expect_below(crossing_err, rel, "crossing point error / r");
        st.crossing = std::max(st.crossing, crossing_err);
        const double chord_err = std::abs(o.contact_length - (c1 - c0).norm()) / (c1 - c0).norm();
        expect_below(chord_err, rel, "relative error of |S1 S2|");
      } else {
        ++st.multi;
      }
      // The contact point and the normal of overlap.h's rule. The normal of a
      // sum of caps that nearly cancel is ill-conditioned (its direction
      // changes by ~ (cap rounding) / |sum|); those pairs are counted, not
      // compared.
      const bool fallback = e.cap_sum == 0.0;
      if (fallback || e.cap_vector_norm > 1e-6 * e.cap_sum) {
        const double point_err = (o.contact_point - e.contact_point).norm() / r;
        const double normal_err = (o.normal - e.normal).norm();
        expect_below(point_err, rel, "contact point error / r");
        expect_below(normal_err, rel, "normal error");
        st.point = std::max(st.point, point_err);
        st.normal = std::max(st.normal, normal_err);
      } else {
        ++st.ill_conditioned;
      }
    }
    if (pair_failed) ++failures;
  }
  std::cout << "[ stats    ] " << f.name << ": " << st.overlapping << " overlapping, " << st.separate
            << " separate, " << st.touching << " touching, " << st.contained << " contained (" << st.near_miss_circles_overlap
            << " near misses with overlapping circles), crossings histogram [2]=" << st.crossing_histogram[2]
            << " [4]=" << st.crossing_histogram[4] << " [6]=" << st.crossing_histogram[6]
            << " [8+]=" << st.crossing_histogram[8] << ", ill-conditioned normals " << st.ill_conditioned
            << "\n[ stats    ]   max relative errors: area " << st.area << ", crossing points "
            << st.crossing << ", contact length " << st.length << ", contact point " << st.point
            << ", normal " << st.normal << ", centroid " << st.centroid << "\n";
}

constexpr double kNear = 2e-3;  // centres near the origin
constexpr double kFar = 0.1;    // centres anywhere in a 20 cm box, as in a simulation

INSTANTIATE_TEST_SUITE_P(
    RandomPairs, OverlapMatchesCgal,
    ::testing::Values(
        Family{"n15_shallow", 1200, 1001, Kind::n15, Kind::n15, Depth::shallow, kNear},
        Family{"n15_deep", 800, 1002, Kind::n15, Kind::n15, Depth::deep, kNear},
        Family{"n63_shallow", 1200, 1003, Kind::n63, Kind::n63, Depth::shallow, kNear},
        Family{"n63_deep", 800, 1004, Kind::n63, Kind::n63, Depth::deep, kNear},
        Family{"n15_n63_shallow", 600, 1005, Kind::n15, Kind::n63, Depth::shallow, kNear},
        Family{"n63_n15_deep", 600, 1006, Kind::n63, Kind::n15, Depth::deep, kNear},
        Family{"mixed_shallow", 1500, 1007, Kind::mixed, Kind::mixed, Depth::shallow, kNear},
        Family{"mixed_deep", 1500, 1008, Kind::mixed, Kind::mixed, Depth::deep, kNear},
        Family{"mixed_shallow_far", 500, 1009, Kind::mixed, Kind::mixed, Depth::shallow, kFar},
        Family{"hull_shallow", 500, 1010, Kind::hull, Kind::hull, Depth::shallow, kNear},
        Family{"hull_deep", 700, 1011, Kind::hull, Kind::hull, Depth::deep, kNear},
        Family{"hull_mixed_deep", 300, 1012, Kind::hull, Kind::mixed, Depth::deep, kNear},
        Family{"few_deep", 600, 1014, Kind::few, Kind::few, Depth::deep, kNear},
        Family{"sliver_deep", 600, 1015, Kind::sliver, Kind::sliver, Depth::deep, kNear},
        Family{"sliver_shallow", 300, 1016, Kind::sliver, Kind::mixed, Depth::shallow, kNear},
        Family{"near_miss", 600, 1013, Kind::mixed, Kind::mixed, Depth::near_miss, kNear},
        Family{"n15_wall_shallow", 1200, 1017, Kind::n15, Kind::wall, Depth::shallow, kFar},
        Family{"wall_n63_shallow", 800, 1018, Kind::wall, Kind::n63, Depth::shallow, kFar},
        Family{"mixed_wall_deep", 800, 1019, Kind::mixed, Kind::wall, Depth::deep, kNear},
        Family{"hull_wall_shallow", 500, 1020, Kind::hull, Kind::wall, Depth::shallow, kNear},
        Family{"wall_mixed_near_miss", 600, 1021, Kind::wall, Kind::mixed, Depth::near_miss, kFar}),
    [](const ::testing::TestParamInfo<Family>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace polygran::test
