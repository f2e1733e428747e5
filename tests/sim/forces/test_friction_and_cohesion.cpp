// Coulomb friction on an incline and the pull-off force of cohesion.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "../../support/test_scenes.h"
#include "core/world.h"
#include "forces/contact_force.h"
#include "geometry/overlap.h"

namespace polygran {
namespace {

using testing::box;

constexpr double kG = 9.81;
constexpr double kSide = 1e-3;
constexpr double kDensity = 5000.0;

// A square (which tips only beyond 45 degrees) resting on a long horizontal
// floor, with gravity tilted by `incline`: the same physics as a tilted floor,
// with an exact floor geometry. Returns the square's x velocity over time.
struct IncineRun {
  std::vector<double> t, vx, x;
};

// `between_walls`: the floor is wall 1 of three, the others far away, so that
// its contact's history must be found under its own wall index.
// `width` x `height`: the body (a square of side kSide by default); `law`:
// the contact law (the paper's by default).
IncineRun slide(double incline_deg, double duration, bool between_walls = false, const ContactLaw& law = {},
                double width = kSide, double height = kSide) {
  const double th = incline_deg * M_PI / 180.0;
  WorldSettings s;
  s.gravity = kG * Vec2(std::sin(th), -std::cos(th));
  s.law = law;
  const double k_coh = law.k_coh;
  World w(s);
  if (between_walls) w.add_wall("far left", box(-0.3, 0.1, -0.25, 0.2));
  w.add_wall("floor", box(-0.2, -1e-3, 0.2, 0.0));
  if (between_walls) w.add_wall("far right", box(0.25, 0.1, 0.3, 0.2));
  // Start at the static overlap depth: Y w delta / l_c = m g cos(theta) + k_coh w,
  // l_c = 2 (h / 2) = h (a wall enters as the body's mirror image).
  const double m = kDensity * width * height;
  const double depth = (m * kG * std::cos(th) + k_coh * width) * height / (s.law.youngs_modulus * width);
  w.add_particle(box(-width / 2, -depth, width / 2, height - depth), kDensity, Vec2::Zero());
  IncineRun run;
  const int steps = static_cast<int>(duration / s.dt);
  for (int k = 0; k < steps; ++k) {
    w.step();
    if (k % 100 == 0) {
      run.t.push_back(w.time());
      run.vx.push_back(w.particles().velocity[0].x());
      run.x.push_back(w.particles().position[0].x());
    }
  }
  return run;
}

// Least-squares slope of y(x).
double slope(const std::vector<double>& x, const std::vector<double>& y, std::size_t from) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = static_cast<double>(x.size() - from);
  for (std::size_t k = from; k < x.size(); ++k) {
    sx += x[k]; sy += y[k]; sxx += x[k] * x[k]; sxy += x[k] * y[k];
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

class Incline : public ::testing::TestWithParam<double> {};

TEST_P(Incline, RestsBelowArctanMuAndSlidesWithCoulombAccelerationAbove) {
  const double deg = GetParam();
  const double th = deg * M_PI / 180.0;
  const double mu = 0.6;
  const IncineRun run = slide(deg, 0.04);
  if (std::tan(th) < mu) {
    // Static: once the contact has settled (the friction torque rocks the
    // square onto its front edge within the first quarter, a shift of a few
    // tenths of a micrometre), the square only rocks elastically by a few
    // nanometres. Sliding at the smallest sliding angle here would cover
    // about 1e-4 m in the same time; bound the motion by 1e-5 side.
    const std::size_t settled = run.x.size() / 4;
    double excursion = 0.0;
    for (std::size_t k = settled; k < run.x.size(); ++k)
      excursion = std::max(excursion, std::abs(run.x[k] - run.x[settled]));
    EXPECT_LT(excursion, 1e-5 * kSide) << "at " << deg << " deg";
    EXPECT_LT(std::abs(run.x.back()), 1e-3 * kSide) << "at " << deg << " deg";
  } else {
    // Sliding: m a = m g sin(theta) - mu N with N = m g cos(theta). The fit
    // skips the first quarter (the settling of the normal overlap); what is
    // left differs from the law by the residual normal oscillation and the
    // slight forward tilt of the square under the friction torque: 1%.
    const double expected = kG * (std::sin(th) - mu * std::cos(th));
    const double a = slope(run.t, run.vx, run.t.size() / 4);
    EXPECT_NEAR(a, expected, 0.01 * expected) << "at " << deg << " deg";
  }
}

INSTANTIATE_TEST_SUITE_P(Angles, Incline, ::testing::Values(10.0, 25.0, 29.5, 32.5, 36.0, 40.0));

// The static friction of a wall contact is its own spring, kept under the
// pair (particle, wall): with the floor as the middle one of three walls the
// square rests as it does on a floor alone, to the same bits.
class InclineBetweenWalls : public ::testing::TestWithParam<double> {};

TEST_P(InclineBetweenWalls, RestsAsOnTheFloorAlone) {
  const double deg = GetParam();
  const IncineRun alone = slide(deg, 0.02), between = slide(deg, 0.02, true);
  ASSERT_EQ(alone.x.size(), between.x.size());
  for (std::size_t k = 0; k < alone.x.size(); ++k) {
    ASSERT_EQ(between.x[k], alone.x[k]) << "at " << deg << " deg, t = " << alone.t[k] << " s";
    ASSERT_EQ(between.vx[k], alone.vx[k]) << "at " << deg << " deg, t = " << alone.t[k] << " s";
  }
}

INSTANTIATE_TEST_SUITE_P(Angles, InclineBetweenWalls, ::testing::Values(10.0, 25.0, 29.5));

// Cohesion pulls along the normal only, and the repulsion that balances it
// carries the Coulomb limit (configuration.md, law.mu): a cohesive plate of
// width w slides with m a = m g sin(theta) - mu (m g cos(theta) + k_coh w),
// and with mu = 0 as if it had no cohesion at all, a = g sin(theta), however
// strong the cohesion. (Cohesion with a tangential part, or a limit of mu
// times the net normal force, fails these.) The friction's torque must be
// balanced by the normal force acting ahead of the centre, by mu h / 2: at
// the midpoint of the crossing points (the paper's force point) only a
// contact line shortened at the rear gives that, and with it the cohesion
// shrinks (the plate's acceleration came out 2% and 9% above the law's); at
// the overlap's centroid the pressure's tilt does.
// So: the centroid force point, and a flat plate, 4 x 1/4 side, whose shift
// mu h / 2 is far below w / 6 (the whole face stays in contact).
struct CohesiveSlide {
  double incline_deg, mu, k_coh;  // deg, 1, N/m
};
void PrintTo(const CohesiveSlide& c, std::ostream* os) {
  *os << c.incline_deg << " deg, mu " << c.mu << ", k_coh " << c.k_coh << " N/m";
}
class CohesiveIncline : public ::testing::TestWithParam<CohesiveSlide> {};

TEST_P(CohesiveIncline, SlidesWithTheCoulombLimitOfTheRepulsionThatCarriesTheCohesion) {
  const CohesiveSlide& c = GetParam();
  const double th = c.incline_deg * M_PI / 180.0;
  const double width = 4.0 * kSide, height = 0.25 * kSide, m = kDensity * width * height;
  ContactLaw law;
  law.mu = c.mu;
  law.k_coh = c.k_coh;
  law.force_point = ForcePoint::overlap_centroid;
  const IncineRun run = slide(c.incline_deg, 0.04, false, law, width, height);
  const double expected = kG * std::sin(th) - c.mu * (kG * std::cos(th) + c.k_coh * width / m);
  ASSERT_GT(expected, 0.0) << "a case that slides";
  // The tolerance of the dry incline above: 1%.
  const double a = slope(run.t, run.vx, run.t.size() / 4);
  EXPECT_NEAR(a, expected, 0.01 * expected);
}

INSTANTIATE_TEST_SUITE_P(Cases, CohesiveIncline,
                         ::testing::Values(CohesiveSlide{40.0, 0.6, 1.25}, CohesiveSlide{40.0, 0.6, 2.5},
                                           CohesiveSlide{20.0, 0.0, 5e3}, CohesiveSlide{40.0, 0.0, 5e3}));

// Cohesion: a square hanging under a ceiling, face to face. The net upward
// pull of the contact is k_coh s - Y s delta / l_c: largest, k_coh s, as the
// overlap delta goes to zero. So the square hangs if m g < k_coh s and falls
// if m g > k_coh s; walls obey the same law as particles.
struct PullOff {
  double load_ratio;  // m g / (k_coh s)
  bool particle_pair; // hang from another particle instead of the ceiling
};

class Cohesion : public ::testing::TestWithParam<PullOff> {};

TEST_P(Cohesion, HoldsBelowThePullOffForceAndSeparatesAbove) {
  const PullOff c = GetParam();
  const double m = kDensity * kSide * kSide;
  WorldSettings s;
  s.law.k_coh = m * kG / (c.load_ratio * kSide);
  World w(s);
  const double ceiling = 0.0;
  w.add_wall("ceiling", box(-0.01, ceiling, 0.01, ceiling + 1e-3));
  // Start at the static overlap, where one exists, so that no oscillation
  // loads the contact dynamically: Y l delta / l_c = k_coh l - load, with
  // l_c from the law (a wall enters as the particle's mirror image).
  auto static_depth = [&](double length, double load, double l_c) {
    return std::max(1e-9, (s.law.k_coh * length - load) * l_c / (s.law.youngs_modulus * length));
  };
  const double weight = m * kG;
  double hanging_top = ceiling, l_c = characteristic_length(kSide / 2, kSide / 2);
  if (c.particle_pair) {
    // A wide flat plate glued to the ceiling (3 s of contact holds 3 k s,
    // more than both weights) carries the square.
    const double plate_h = 0.3 * kSide, plate_w = 3.0 * kSide;
    const double plate_weight = kDensity * plate_h * plate_w * kG;
    const double d = static_depth(plate_w, plate_weight + weight,
                                  characteristic_length(plate_h / 2, plate_h / 2));
    w.add_particle(box(-plate_w / 2, ceiling - plate_h + d, plate_w / 2, ceiling + d), kDensity,
                   Vec2::Zero());
    hanging_top = ceiling - plate_h + d;
    l_c = characteristic_length(kSide / 2, plate_h / 2);
  }
  const double d = static_depth(kSide, weight, l_c);
  w.add_particle(box(-kSide / 2, hanging_top - kSide + d, kSide / 2, hanging_top + d), kDensity,
                 Vec2::Zero());
  const int square = w.particles().size() - 1;
  const double y0 = w.particles().position[square].y();
  for (int k = 0; k < 20000; ++k) w.step();  // 0.04 s
  const double drop = y0 - w.particles().position[square].y();
  if (c.load_ratio < 1.0) {
    EXPECT_LT(drop, 1e-3 * kSide) << "the square should hang";
  } else {
    // Free fall for most of 0.04 s drops g t^2 / 2 ~ 7.8 mm.
    EXPECT_GT(drop, 5.0 * kSide) << "the square should fall";
  }
}

INSTANTIATE_TEST_SUITE_P(Loads, Cohesion,
                         ::testing::Values(PullOff{0.9, false}, PullOff{1.1, false},
                                           PullOff{0.9, true}, PullOff{1.1, true},
                                           PullOff{0.5, false}, PullOff{2.0, true}));

// A cohesive contact without load rests where its repulsion balances its
// cohesion, Y A / l_c = k_coh l. A corner of a regular N-gon pressed h deep
// into a flat outline (its edges at pi / N to it) has the triangle
// l = 2 h cot(pi / N), A = l h / 2, so it rests at h = 2 k_coh l_c / Y with the
// contact line l = 4 cot(pi / N) k_coh l_c / Y: in proportion to k_coh, the
// paper's lengthening of the contacts with cohesion. l_c = 4 r_i r_j /
// (r_i + r_j) from the force point, on the flat outline: r = r_corner - h for
// the corner's polygon; the apothem for a polygon's face, the corner's own
// distance for a wall (its mirror image). No gravity; a N-gon held corner
// down, released 10 nm into a floor or a polygon's face (both orders of the
// pair), rests glued after 0.3 s (the weakest case, the 15-gon at 1e3 N/m,
// loses a factor 100 of its kinetic energy every 0.05 s).
struct GluedCorner {
  int corners;
  double k_coh;          // N/m
  const char* partner;   // "floor", "face (i = corner)", "face (j = corner)"
};

void PrintTo(const GluedCorner& c, std::ostream* os) {
  *os << c.corners << "-gon, k_coh " << c.k_coh << " N/m, on a " << c.partner;
}

class ContactAtRest : public ::testing::TestWithParam<GluedCorner> {};

TEST_P(ContactAtRest, ItsLineGrowsInProportionToKcoh) {
  const GluedCorner c = GetParam();
  const std::string partner = c.partner;
  const double r = 0.5e-3, apothem = r * std::cos(M_PI / c.corners);
  WorldSettings s;
  s.threads = 1;
  s.gravity = Vec2::Zero();
  s.law.k_coh = c.k_coh;
  World w(s);
  // The corner polygon reaches 10 nm into the flat outline at y = apothem
  // (cohesion acts once the outlines overlap).
  const std::vector<Vec2> corner_down =
      testing::ngon_at(c.corners, r, Vec2(0.0, apothem + r - 1e-8), -0.5 * M_PI);
  // An odd N-gon with a corner at the bottom has a face on top.
  const std::vector<Vec2> face_up = testing::ngon_at(c.corners, r, Vec2::Zero(), -0.5 * M_PI);
  int glued = 0;
  if (partner == "floor") {
    w.add_wall("floor", testing::box(-0.01, apothem - 1e-3, 0.01, apothem));
    glued = w.add_particle(corner_down, kDensity, Vec2::Zero());
  } else if (partner == "face (i = corner)") {
    glued = w.add_particle(corner_down, kDensity, Vec2::Zero());
    w.add_particle(face_up, kDensity, Vec2::Zero());
  } else {
    w.add_particle(face_up, kDensity, Vec2::Zero());
    glued = w.add_particle(corner_down, kDensity, Vec2::Zero());
  }
  for (int k = 0; k < 150000; ++k) w.step();
  ASSERT_EQ(w.contacts().items.size() + w.wall_contacts().items.size(), 1u);
  ASSERT_LT(w.kinetic_energy(), 1e-20) << "J: at rest";

  // The contact as the geometry sees it now.
  const PolygonView corner_view = w.particles().view(glued);
  const Overlap g = partner == "floor" ? overlap(corner_view, w.walls()[0].view())
                                       : overlap(corner_view, w.particles().view(1 - glued));
  ASSERT_EQ(g.crossing_count, 2);
  const double h = -(g.contact_point - corner_view.centre).norm() + r;  // the corner's depth
  ASSERT_GT(h, 0.0);
  // Still corner down: the contact line is the triangle's, l = 2 h cot(pi/N).
  EXPECT_NEAR(g.contact_length, 2.0 * h / std::tan(M_PI / c.corners), 1e-6 * g.contact_length);

  // The law's resting depth, from h = 2 k_coh l_c(h) / Y (l_c changes by h / r).
  const double r_flat = partner == "floor" ? 0.0 : apothem;
  double h_law = 0.0;
  for (int it = 0; it < 50; ++it) {
    const double r_corner = r - h_law;
    const double l_c = characteristic_length(r_corner, partner == "floor" ? r_corner : r_flat);
    h_law = 2.0 * c.k_coh * l_c / s.law.youngs_modulus;
  }
  const double l_law = 2.0 * h_law / std::tan(M_PI / c.corners);
  // Met to rounding (1e-14; 1e-7 in the weakest case, its oscillation still
  // decaying), so 1e-6 is asserted.
  EXPECT_NEAR(g.contact_length, l_law, 1e-6 * l_law)
      << "contact line " << g.contact_length << " m, law " << l_law << " m (depth " << h << " m)";
  // And the area: Y A / l_c = k_coh l.
  EXPECT_NEAR(g.overlap_area, 0.5 * l_law * h_law, 2e-6 * 0.5 * l_law * h_law);
}

// 15-gons at 1e3-3e4 N/m, 63-gons (cot(pi/63) = 20) at 1e3-5e3, every line
// shorter than a face (209 and 50 um).
INSTANTIATE_TEST_SUITE_P(
    Cases, ContactAtRest,
    ::testing::Values(GluedCorner{15, 1e3, "floor"}, GluedCorner{15, 1e4, "floor"}, GluedCorner{15, 3e4, "floor"},
                      GluedCorner{63, 1e3, "floor"}, GluedCorner{63, 5e3, "floor"},
                      GluedCorner{15, 1e4, "face (i = corner)"}, GluedCorner{15, 1e4, "face (j = corner)"},
                      GluedCorner{15, 3e4, "face (i = corner)"}, GluedCorner{15, 3e4, "face (j = corner)"},
                      GluedCorner{63, 5e3, "face (i = corner)"}, GluedCorner{63, 5e3, "face (j = corner)"}));

}  // namespace
}  // namespace polygran
