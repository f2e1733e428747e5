// OverlapAreaGrowsAsPenetrationToThreeHalves: two equal regular 63-gons
// pushed together along a line overlap like two circles, A ~ depth^(3/2)
// (paper, Section 2: polygons with many corners interact via a Hertzian law).
//
// Where the law holds for a 63-gon of circumradius r. Its outline departs from
// the circle by the sagitta s = r (1 - cos(pi/63)) = 1.24e-3 r over edges of
// length l = 2 r sin(pi/63) = 0.0997 r. The overlap of two circles at depth d
// (approach of the centres from touching) has a contact line of length
// ~2 sqrt(r d); while it spans only an edge or two the faceting decides the
// shape of the overlap (edge on edge: A ~ l d, exponent 1; corner into edge:
// a triangle, exponent 2), and the faceting's relative correction to the
// area decays only as ~s/d. The contact line spans two edges at
// d_f = l^2 / r = 8 s (0.0099 r); we fit from 2 d_f (16 sagittas, where the
// local exponent is within ~0.1 of 3/2) up to 0.2 r, where the circles' own
// correction to the exponent, -(3/40) d / r, is still only 0.015. (Fitting
// from the sagitta itself gives 1.29 edge-to-edge and 1.64 corner-to-edge:
// the law does not hold there.)
//
// At every depth the area also lies between the lens areas of the inscribed
// and the circumscribed circles at the same centre distance (each polygon
// contains the first and lies in the second), an exact bound.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "geometry/overlap.h"
#include "geometry/polygon.h"
#include "geometry_support.h"

namespace polygran::test {
namespace {

struct Approach {
  const char* name;
  bool corner_first;  // i meets j with a corner (else with an edge); j always faces i with an edge
  double direction;   // rad: the line of approach (both polygons turned with it)
};
std::ostream& operator<<(std::ostream& os, const Approach& a) { return os << a.name; }

// Area of the lens of two circles of radius rho with centres c apart.
double lens_area(double rho, double c) {
  if (c >= 2 * rho) return 0.0;
  return 2 * rho * rho * std::acos(c / (2 * rho)) - 0.5 * c * std::sqrt(4 * rho * rho - c * c);
}

class OverlapAreaGrowsAsPenetrationToThreeHalves : public ::testing::TestWithParam<Approach> {};

TEST_P(OverlapAreaGrowsAsPenetrationToThreeHalves, FittedExponentIsThreeHalves) {
  const Approach& a = GetParam();
  constexpr int n = 63;
  const double r = 1e-3;
  const double apothem = r * std::cos(M_PI / n);
  const double edge = 2 * r * std::sin(M_PI / n);
  const double d_f = edge * edge / r;
  // In the approach frame, i's corner 0 or its edge (corners at +-pi/n) faces
  // +x; j's edge (corners at pi +- pi/n) faces -x.
  const std::vector<Vec2> body_i = regular_polygon(n, r, a.corner_first ? 0.0 : M_PI / n);
  const std::vector<Vec2> body_j = regular_polygon(n, r, M_PI + M_PI / n);
  const double touching = (a.corner_first ? r : apothem) + apothem;
  const Vec2 u(std::cos(a.direction), std::sin(a.direction));
  const Shape i = place(body_i, Vec2(0.2e-3, -0.1e-3), a.direction);

  constexpr int samples = 40;
  const double lo = 2 * d_f, hi = 0.2 * r;
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (int k = 0; k < samples; ++k) {
    const double depth = lo * std::pow(hi / lo, k / (samples - 1.0));
    const double centre_distance = touching - depth;
    const Shape j = place(body_j, i.position + centre_distance * u, a.direction);
    const Overlap o = overlap(i.view(), j.view());
    ASSERT_EQ(o.status, OverlapStatus::overlapping) << "depth " << depth;
    // The exact bracket (1e-12: rounding of the polygons' corners and of the area).
    EXPECT_GE(o.overlap_area, lens_area(apothem, centre_distance) * (1 - 1e-12)) << "depth " << depth;
    EXPECT_LE(o.overlap_area, lens_area(r, centre_distance) * (1 + 1e-12)) << "depth " << depth;
    const double x = std::log(depth), y = std::log(o.overlap_area);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  const double exponent = (samples * sxy - sx * sy) / (samples * sxx - sx * sx);
  std::cout << "[ exponent ] " << a.name << ": A ~ depth^" << exponent << " for depth in [" << lo / r
            << ", " << hi / r << "] r\n";
  EXPECT_NEAR(exponent, 1.5, 0.05);
}

INSTANTIATE_TEST_SUITE_P(
    SixtyThreeGons, OverlapAreaGrowsAsPenetrationToThreeHalves,
    ::testing::Values(Approach{"edge_to_edge", false, 0.0}, Approach{"corner_to_edge", true, 0.0},
                      Approach{"edge_to_edge_turned", false, 2.2}, Approach{"corner_to_edge_turned", true, -0.9}),
    [](const ::testing::TestParamInfo<Approach>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace polygran::test
