// Polygon construction: check_convex_ccw refuses what it must and says why,
// mass_properties matches the analytic formulas, regular_polygon and
// polar_angles produce what their comments promise.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "geometry/overlap.h"
#include "geometry/polygon.h"

namespace polygran {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

struct Refusal {
  const char* name;
  std::vector<Vec2> corners;
  const char* reason;  // a phrase the message must contain
};
std::ostream& operator<<(std::ostream& os, const Refusal& r) { return os << r.name; }

class CheckConvexCcwRefuses : public ::testing::TestWithParam<Refusal> {};

// The message starts with the caller's name for the polygon and says what is wrong.
TEST_P(CheckConvexCcwRefuses, WithAMessageNamingThePolygonAndTheFault) {
  const Refusal& c = GetParam();
  const std::string what = "particle 17";
  try {
    check_convex_ccw(c.corners, what);
    ADD_FAILURE() << c.name << " was accepted";
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(what + ": ", 0), 0u) << message;
    EXPECT_NE(message.find(c.reason), std::string::npos) << "expected \"" << c.reason << "\" in: " << message;
  }
}

const double kNaN = std::numeric_limits<double>::quiet_NaN();

INSTANTIATE_TEST_SUITE_P(
    BadPolygons, CheckConvexCcwRefuses,
    ::testing::Values(
        Refusal{"clockwise_square", {{0, 0}, {0, 1}, {1, 1}, {1, 0}}, "listed clockwise"},
        Refusal{"clockwise_triangle", {{0, 0}, {0, 1e-3}, {1e-3, 0}}, "listed clockwise"},
        // An arrow: counter-clockwise overall, reflex at corner 3 (1, 1).
        Refusal{"non_convex_arrow", {{0, 0}, {2, 0}, {2, 2}, {1, 1}, {0, 2}}, "corner 3 (1, 1) is clockwise"},
        Refusal{"repeated_corner", {{0, 0}, {1, 0}, {1, 0}, {0, 1}}, "corners 1 and 2 coincide"},
        Refusal{"first_corner_repeated_at_the_end", {{0, 0}, {1, 0}, {0, 1}, {0, 0}}, "corners 3 and 0 coincide"},
        Refusal{"two_corners", {{0, 0}, {1, 0}}, "at least 3 corners, found 2"},
        Refusal{"no_corners", {}, "at least 3 corners, found 0"},
        Refusal{"straight_corner", {{0, 0}, {1, 0}, {2, 0}, {1, 1}}, "corner 1 (1, 0) is straight"},
        Refusal{"all_collinear", {{0, 0}, {1, 0}, {2, 0}}, "straight"},
        // Every turn to the left, winding twice: the pentagram.
        Refusal{"pentagram",
                {{std::cos(0.0), std::sin(0.0)},
                 {std::cos(4 * M_PI / 5), std::sin(4 * M_PI / 5)},
                 {std::cos(8 * M_PI / 5), std::sin(8 * M_PI / 5)},
                 {std::cos(12 * M_PI / 5), std::sin(12 * M_PI / 5)},
                 {std::cos(16 * M_PI / 5), std::sin(16 * M_PI / 5)}},
                "wind around more than once"},
        Refusal{"not_a_number", {{0, 0}, {1, 0}, {kNaN, 1}}, "corner 2 is not a finite number"}),
    [](const ::testing::TestParamInfo<Refusal>& info) { return std::string(info.param.name); });

TEST(CheckConvexCcw, AcceptsRegularAndRandomConvexPolygons) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int n = 3; n <= kMaxCorners; ++n) {
    const double r = std::pow(10.0, -4 + 4 * unit(rng));
    EXPECT_NO_THROW(check_convex_ccw(regular_polygon(n, r, 2 * M_PI * unit(rng)), "regular")) << n;
  }
  // Points on an ellipse at sorted random angles, far from the origin.
  for (int t = 0; t < 200; ++t) {
    std::vector<double> angle(3 + t % 20);
    for (double& a : angle) a = 2 * M_PI * unit(rng);
    std::sort(angle.begin(), angle.end());
    bool distinct = true;
    for (std::size_t k = 1; k < angle.size(); ++k) distinct = distinct && angle[k] - angle[k - 1] > 1e-3;
    if (!distinct || angle.back() - angle.front() > 2 * M_PI - 1e-3) continue;
    std::vector<Vec2> c;
    for (double a : angle) c.emplace_back(0.3 + 1e-3 * std::cos(a), -0.2 + 0.4e-3 * std::sin(a));
    EXPECT_NO_THROW(check_convex_ccw(c, "ellipse"));
  }
}

// Regular n-gon of circumradius r: n isosceles triangles (centre, p_k, p_k+1)
// of apex angle 2 pi / n and legs r. Area: n (r^2/2) sin(2 pi/n). Polar
// moment of a triangle with a corner at the origin and the others at a, b:
// (A/6)(|a|^2 + a.b + |b|^2) = (A r^2 / 6)(2 + cos(2 pi/n)); summed,
// I = m r^2 (2 + cos(2 pi/n)) / 6 = m r^2 (1 + 2 cos^2(pi/n)) / 6, about the
// centre, which is the centroid. (n -> infinity: m r^2 / 2, the disk.)
//
// Tolerances. At the origin the corners carry one rounding each (relative
// eps) and the fan sums n positive terms: relative 16 n eps. Moved to x0,
// each corner is rounded by eps |x0| / 2 absolute, a relative perturbation
// of the shape of up to eps |x0| / r: the area changes by up to twice that,
// the moment (~ r^4) four times, the centroid by eps |x0|.
class RegularPolygonMassProperties : public ::testing::TestWithParam<int> {};

TEST_P(RegularPolygonMassProperties, MatchTheAnalyticFormulas) {
  const int n = GetParam();
  const double r = 1e-3, density = 5000.0;  // the paper's areal density, kg/m^2
  for (const Vec2& x0 : {Vec2(0, 0), Vec2(0.37, -0.81), Vec2(-12.5, 3.25)}) {
    SCOPED_TRACE("centre (" + std::to_string(x0.x()) + ", " + std::to_string(x0.y()) + ")");
    std::vector<Vec2> corners = regular_polygon(n, r, 0.1 * n);
    for (Vec2& c : corners) c += x0;
    const MassProperties m = mass_properties(corners, density);
    const double area = 0.5 * n * r * r * std::sin(2 * M_PI / n);
    const double c = std::cos(M_PI / n);
    const double inertia = density * area * r * r * (1 + 2 * c * c) / 6;
    const double shape = kEps * x0.lpNorm<Eigen::Infinity>() / r;  // relative perturbation of the corners
    EXPECT_NEAR(m.area, area, area * (16 * n * kEps + 4 * shape));
    EXPECT_NEAR(m.mass, density * area, density * area * (16 * n * kEps + 4 * shape));
    EXPECT_NEAR(m.inertia, inertia, inertia * (16 * n * kEps + 8 * shape));
    EXPECT_LE((m.centroid - x0).norm(), 16 * n * kEps * r + 2 * kEps * x0.norm());
  }
}

INSTANTIATE_TEST_SUITE_P(ThreeToSixtyThreeCorners, RegularPolygonMassProperties, ::testing::Range(3, 64));

// A rectangle a x b centred at c, turned by theta: area a b, centroid c,
// polar moment about c m (a^2 + b^2) / 12.
TEST(RectangleMassProperties, MatchTheAnalyticFormulas) {
  const double a = 3e-3, b = 1e-3, density = 2.5;
  for (const Vec2& centre : {Vec2(0, 0), Vec2(0.37, -0.81)}) {
    for (double theta : {0.0, 0.3, 2.0}) {
      std::vector<Vec2> corners;
      for (const Vec2& h : {Vec2(-a / 2, -b / 2), Vec2(a / 2, -b / 2), Vec2(a / 2, b / 2), Vec2(-a / 2, b / 2)})
        corners.push_back(centre + rotate(h, std::cos(theta), std::sin(theta)));
      const MassProperties m = mass_properties(corners, density);
      const double shape = kEps * centre.lpNorm<Eigen::Infinity>() / b;
      EXPECT_NEAR(m.area, a * b, a * b * (64 * kEps + 4 * shape));
      EXPECT_NEAR(m.mass, density * a * b, density * a * b * (64 * kEps + 4 * shape));
      const double inertia = density * a * b * (a * a + b * b) / 12;
      EXPECT_NEAR(m.inertia, inertia, inertia * (64 * kEps + 8 * shape));
      EXPECT_LE((m.centroid - centre).norm(), 64 * kEps * a + 2 * kEps * centre.norm());
    }
  }
}

TEST(SignedArea, IsPositiveCounterClockwiseAndNegativeClockwise) {
  const std::vector<Vec2> square{{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  EXPECT_DOUBLE_EQ(signed_area(square.data(), 4), 4.0);
  const std::vector<Vec2> reversed(square.rbegin(), square.rend());
  EXPECT_DOUBLE_EQ(signed_area(reversed.data(), 4), -4.0);
}

TEST(RegularPolygon, HasEqualEdgesOnTheCircleCounterClockwiseFromThePhase) {
  for (int n : {3, 4, 15, 63, kMaxCorners}) {
    const double r = 0.75e-3, phase = 1.1;
    const std::vector<Vec2> p = regular_polygon(n, r, phase);
    ASSERT_EQ(static_cast<int>(p.size()), n);
    EXPECT_NEAR((p[0] - r * Vec2(std::cos(phase), std::sin(phase))).norm(), 0.0, 4 * kEps * r);
    const double side = 2 * r * std::sin(M_PI / n);
    for (int k = 0; k < n; ++k) {
      EXPECT_NEAR(p[k].norm(), r, 4 * kEps * r);
      EXPECT_NEAR((p[(k + 1) % n] - p[k]).norm(), side, 16 * kEps * r);
    }
    EXPECT_GT(signed_area(p.data(), n), 0.0);
    EXPECT_NO_THROW(check_convex_ccw(p, "regular polygon"));
  }
}

TEST(RegularPolygon, RefusesTooFewCornersAndNonPositiveRadii) {
  EXPECT_THROW(regular_polygon(2, 1e-3), std::invalid_argument);
  EXPECT_THROW(regular_polygon(0, 1e-3), std::invalid_argument);
  EXPECT_THROW(regular_polygon(5, 0.0), std::invalid_argument);
  EXPECT_THROW(regular_polygon(5, -1e-3), std::invalid_argument);
  EXPECT_THROW(regular_polygon(5, std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
}

// polar_angles: ascending and unwrapped, angles[0] <= angles[k] < angles[0] + 2 pi,
// whatever the polar angle of corner 0 (here just below pi, so the table wraps).
TEST(PolarAngles, AreAscendingAndUnwrappedFromCornerZero) {
  for (double phase : {0.0, 3.1, -3.1, 10.0}) {
    const std::vector<Vec2> p = regular_polygon(15, 1e-3, phase);
    std::vector<double> a(15);
    polar_angles(p.data(), 15, Vec2::Zero(), a.data());
    for (int k = 0; k < 15; ++k) {
      EXPECT_GE(a[k], a[0]);
      EXPECT_LT(a[k], a[0] + 2 * M_PI);
      if (k > 0) {
        EXPECT_NEAR(a[k] - a[k - 1], 2 * M_PI / 15, 1e-12);
      }
      EXPECT_NEAR(std::cos(a[k]), p[k].x() / 1e-3, 1e-12);
      EXPECT_NEAR(std::sin(a[k]), p[k].y() / 1e-3, 1e-12);
    }
  }
}

// uniform_angle_step: 2 pi / n for the corners of a regular polygon about its
// centre, whatever its phase (the closed-form edge window relies on it), and 0
// for corners at unequal angles: a rectangle, or a regular polygon with one
// corner moved by 1e-6 rad, or seen from a point off its centre.
TEST(UniformAngleStep, IsTwoPiOverNForRegularPolygonsOnly) {
  for (int n : {3, 4, 15, 63})
    for (double phase : {0.0, 3.1, -3.1, 10.0}) {
      const std::vector<Vec2> p = regular_polygon(n, 1e-3, phase);
      std::vector<double> a(n);
      polar_angles(p.data(), n, Vec2::Zero(), a.data());
      EXPECT_DOUBLE_EQ(uniform_angle_step(a.data(), n), 2 * M_PI / n) << n << " " << phase;
      polar_angles(p.data(), n, Vec2(1e-5, 0.0), a.data());
      EXPECT_EQ(uniform_angle_step(a.data(), n), 0.0) << n << " " << phase;
      polar_angles(p.data(), n, Vec2::Zero(), a.data());
      a[n / 2] += 1e-6;
      EXPECT_EQ(uniform_angle_step(a.data(), n), 0.0) << n << " " << phase;
    }
  const std::vector<Vec2> r = rectangle(0.0, 0.0, 2e-3, 1e-3);
  std::vector<double> a(4);
  polar_angles(r.data(), 4, Vec2(1e-3, 0.5e-3), a.data());
  EXPECT_EQ(uniform_angle_step(a.data(), 4), 0.0);
}

}  // namespace
}  // namespace polygran
