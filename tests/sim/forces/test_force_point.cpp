// Where the contact forces act, and what that does to a face pressed flat
// into a floor and tilted by alpha (both of its corners in the floor).
//
// The paper's force point, the midpoint of the crossing points S1 S2, lies
// where the polygon's outline crosses the floor line: tilting the face moves
// it to the shallower side, so the net normal force turns the polygon further
// (a negative rotational stiffness, about N h for a centre at height h). The
// centroid of the overlap moves to the deeper side and turns it back, as a
// pressure proportional to the local depth would. Without cohesion the range
// of tilts with both corners in is a few 1e-4 rad at rest under gravity, and
// beyond it the corner contact turns the polygon back; cohesion pulls the
// face deeper and widens that range (0.09 rad for a 15-gon at k_coh = 1e5
// N/m), so a grain glued on a single face contact (a heap's surface, the
// collecting floor) can rock with growing swings under the paper's choice
// (docs/ARCHITECTURE.md, "The force point").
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

// The part of a convex polygon below the line y = 0 (Sutherland-Hodgman), with
// the two points where its outline crosses the line.
struct BelowTheLine {
  std::vector<Vec2> polygon;
  std::vector<Vec2> crossings;
};

BelowTheLine clip_below_the_line(const std::vector<Vec2>& p) {
  BelowTheLine out;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const Vec2& a = p[k];
    const Vec2& b = p[(k + 1) % p.size()];
    if (a.y() <= 0.0) out.polygon.push_back(a);
    if ((a.y() < 0.0) != (b.y() < 0.0)) {
      const double t = a.y() / (a.y() - b.y());
      const Vec2 x(a.x() + t * (b.x() - a.x()), 0.0);
      out.polygon.push_back(x);
      out.crossings.push_back(x);
    }
  }
  return out;
}

Vec2 centroid(const std::vector<Vec2>& p) {
  double twice_area = 0.0;
  Vec2 moment = Vec2::Zero();
  for (std::size_t k = 0; k < p.size(); ++k) {
    const Vec2& a = p[k];
    const Vec2& b = p[(k + 1) % p.size()];
    const double c = cross(a, b);
    twice_area += c;
    moment += c * (a + b);
  }
  return moment / (3.0 * twice_area);
}

struct TiltCase {
  int corners;
  double tilt;   // rad, counter-clockwise
  double k_coh;  // N/m
  double depth;  // m, of the face's middle: a net push for both k_coh
  // Both corners of one face in and none of the next ones: a face contact.
  bool face_contact;
  // The face long against the overlap's depth, (2 w)^2 / (12 depth) above the
  // centre's height h (w half the face): the overlap's centroid then moves to
  // the deeper side by more than the rotation about the centre moves the face
  // to the other. Not so for a 63-gon's face of 50 um pressed 1 um: nearly a
  // disk, whose contact stays below its centre as it rolls.
  bool centroid_restores;
};

void PrintTo(const TiltCase& c, std::ostream* os) {
  *os << c.corners << " corners, tilt " << c.tilt << " rad, k_coh " << c.k_coh << " N/m, depth " << c.depth << " m";
}

class TiltedFace : public ::testing::TestWithParam<TiltCase> {
 protected:
  // The n-gon (circumradius 0.5 mm) with a face down, tilted by `tilt` about
  // its centre and pressed into a floor by `depth` at its face's middle; no
  // gravity, no damping, no friction: the only force is the normal one.
  struct Evaluated {
    std::vector<Vec2> corners;
    Vec2 centre, force;
    double torque;
  };
  Evaluated evaluate(ForcePoint point) const {
    const TiltCase& c = GetParam();
    WorldSettings s;
    s.gravity = Vec2::Zero();
    s.threads = 1;
    s.law = testing::elastic_only();
    s.law.k_coh = c.k_coh;
    s.law.force_point = point;
    World w(s);
    w.add_wall("floor", box(-0.05, -2e-3, 0.05, 0.0));
    const double r = 0.5e-3, depth = c.depth;
    const double apothem = r * std::cos(M_PI / c.corners);
    const Vec2 centre(0.0, apothem * std::cos(c.tilt) - depth);
    std::vector<Vec2> p = ngon_at(c.corners, r, centre, -0.5 * M_PI + M_PI / c.corners + c.tilt);
    w.add_particle(p, 5000.0, Vec2::Zero());
    w.compute_forces();
    EXPECT_EQ(w.wall_contacts().size(), 1u);
    const Particles& q = w.particles();
    return {p, q.position[0], q.force[0], q.torque[0]};
  }
};

TEST_P(TiltedFace, CrossingMidpointTurnsItFurtherAndOverlapCentroidTurnsItBack) {
  const TiltCase& c = GetParam();
  for (const ForcePoint point : {ForcePoint::crossing_midpoint, ForcePoint::overlap_centroid}) {
    const Evaluated e = evaluate(point);
    const BelowTheLine below = clip_below_the_line(e.corners);
    // The outline crosses the floor line twice; for a face contact on the
    // two edges next to the face, not on the face.
    ASSERT_EQ(below.crossings.size(), 2u);
    if (c.face_contact) {
      ASSERT_EQ(below.polygon.size(), 4u);
    }
    // S1 S2 lies on the floor line, so the normal (perpendicular to it) is
    // vertical and the force is all along y, pushing the polygon out.
    ASSERT_GT(e.force.y(), 0.0);
    EXPECT_LT(std::abs(e.force.x()), 1e-12 * e.force.y());
    const double point_x = point == ForcePoint::crossing_midpoint
                               ? 0.5 * (below.crossings[0].x() + below.crossings[1].x())
                               : centroid(below.polygon).x();
    // The torque about the centre of a vertical force acting at point_x,
    // with the point located to 1e-12 of the radius (the rounding of the
    // overlap polygon's sums; the centroid of a 63-gon's sliver lies within
    // 1e-8 m of the centre's vertical, so a relative tolerance would not do).
    const double expected = (point_x - e.centre.x()) * e.force.y();
    EXPECT_NEAR(e.torque, expected, 1e-12 * 0.5e-3 * e.force.y())
        << (point == ForcePoint::crossing_midpoint ? "crossing midpoint" : "overlap centroid");
    // Its sense: with the tilt at the midpoint for a face contact, against
    // it at the centroid for a long face.
    if (point == ForcePoint::crossing_midpoint && c.face_contact) {
      EXPECT_GT(e.torque * c.tilt, 0.0) << "the paper's force point turns the face further";
    }
    if (point == ForcePoint::overlap_centroid && c.centroid_restores) {
      EXPECT_LT(e.torque * c.tilt, 0.0) << "the overlap centroid turns the face back";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Faces, TiltedFace,
                         ::testing::Values(TiltCase{4, 1e-3, 0.0, 1e-6, true, true},
                                           TiltCase{4, -1e-3, 0.0, 1e-6, true, true},
                                           TiltCase{15, 4e-3, 0.0, 1e-6, true, true},
                                           TiltCase{15, -5e-2, 1e5, 12e-6, true, true},
                                           TiltCase{63, 2e-2, 0.0, 1e-6, true, false},
                                           TiltCase{63, -1e-1, 1e5, 15e-6, false, false}));

// A 15-gon glued face down to a floor (k_coh = 1e5 N/m, the paper's strong
// cohesion; gravity; the paper's law otherwise) and set spinning gently after
// it has settled. With the force at the overlap centroid its rocking never
// gains energy: the largest kinetic energy of each 0.1 s stays below the
// kinetic energy it was given, and it stays on its face. (The normal damping's
// resultant does not damp the rocking; law.damping_couple would.)
TEST(GluedGrain, RockingOnItsFaceNeverGainsEnergyWithTheForceAtTheOverlapCentroid) {
  WorldSettings s;
  s.threads = 1;
  s.law.k_coh = 1e5;
  s.law.force_point = ForcePoint::overlap_centroid;
  World w(s);
  w.add_wall("floor", box(-0.05, -2e-3, 0.05, 0.0));
  const int n = 15;
  const double r = 0.5e-3;
  std::vector<Vec2> p = ngon_at(n, r, Vec2::Zero(), -0.5 * M_PI + M_PI / n);
  double lowest = 0.0;
  for (const Vec2& x : p) lowest = std::min(lowest, x.y());
  for (Vec2& x : p) x.y() -= lowest;  // the face on the floor
  w.add_particle(p, 5000.0, Vec2::Zero());
  for (int k = 0; k < 100000; ++k) w.step();  // 0.2 s: pulled in, at rest
  ASSERT_LT(w.kinetic_energy(), 1e-16);
  w.particles().angular_velocity[0] = 0.1;  // rad/s
  w.set_forces_valid(false);
  const double given = w.kinetic_energy();
  ASSERT_GT(given, 1e-12);
  const int steps_per_window = static_cast<int>(std::lround(0.1 / s.dt));
  for (int window = 0; window < 10; ++window) {
    double most = 0.0;
    for (int k = 0; k < steps_per_window; ++k) {
      w.step();
      most = std::max(most, w.kinetic_energy());
    }
    EXPECT_LE(most, given) << "window " << window << " ending at t = " << w.time() << " s";
  }
  // Still on the face it was glued with: turned by less than half a corner spacing.
  EXPECT_LT(std::abs(w.particles().angle[0]), M_PI / n);
}

}  // namespace
}  // namespace polygran
