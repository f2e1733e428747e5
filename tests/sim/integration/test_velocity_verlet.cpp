// The integrator on its own (integration/velocity_verlet.h): exact for a
// constant force; through a contact second order in dt for the elastic
// force, first order with the velocity-dependent terms of the law.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "../../support/test_scenes.h"
#include "core/world.h"
#include "integration/velocity_verlet.h"

namespace polygran {
namespace {

using testing::ngon_at;

// Velocity Verlet integrates a constant acceleration exactly: after any
// number of steps a free particle lies on its parabola and turns at its
// constant rate, up to the rounding of the summed steps (each of the 2 N
// half-kicks and N drifts rounds by at most eps of the value it adds to).
TEST(FreeFlight, FollowsTheParabolaAndTurnsUniformlyToRounding) {
  WorldSettings s;
  s.threads = 1;
  World w(s);
  const Vec2 x0(1e-3, 2e-3), v0(0.3, 1.2);
  const double omega = 7.0;  // rad/s
  w.add_particle(ngon_at(15, 0.5e-3, x0), 5000.0, v0, omega);
  const Vec2 c0 = w.particles().position[0];
  const int steps = 100000;  // 0.2 s
  for (int k = 0; k < steps; ++k) w.step();
  const double t = steps * s.dt;
  const Vec2 expected = c0 + t * v0 + 0.5 * t * t * s.gravity;
  const Vec2 expected_v = v0 + t * s.gravity;
  const double eps = std::numeric_limits<double>::epsilon();
  const Particles& p = w.particles();
  EXPECT_LT((p.position[0] - expected).norm(), steps * eps * expected.norm()) << "m, after " << steps << " steps";
  EXPECT_LT((p.velocity[0] - expected_v).norm(), 2 * steps * eps * std::max(v0.norm(), expected_v.norm()));
  EXPECT_NEAR(p.angle[0], omega * t, steps * eps * omega * t);
  EXPECT_EQ(p.angular_velocity[0], omega);
  // Its kinetic energy is that of translation and rotation.
  const double e = 0.5 * p.mass[0] * p.velocity[0].squaredNorm() + 0.5 * p.inertia[0] * omega * omega;
  EXPECT_NEAR(w.kinetic_energy(), e, 1e-14 * e);
  EXPECT_GT(0.5 * p.inertia[0] * omega * omega, 1e-6 * e);  // the rotation is not negligible in it
}

// A constant torque turns a body as a constant force moves it: the angle
// follows tau t^2 / (2 I) and the angular velocity tau t / I, to rounding.
TEST(FreeFlight, AConstantTorqueTurnsTheBodyUniformlyFaster) {
  WorldSettings s;
  World w(s);
  w.add_particle(ngon_at(15, 0.5e-3, Vec2::Zero()), 5000.0, Vec2::Zero());
  Particles p = w.particles();
  const double tau = 1e-9;  // N m
  p.force[0] = Vec2::Zero();
  p.torque[0] = tau;
  const int steps = 50000;
  const double dt = s.dt;
  for (int k = 0; k < steps; ++k) {
    kick(p, 0, 1, 0.5 * dt);
    drift(p, 0, 1, dt);
    kick(p, 0, 1, 0.5 * dt);
  }
  const double t = steps * dt, eps = std::numeric_limits<double>::epsilon();
  const double omega = tau * t / p.inertia[0], angle = 0.5 * tau * t * t / p.inertia[0];
  EXPECT_NEAR(p.angular_velocity[0], omega, 2 * steps * eps * omega);
  EXPECT_NEAR(p.angle[0], angle, steps * eps * angle);
  EXPECT_EQ(p.position[0], w.particles().position[0]);  // no force, no motion
}

// An oblique collision of two spinning 15-gons (no gravity), stepped to the
// same time (0.6 ms: the approach, a contact of about 0.2 ms, the flight
// apart) with dt = 2e-6 s, dt / 2, dt / 4 and dt / 8. The differences of the
// final states fall by about 4 per halving for the elastic force alone: the
// scheme is second order for forces of the positions, across the contact's
// start and end too. The velocity-dependent terms (the normal damping, the
// tangential spring's increments) are evaluated with the half-step
// velocities at the new positions, an error of order dt in those forces, so
// with them the scheme is first order: the differences fall by about 2.
struct OrderCase {
  const char* name;
  ContactLaw law;
  double low, high;  // bounds of each ratio of successive differences
};

void PrintTo(const OrderCase& c, std::ostream* os) { *os << c.name; }

ContactLaw law_with(double gamma_n, double ratio, double mu) {
  ContactLaw law = testing::elastic_only();
  law.normal_damping = gamma_n;
  law.tangential_stiffness_ratio = ratio;
  law.mu = mu;
  return law;
}

class Convergence : public ::testing::TestWithParam<OrderCase> {
 protected:
  // Positions (m) and angles times the radius (m) of both particles at the end.
  static std::vector<double> state_at_end(const ContactLaw& law, double dt) {
    WorldSettings s;
    s.threads = 1;
    s.dt = dt;
    s.gravity = Vec2::Zero();
    s.law = law;
    World w(s);
    const double r = 0.5e-3;
    w.add_particle(ngon_at(15, r, Vec2(0.0, 0.0), 0.1), 5000.0, Vec2(0.05, 0.01), 20.0);
    w.add_particle(ngon_at(15, r, Vec2(1.0e-3, 0.2e-3), 0.3), 5000.0, Vec2(-0.05, 0.0), -15.0);
    const long steps = std::lround(6e-4 / dt);
    bool touched = false;
    for (long k = 0; k < steps; ++k) {
      w.step();
      touched |= w.contacts().size() > 0;
    }
    EXPECT_TRUE(touched);
    EXPECT_EQ(w.contacts().size(), 0u) << "apart at the end";
    const Particles& p = w.particles();
    return {p.position[0].x(), p.position[0].y(), r * p.angle[0],
            p.position[1].x(), p.position[1].y(), r * p.angle[1]};
  }
  static double distance(const std::vector<double>& a, const std::vector<double>& b) {
    double d = 0.0;
    for (std::size_t k = 0; k < a.size(); ++k) d += (a[k] - b[k]) * (a[k] - b[k]);
    return std::sqrt(d);
  }
};

TEST_P(Convergence, DifferencesFallByTheOrderOfTheSchemePerHalvingOfTheStep) {
  const OrderCase& c = GetParam();
  std::vector<std::vector<double>> state;
  for (int h = 0; h < 4; ++h) state.push_back(state_at_end(c.law, 2e-6 / (1 << h)));
  std::vector<double> e;
  for (int h = 0; h < 3; ++h) e.push_back(distance(state[h], state[h + 1]));
  for (int h = 0; h + 1 < 3; ++h) {
    ASSERT_GT(e[h + 1], 0.0);
    EXPECT_GT(e[h] / e[h + 1], c.low) << "e = " << e[h] << ", " << e[h + 1] << " m";
    EXPECT_LT(e[h] / e[h + 1], c.high) << "e = " << e[h] << ", " << e[h + 1] << " m";
  }
}

INSTANTIATE_TEST_SUITE_P(
    Laws, Convergence,
    ::testing::Values(OrderCase{"elastic_second_order", law_with(0.0, 0.0, 0.0), 3.0, 5.5},
                      OrderCase{"normal_damping_first_order", law_with(1.0, 0.0, 0.0), 1.6, 2.6},
                      OrderCase{"tangential_spring_first_order", law_with(0.0, 0.5, 0.6), 1.6, 2.6}),
    [](const ::testing::TestParamInfo<OrderCase>& i) { return std::string(i.param.name); });

}  // namespace
}  // namespace polygran
