// A polygon released tilted on one corner on a floor topples onto a face
// and rocks. The paper expects the normal dissipation to damp that rocking
// away ("the normal dissipation dampens away rotations anyway, depending on
// the number of corners used"). With the damping spread along the contact
// line (law.damping_couple) the swings never grow and the polygon comes to
// rest on a face. While it rocks on a face its overlap area hardly changes,
// so the damping's resultant alone (the default, the paper's form) leaves the
// rocking undamped, and for a 15-gon the swings even grow
// (forces/contact_force.h, normal_damping_couple).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "../../support/test_scenes.h"
#include "core/world.h"

namespace polygran {
namespace {

using testing::box;
using testing::ngon_at;

struct RockingCase {
  int corners;
  double rest_within;  // s
  double window;       // s: longer than a swing, several within the rocking
};

class RockingPolygon : public ::testing::TestWithParam<RockingCase> {};

TEST_P(RockingPolygon, ComesToRestOnAFaceWithSwingsThatNeverGrow) {
  const RockingCase& c = GetParam();
  WorldSettings s;  // the paper's law: Y = 1e7 N/m, mu = 0.6, gamma_n = 1
  s.threads = 1;
  s.law.damping_couple = true;
  World w(s);
  w.add_wall("floor", box(-0.05, -2e-3, 0.05, 0.0));
  const double r = 0.5e-3;
  // The lowest corner a quarter of the corner spacing off the vertical below
  // the centre (6 degrees for 15 corners), so the polygon topples.
  const double spacing = 2.0 * M_PI / c.corners;
  std::vector<Vec2> p = ngon_at(c.corners, r, Vec2::Zero(), -0.5 * M_PI + 0.25 * spacing);
  double lowest = 0.0;
  for (const Vec2& x : p) lowest = std::min(lowest, x.y());
  for (Vec2& x : p) x.y() -= lowest;  // touching the floor
  w.add_particle(p, 5000.0, Vec2::Zero());

  // At rest: below 1e-7 of the energy it falls with (3e-7 J for 15 corners),
  // far below the protocol's default rest criterion (1e-9 J) and far above
  // the jitter of a polygon lying on a floor (1e-17 J).
  constexpr double kRest = 1e-14;  // J
  const double window = c.window;
  const int steps_per_window = static_cast<int>(std::lround(window / s.dt));
  std::vector<double> peak;
  double at_rest_since = -1.0;
  while (w.time() < c.rest_within + 0.2 && at_rest_since < 0.0) {
    double most = 0.0;
    for (int k = 0; k < steps_per_window; ++k) {
      w.step();
      most = std::max(most, w.kinetic_energy());
    }
    peak.push_back(most);
    if (most < kRest) at_rest_since = w.time();
  }
  ASSERT_GE(peak.size(), 2u);
  // Each window's largest kinetic energy after the fall at most the one
  // before, as long as it rocks.
  int compared = 0;
  for (std::size_t k = 2; k < peak.size() && peak[k - 1] > kRest; ++k, ++compared)
    EXPECT_LE(peak[k], peak[k - 1] * (1.0 + 1e-9)) << "window " << k << " of " << window << " s";
  // The law is checked over several windows, not vacuously.
  EXPECT_GE(compared, 3) << "windows of " << window << " s compared while it rocks";
  ASSERT_GT(at_rest_since, 0.0) << "still moving at t = " << w.time() << " s, largest kinetic energy of the last "
                                << window << " s: " << peak.back() << " J";
  EXPECT_LE(at_rest_since, c.rest_within);
  // At rest on a face: its two lowest corners level to within 1e-3 of an edge.
  const Particles& q = w.particles();
  std::vector<double> heights;
  for (int m = 0; m < q.corner_count[0]; ++m) heights.push_back(q.world_corners[q.corner_begin[0] + m].y());
  std::sort(heights.begin(), heights.end());
  const double edge = 2.0 * r * std::sin(M_PI / c.corners);
  EXPECT_LT(heights[1] - heights[0], 1e-3 * edge);
}

INSTANTIATE_TEST_SUITE_P(Corners, RockingPolygon,
                         ::testing::Values(RockingCase{4, 0.5, 0.01}, RockingCase{7, 0.6, 0.02},
                                           RockingCase{15, 2.5, 0.1}),
                         [](const ::testing::TestParamInfo<RockingCase>& i) {
                           return std::to_string(i.param.corners) + "_corners";
                         });

}  // namespace
}  // namespace polygran
