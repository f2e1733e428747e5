// Binary collisions: energy conservation without dissipation, and the
// coefficient of restitution as a function of the normal damping, against
// the damped oscillator's.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "../../support/test_scenes.h"
#include "core/world.h"

namespace polygran {
namespace {

using testing::ngon_at;

struct Collision {
  double e_before, e_after;  // kinetic energy, J
  double restitution;        // -(relative velocity after) / (before), along the line
  double max_stiffness;      // max over the contact of Y l / l_c (N/m)
  double reduced_mass;       // kg
  double mean_length_ratio;  // contact_length / l_c, averaged over the contact's steps
  int steps;
};

// Two equal n-gons approach head-on along x with speed v each. Corner 0 at
// angle pi/n puts an edge facing +x; the second polygon is turned by a
// further pi so that an edge faces -x (for odd n a corner would face it).
// The faces meet flat, no torque acts and the motion stays one-dimensional.
Collision head_on(int n, double v, const ContactLaw& law) {
  WorldSettings s;
  s.gravity = Vec2::Zero();
  s.law = law;
  World w(s);
  const double r = 0.5e-3;
  const double apothem = r * std::cos(M_PI / n);
  const double gap = 2.0 * apothem + 2e-6;
  w.add_particle(ngon_at(n, r, Vec2(0, 0), M_PI / n), 5000.0, Vec2(v, 0));
  w.add_particle(ngon_at(n, r, Vec2(gap, 0), M_PI / n + M_PI), 5000.0, Vec2(-v, 0));
  Collision c;
  c.e_before = w.kinetic_energy();
  c.max_stiffness = 0.0;
  c.reduced_mass = 0.5 * w.particles().mass[0];
  bool touched = false;
  int steps = 0, contact_steps = 0;
  double length_ratio_sum = 0.0;
  for (; steps < 200000; ++steps) {
    w.step();
    if (w.contacts().size() > 0) {
      touched = true;
      const Contact& ct = w.contacts().items[0];
      const double r_i = (ct.contact_point - w.particles().position[0]).norm();
      const double r_j = (ct.contact_point - w.particles().position[1]).norm();
      const double l_c = 4 * r_i * r_j / (r_i + r_j);
      const double contact_length = w.contacts().details[0].contact_length;
      c.max_stiffness = std::max(c.max_stiffness, law.youngs_modulus * contact_length / l_c);
      length_ratio_sum += contact_length / l_c;
      ++contact_steps;
    } else if (touched) {
      break;
    }
  }
  EXPECT_TRUE(touched);
  c.steps = steps;
  c.mean_length_ratio = contact_steps > 0 ? length_ratio_sum / contact_steps : 0.0;
  c.e_after = w.kinetic_energy();
  const double v_rel_after = w.particles().velocity[1].x() - w.particles().velocity[0].x();
  c.restitution = v_rel_after / (2.0 * v);
  return c;
}

struct HeadOnCase {
  int corners;
  double speed;  // m/s
};

class ElasticCollision : public ::testing::TestWithParam<HeadOnCase> {};

// Velocity Verlet is symplectic: for the conservative part of the law the
// energy error is bounded, of order (omega dt)^2 of the stiffest moment of
// the contact, omega^2 = k_max / m_red, with no secular drift. After the
// pair separates no potential energy is left, so the kinetic energy must
// come back to within that bound.
TEST_P(ElasticCollision, KeepsKineticEnergyWithoutDampingAndFriction) {
  const HeadOnCase& hc = GetParam();
  const Collision c = head_on(hc.corners, hc.speed, testing::elastic_only());
  const double omega_dt = std::sqrt(c.max_stiffness / c.reduced_mass) * 2e-6;
  const double bound = omega_dt * omega_dt;
  EXPECT_LT(std::abs(c.e_after - c.e_before) / c.e_before, bound)
      << "omega dt = " << omega_dt << ", steps " << c.steps;
  EXPECT_GT(c.restitution, 1.0 - bound);
}

INSTANTIATE_TEST_SUITE_P(Cases, ElasticCollision,
                         ::testing::Values(HeadOnCase{15, 0.01}, HeadOnCase{15, 0.1},
                                           HeadOnCase{63, 0.01}, HeadOnCase{63, 0.1},
                                           HeadOnCase{4, 0.05}));

TEST(DampedCollision, RestitutionFallsMonotonicallyAsDampingGrows) {
  const std::vector<double> gammas = {0.0, 0.1, 0.3, 1.0, 3.0, 10.0};
  std::vector<double> e;
  for (double g : gammas) {
    ContactLaw law = testing::elastic_only();
    law.normal_damping = g;
    e.push_back(head_on(15, 0.05, law).restitution);
  }
  EXPECT_NEAR(e.front(), 1.0, 1e-3);
  for (std::size_t k = 1; k < e.size(); ++k)
    EXPECT_LT(e[k], e[k - 1]) << "gamma " << gammas[k] << " vs " << gammas[k - 1];
  EXPECT_LT(e.back(), 0.5);
  EXPECT_GE(e.back(), 0.0);
}

// Face on, the overlap is a thin strip, A = l delta: the elastic force is a
// linear spring k = Y l / l_c and the damping a linear dashpot
// c = gamma_n sqrt(Y m_red) l / l_c, so the collision is a damped oscillator
// of zeta = beta / omega_0 = (gamma_n / 2) sqrt(l / l_c). Since the damping
// may not pull, the contact ends where the force m (omega_0^2 x + 2 beta x')
// first vanishes, at omega t_c = pi - atan2(2 beta omega, omega^2 - beta^2)
// (omega^2 = omega_0^2 - beta^2), with the relative velocity
// x'(t_c) = -v0 e^{-beta t_c} (cos omega t_c - (beta / omega) sin omega t_c):
// the restitution of the linear dashpot with the force criterion
// (Schwager & Poeschel, Phys. Rev. E 75, 051304, 2007). Slow impacts keep the
// strip thin (l changes by a fraction of a per cent); the restitution is
// then that of the oscillator and does not depend on the impact speed. The
// time step bounds the agreement: the damping force jumps to c v0 at the
// first touch and falls to zero at the end, each within a step at a phase the
// impact sets, which moves the final velocity by up to about beta dt v0
// (measured: 0.5-0.7 beta dt, alternating with the phase, 2e-6 s steps).
struct DampedCase {
  double gamma_n;
  double speed;  // m/s, each particle
};

class DashpotRestitution : public ::testing::TestWithParam<DampedCase> {};

TEST_P(DashpotRestitution, IsThatOfTheLinearDashpotEndingAtZeroForce) {
  const DampedCase& dc = GetParam();
  ContactLaw law = testing::elastic_only();
  law.normal_damping = dc.gamma_n;
  const Collision c = head_on(15, dc.speed, law);
  const double zeta = 0.5 * dc.gamma_n * std::sqrt(c.mean_length_ratio);
  ASSERT_LT(zeta, 1.0 / std::sqrt(2.0)) << "the closed form below is for the underdamped contact";
  const double omega_ratio = std::sqrt(1.0 - zeta * zeta);  // omega / omega_0
  const double b = zeta / omega_ratio;                      // beta / omega
  const double phase = M_PI - std::atan2(2.0 * b, 1.0 - b * b);  // omega t_c
  const double expected = std::exp(-b * phase) * std::abs(std::cos(phase) - b * std::sin(phase));
  const double beta_dt = zeta * std::sqrt(c.max_stiffness / c.reduced_mass) * 2e-6;
  EXPECT_NEAR(c.restitution, expected, beta_dt) << "zeta " << zeta << ", l / l_c " << c.mean_length_ratio;
}

INSTANTIATE_TEST_SUITE_P(Cases, DashpotRestitution,
                         ::testing::Values(DampedCase{0.3, 0.001}, DampedCase{0.3, 0.02}, DampedCase{1.0, 0.001},
                                           DampedCase{1.0, 0.005}, DampedCase{1.0, 0.02}, DampedCase{2.0, 0.001},
                                           DampedCase{2.0, 0.02}, DampedCase{2.5, 0.005}),
                         [](const ::testing::TestParamInfo<DampedCase>& p) {
                           const int g = static_cast<int>(std::lround(10 * p.param.gamma_n));
                           const int v = static_cast<int>(std::lround(1e6 * p.param.speed));
                           return "gamma_" + std::to_string(g) + "_tenths_at_" + std::to_string(v) + "_um_per_s";
                         });

// A contact's age (the VTK 'age', now - start_time) counts from the
// positions at which the pair first overlaps: zero at the step that finds it,
// one dt a step later, whether a step or a re-evaluation found it.
TEST(ContactAge, IsZeroWhereTheContactIsFoundAndGrowsByOneStepPerStep) {
  WorldSettings s;
  s.gravity = Vec2::Zero();
  World w(s);
  const double r = 0.5e-3, apothem = r * std::cos(M_PI / 15);
  w.add_particle(ngon_at(15, r, Vec2(0, 0), M_PI / 15), 5000.0, Vec2(0.01, 0));
  w.add_particle(ngon_at(15, r, Vec2(2.0 * apothem + 1e-7, 0), M_PI / 15 + M_PI), 5000.0, Vec2(-0.01, 0));
  int steps = 0;
  while (w.contacts().size() == 0 && steps < 1000) {
    w.step();
    ++steps;
  }
  ASSERT_EQ(w.contacts().size(), 1) << "no contact after " << steps << " steps";
  EXPECT_GT(steps, 1);
  EXPECT_EQ(w.time() - w.contacts().items[0].start_time, 0.0);
  const double found = w.time();
  w.step();
  ASSERT_EQ(w.contacts().size(), 1);
  EXPECT_EQ(w.contacts().items[0].start_time, found);
  EXPECT_DOUBLE_EQ(w.time() - w.contacts().items[0].start_time, s.dt);

  // Found by a re-evaluation (a stopper removed, cohesion switched off):
  // placed overlapping at t = 0.5 s.
  World placed(s);
  placed.add_particle(ngon_at(15, r, Vec2(0, 0), M_PI / 15), 5000.0, Vec2::Zero());
  placed.add_particle(ngon_at(15, r, Vec2(2.0 * apothem - 1e-7, 0), M_PI / 15 + M_PI), 5000.0, Vec2::Zero());
  placed.set_clock(0.5, 250000);
  placed.compute_forces();
  ASSERT_EQ(placed.contacts().size(), 1);
  EXPECT_EQ(placed.contacts().items[0].start_time, 0.5);
}

}  // namespace
}  // namespace polygran
