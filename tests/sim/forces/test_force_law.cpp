// The force law of one contact: each term against its formula, and the
// balance laws of an isolated pair.
#include <gtest/gtest.h>

#include <array>
#include <random>

#include "../../support/test_scenes.h"
#include "core/world.h"
#include "forces/contact_force.h"
#include "geometry/overlap.h"

namespace polygran {
namespace {

using testing::ngon_at;

struct PairCase {
  int n_i, n_j;
  double k_coh;
  std::uint64_t seed;
  bool damping_couple = false;
};

class IsolatedPair : public ::testing::TestWithParam<PairCase> {
 protected:
  // Two overlapping polygons with random velocities and spins, added in the
  // order (a, b) or (b, a).
  World make(bool swapped) const {
    const PairCase& c = GetParam();
    std::mt19937_64 rng(c.seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const double r = 0.5e-3;
    const Vec2 xa(0.0, 0.0);
    const double angle = M_PI * u(rng);
    const double ra = r * (1.0 + 0.2 * u(rng)), rb = r * (1.0 + 0.2 * u(rng));
    const auto a = ngon_at(c.n_i, ra, xa, M_PI * u(rng));
    auto b = ngon_at(c.n_j, rb, Vec2::Zero(), M_PI * u(rng));
    // Along d, move b to the sum of the two support distances less a
    // penetration, deepened until the outlines cross (the supporting corners
    // may be offset sideways).
    const Vec2 d(std::cos(angle), std::sin(angle));
    double reach_a = -INFINITY, reach_b = -INFINITY;
    for (const Vec2& x : a) reach_a = std::max(reach_a, x.dot(d));
    for (const Vec2& x : b) reach_b = std::max(reach_b, -x.dot(d));
    const std::vector<Vec2> b0 = b;
    for (double depth = r * 5e-3 * (1.5 + u(rng));; depth *= 1.5) {
      const Vec2 xb = xa + (reach_a + reach_b - depth) * d;
      for (std::size_t k = 0; k < b.size(); ++k) b[k] = b0[k] + xb;
      World probe;
      probe.add_particle(a, 5000.0, Vec2::Zero());
      probe.add_particle(b, 5000.0, Vec2::Zero());
      probe.compute_forces();
      if (probe.contacts().size() == 1) break;
    }
    const Vec2 va(0.01 * u(rng), 0.01 * u(rng)), vb(0.01 * u(rng), 0.01 * u(rng));
    const double wa = 5.0 * u(rng), wb = 5.0 * u(rng);
    WorldSettings s;
    s.gravity = Vec2::Zero();
    s.law.k_coh = c.k_coh;
    s.law.damping_couple = c.damping_couple;
    World w(s);
    if (!swapped) {
      w.add_particle(a, 5000.0, va, wa);
      w.add_particle(b, 5000.0, vb, wb);
    } else {
      w.add_particle(b, 5000.0, vb, wb);
      w.add_particle(a, 5000.0, va, wa);
    }
    // A few steps load the tangential spring, so friction is part of the balance.
    for (int k = 0; k < 5; ++k) w.step();
    return w;
  }
};

TEST_P(IsolatedPair, ForcesAndTorquesBalance) {
  World w = make(false);
  ASSERT_EQ(w.contacts().size(), 1);
  const Particles& p = w.particles();
  const Vec2 total = p.force[0] + p.force[1];
  const double scale = p.force[0].norm();
  ASSERT_GT(scale, 0.0);
  EXPECT_LT(total.norm(), 1e-12 * scale);
  // Angular momentum about the origin: torque plus x cross F for each body.
  const double l_total = p.torque[0] + cross(p.position[0], p.force[0]) + p.torque[1] +
                         cross(p.position[1], p.force[1]);
  EXPECT_LT(std::abs(l_total), 1e-12 * scale * 1e-3);
}

TEST_P(IsolatedPair, ForcesDoNotDependOnTheOrderOfThePair) {
  World ab = make(false), ba = make(true);
  ASSERT_EQ(ab.contacts().size(), 1);
  const Particles& p = ab.particles();
  const Particles& q = ba.particles();
  const double scale = p.force[0].norm();
  EXPECT_LT((p.force[0] - q.force[1]).norm(), 1e-9 * scale);
  EXPECT_LT((p.force[1] - q.force[0]).norm(), 1e-9 * scale);
  EXPECT_NEAR(p.torque[0], q.torque[1], 1e-9 * scale * 1e-3);
  EXPECT_NEAR(p.torque[1], q.torque[0], 1e-9 * scale * 1e-3);
}

INSTANTIATE_TEST_SUITE_P(
    Pairs, IsolatedPair,
    ::testing::Values(PairCase{15, 15, 0.0, 1}, PairCase{15, 15, 1e5, 2}, PairCase{15, 63, 3.5e5, 3},
                      PairCase{63, 63, 0.0, 4}, PairCase{4, 15, 1e5, 5}, PairCase{3, 63, 0.0, 6},
                      PairCase{63, 15, 2e5, 7}, PairCase{15, 15, 3.5e5, 8},
                      PairCase{15, 15, 1e5, 9, true}, PairCase{15, 63, 0.0, 10, true},
                      PairCase{4, 15, 2e5, 11, true}));

// A static overlap of two squares face to face: every term has a closed form.
struct FaceContact {
  double side = 1e-3, depth = 1e-6;
  Overlap geometry() const {
    // Square i = [0, s]^2, square j shifted by s - depth along x.
    Overlap g;
    g.status = OverlapStatus::overlapping;
    g.overlap_area = side * depth;
    g.contact_length = side;
    g.normal = Vec2(1.0, 0.0);
    g.contact_point = Vec2(side - 0.5 * depth, 0.5 * side);
    g.overlap_centroid = g.contact_point;
    return g;
  }
  BodyMotion body(double x, const Vec2& v) const {
    BodyMotion b;
    b.centre = Vec2(x, 0.5 * side);
    b.velocity = v;
    b.mass = 5000.0 * side * side;
    return b;
  }
};

// The geometry of the pair (i, j) as the pair (j, i) sees it: the normal
// turned, the contact line run the other way.
Overlap turned(const Overlap& g) {
  Overlap h = g;
  h.normal = -g.normal;
  std::swap(h.s1, h.s2);
  return h;
}

// The law evaluated for the pair (i, j) and, with the normal turned, for
// (j, i); both results expressed as the forces on j. The normal terms must
// not depend on the order. Tolerances: a few roundings of forces of ~10 N.
std::array<ContactForces, 2> both_orders(const Overlap& g, const BodyMotion& i, const BodyMotion& j,
                                         const ContactLaw& law) {
  const ContactForces ij = contact_forces(g, i, j, 0.0, 2e-6, law);
  ContactForces ji = contact_forces(turned(g), j, i, 0.0, 2e-6, law);
  ji.force_on_j = -ji.force_on_j;
  ji.couple_on_j = -ji.couple_on_j;
  return {ij, ji};
}

constexpr double kRounding = 1e-14;  // relative

TEST(ForceLaw, ElasticForceIsYoungsModulusTimesAreaOverCharacteristicLength) {
  FaceContact c;
  ContactLaw law = testing::elastic_only();
  const double r = 0.5 * c.side - 0.5 * c.depth;  // centre to force point, both sides
  const double l_c = 4.0 * r * r / (2.0 * r);
  const double expected = law.youngs_modulus * c.side * c.depth / l_c;
  for (const ContactForces& f : both_orders(c.geometry(), c.body(0.5 * c.side, Vec2::Zero()),
                                            c.body(1.5 * c.side - c.depth, Vec2::Zero()), law)) {
    EXPECT_NEAR(f.normal_force, expected, kRounding * expected);
    EXPECT_NEAR(f.force_on_j.x(), expected, kRounding * expected);
    EXPECT_EQ(f.force_on_j.y(), 0.0);
  }
}

// Each body's arm (centre of mass to force point) adds to the stiffness as
// 1 / arm: 1 / l_c = (1 / r_i + 1 / r_j) / 4. The elastic force of arms
// r_i != r_j is then the mean of the forces of the equal pairs (r_i, r_i) and
// (r_j, r_j), in either order. (l_c = r_i + r_j agrees with it for equal
// arms, the only ones the face contact above has, and fails here.)
class UnequalArms : public ::testing::TestWithParam<double> {};
TEST_P(UnequalArms, ElasticForceIsTheMeanOfTheEqualArmPairs) {
  FaceContact c;
  const ContactLaw law = testing::elastic_only();
  const Overlap g = c.geometry();
  const double r_i = 0.5 * c.side, r_j = GetParam() * r_i;
  // Both centres on the normal through the force point, at their arms.
  auto normal_force = [&](double arm_i, double arm_j) {
    const BodyMotion i = c.body(g.contact_point.x() - arm_i, Vec2::Zero());
    const BodyMotion j = c.body(g.contact_point.x() + arm_j, Vec2::Zero());
    const auto f = both_orders(g, i, j, law);
    EXPECT_NEAR(f[0].normal_force, f[1].normal_force, kRounding * f[0].normal_force);
    return f[0].normal_force;
  };
  const double mean = 0.5 * (normal_force(r_i, r_i) + normal_force(r_j, r_j));
  EXPECT_NEAR(normal_force(r_i, r_j), mean, kRounding * mean);
  EXPECT_NEAR(normal_force(r_j, r_i), mean, kRounding * mean);
}
INSTANTIATE_TEST_SUITE_P(ForceLaw, UnequalArms, ::testing::Values(1.5, 3.0, 10.0));

TEST(ForceLaw, CohesionIsKcohTimesContactLengthAndAttracts) {
  FaceContact c;
  ContactLaw law = testing::elastic_only();
  const auto i = c.body(0.5 * c.side, Vec2::Zero());
  const auto j = c.body(1.5 * c.side - c.depth, Vec2::Zero());
  const auto dry = both_orders(c.geometry(), i, j, law);
  law.k_coh = 2e5;
  const auto wet = both_orders(c.geometry(), i, j, law);
  const double expected = 2e5 * c.side;  // 200 N
  for (int order = 0; order < 2; ++order) {
    EXPECT_DOUBLE_EQ(wet[order].cohesive_force, expected) << "order " << order;
    EXPECT_NEAR(dry[order].force_on_j.x() - wet[order].force_on_j.x(), expected, kRounding * expected)
        << "order " << order;
  }
}

TEST(ForceLaw, DampingNeverPullsHarderThanCohesion) {
  FaceContact c;
  ContactLaw law;
  law.normal_damping = 50.0;  // strong enough to exceed the elastic force
  law.k_coh = 1e5;
  // j moves away fast: the damping term is attractive.
  for (const ContactForces& f : both_orders(c.geometry(), c.body(0.5 * c.side, Vec2::Zero()),
                                            c.body(1.5 * c.side - c.depth, Vec2(1.0, 0.0)), law)) {
    EXPECT_EQ(f.normal_force, 0.0);  // clipped: the damping may cancel the repulsion, never pull
    EXPECT_NEAR(f.force_on_j.x(), -f.cohesive_force, kRounding * f.cohesive_force);  // the bound is reached
  }
}

TEST(ForceLaw, DampingOpposesTheRateOfChangeOfTheOverlap) {
  FaceContact c;
  ContactLaw law = testing::elastic_only();
  law.normal_damping = 1.0;
  const auto i = c.body(0.5 * c.side, Vec2::Zero());
  const auto at_rest = both_orders(c.geometry(), i, c.body(1.5 * c.side - c.depth, Vec2::Zero()), law);
  const auto closing = both_orders(c.geometry(), i, c.body(1.5 * c.side - c.depth, Vec2(-1e-3, 0.0)), law);
  // dA/dt = l * approach speed; F = gamma sqrt(Y m_red) dA/dt / l_c.
  const double m_red = 0.5 * 5000.0 * c.side * c.side;
  const double r = 0.5 * c.side - 0.5 * c.depth;
  const double expected = std::sqrt(law.youngs_modulus * m_red) * c.side * 1e-3 / (2.0 * r);
  for (int order = 0; order < 2; ++order)
    // (A difference of two forces some 60 times larger than itself.)
    EXPECT_NEAR(closing[order].normal_force - at_rest[order].normal_force, expected, 100 * kRounding * expected)
        << "order " << order;
}

// Both orders of the pair: seen from j, the tangent perp(-n) is turned and
// so is the relative velocity of i, so the spring (the load along the
// tangent, as the force on the second body) is the same number.
TEST(ForceLaw, TangentialSpringIsLoadedIncrementallyAndCappedByCoulomb) {
  FaceContact c;
  ContactLaw law = testing::elastic_only();
  law.tangential_stiffness_ratio = 0.5;
  law.mu = 0.6;
  const auto i = c.body(0.5 * c.side, Vec2::Zero());
  const Vec2 slip(0.0, 1e-4);  // j moves along +tangent (perp of +x is +y)
  const auto j = c.body(1.5 * c.side - c.depth, slip);
  const double dt = 2e-6;
  const double r = 0.5 * c.side - 0.5 * c.depth;
  const double k_t = 0.5 * law.youngs_modulus * c.side / (2.0 * r);
  for (int order = 0; order < 2; ++order) {
    const Overlap g = order == 0 ? c.geometry() : turned(c.geometry());
    const BodyMotion& first_body = order == 0 ? i : j;
    const BodyMotion& second_body = order == 0 ? j : i;
    double spring = 0.0;
    const auto first = contact_forces(g, first_body, second_body, spring, dt, law);
    EXPECT_NEAR(first.spring, -k_t * 1e-4 * dt, 1e-18) << "order " << order;
    EXPECT_FALSE(first.sliding) << "order " << order;
    // Keep loading until the Coulomb limit is reached; it is never exceeded.
    bool slid = false;
    for (int step = 0; step < 200000 && !slid; ++step) {
      const auto f = contact_forces(g, first_body, second_body, spring, dt, law);
      EXPECT_LE(std::abs(f.tangential_force), law.mu * f.normal_force * (1 + 1e-15));
      spring = f.spring;
      slid = f.sliding;
    }
    ASSERT_TRUE(slid) << "order " << order;
    EXPECT_NEAR(spring, -law.mu * first.normal_force, 1e-12) << "order " << order;
  }
}

// Cohesion does not lower the Coulomb limit: it is mu times the repulsive
// part of the normal force. Here the cohesion (20 N) pulls harder than the
// elastic repulsion (~10 N) pushes, so the net normal force attracts, and a
// fast slip still meets a friction of mu times the repulsion. Both orders.
TEST(ForceLaw, CoulombLimitIsMuTimesTheRepulsionEvenWhereCohesionPullsHarder) {
  FaceContact c;
  ContactLaw law = testing::elastic_only();
  law.k_coh = 2e4;
  law.mu = 0.6;
  law.tangential_stiffness_ratio = 0.5;
  const auto i = c.body(0.5 * c.side, Vec2::Zero());
  const auto j = c.body(1.5 * c.side - c.depth, Vec2(0.0, 1.0));  // 1 m/s along the tangent
  for (const ContactForces& f : both_orders(c.geometry(), i, j, law)) {
    ASSERT_GT(f.cohesive_force, f.normal_force);
    EXPECT_LT(f.force_on_j.x(), 0.0);  // the net normal force on j pulls it towards i
    EXPECT_TRUE(f.sliding);
    EXPECT_NEAR(std::abs(f.tangential_force), law.mu * f.normal_force, kRounding * f.normal_force);
    EXPECT_NEAR(f.force_on_j.y(), -law.mu * f.normal_force, kRounding * f.normal_force);
  }
}

// The Cundall-Strack step on its own: k_t = 1000 N/m and gamma_t sqrt(m_red
// k_t) = 1 N s/m, so that the load is 1000 v_t dt and the viscous part -v_t.
// Below the Coulomb limit the spring keeps the load, not the viscous part; at
// the limit force and spring are the limit, with the sign of the sum; a
// re-evaluation (dt = 0) loads nothing and only caps. Each case also runs
// mirrored (spring, v_t -> -spring, -v_t), which must mirror the result.
struct TangentialCase {
  const char* name;
  double spring, v_t, dt, limit;
  double force, spring_after;
  bool sliding;
};

void PrintTo(const TangentialCase& c, std::ostream* os) { *os << c.name; }

class TangentialStep : public ::testing::TestWithParam<TangentialCase> {};

TEST_P(TangentialStep, LoadsTheSpringByKtVtDtAndCapsItAtTheCoulombLimit) {
  const TangentialCase& c = GetParam();
  for (const double sign : {1.0, -1.0}) {
    const TangentialForce f = tangential_force(sign * c.spring, 1000.0, 1.0, 1e-3, sign * c.v_t, c.dt, c.limit);
    EXPECT_NEAR(f.force, sign * c.force, 1e-15) << "sign " << sign;
    EXPECT_NEAR(f.spring, sign * c.spring_after, 1e-15) << "sign " << sign;
    EXPECT_EQ(f.sliding, c.sliding) << "sign " << sign;
    EXPECT_LE(std::abs(f.force), c.limit);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, TangentialStep,
    ::testing::Values(TangentialCase{"stuck", 0.1, 0.01, 1e-3, 1.0, 0.08, 0.09, false},
                      TangentialCase{"stuck_against_the_spring", 0.1, -0.01, 1e-3, 1.0, 0.12, 0.11, false},
                      TangentialCase{"sliding", 0.5, -0.2, 1e-3, 0.6, 0.6, 0.6, true},
                      TangentialCase{"sliding_back_through_zero", 0.1, 0.5, 1e-3, 0.3, -0.3, -0.3, true},
                      // The viscous part outweighs the spring: the contact slides the viscous way.
                      TangentialCase{"viscous_outweighs_the_spring", 0.1, 0.8, 1e-6, 0.6, -0.6, -0.6, true},
                      TangentialCase{"re_evaluation_keeps_the_spring", 0.3, 0.0, 0.0, 0.6, 0.3, 0.3, false},
                      TangentialCase{"re_evaluation_only_caps", 0.8, 0.0, 0.0, 0.6, 0.6, 0.6, true}),
    [](const ::testing::TestParamInfo<TangentialCase>& i) { return std::string(i.param.name); });

// The damping couple is the moment, about the force point, of the normal
// damping spread along the contact line: c (v_rel(x) . n) per unit length at
// each point x of S1 S2, c = gamma_n sqrt(Y m_red) / l_c, from the rigid-body
// velocities of both bodies. The integrand is quadratic along the line, so
// Simpson's rule on the chord is exact to rounding. Both orders of the pair:
// swapped, j receives what i did.
struct SpinCase {
  const char* name;
  Vec2 v_i, v_j;
  double w_i, w_j;  // rad/s
  bool j_fixed;     // a wall: no mass, no motion
};

class DampingCouple : public ::testing::TestWithParam<SpinCase> {};

TEST_P(DampingCouple, IsTheMomentOfTheDampingSpreadAlongTheContactLine) {
  const SpinCase& k = GetParam();
  FaceContact c;
  Overlap g = c.geometry();
  g.s1 = Vec2(c.side - 0.5 * c.depth, 0.0);  // s2 - s1 = l perp(n), n = +x
  g.s2 = Vec2(c.side - 0.5 * c.depth, c.side);
  ContactLaw law = testing::elastic_only();
  law.normal_damping = 0.7;
  law.damping_couple = true;
  BodyMotion i = c.body(0.5 * c.side, k.v_i), j = c.body(1.5 * c.side - c.depth, k.v_j);
  i.angular_velocity = k.w_i;
  j.angular_velocity = k.w_j;
  if (k.j_fixed) {
    j.mass = 0.0;
    j.velocity = Vec2::Zero();
    j.angular_velocity = 0.0;
  }
  const ContactForces f = contact_forces(g, i, j, 0.0, 2e-6, law);

  const double r_i = (g.contact_point - i.centre).norm();
  const double r_j = k.j_fixed ? r_i : (g.contact_point - j.centre).norm();
  const double l_c = 4.0 * r_i * r_j / (r_i + r_j);
  const double m_red = k.j_fixed ? i.mass : i.mass * j.mass / (i.mass + j.mass);
  const double damping_per_length = law.normal_damping * std::sqrt(law.youngs_modulus * m_red) / l_c;
  auto velocity = [](const BodyMotion& b, const Vec2& x) {
    return Vec2(b.velocity + b.angular_velocity * perp(Vec2(x - b.centre)));
  };
  auto moment_density = [&](double u) {  // u in [0, 1] along S1 S2
    const Vec2 x = g.s1 + u * (g.s2 - g.s1);
    const double v_n = (velocity(j, x) - velocity(i, x)).dot(g.normal);
    const Vec2 force_on_j = -damping_per_length * v_n * g.normal;
    return cross(Vec2(x - g.contact_point), force_on_j);
  };
  const double l = g.contact_length;
  const double moment = l / 6.0 * (moment_density(0.0) + 4.0 * moment_density(0.5) + moment_density(1.0));
  const double scale = damping_per_length * l * l * l / 12.0 * (std::abs(k.w_i) + std::abs(k.w_j));
  ASSERT_GT(std::abs(moment), 0.0);
  EXPECT_NEAR(f.couple_on_j, moment, 1e-12 * scale);
  // It opposes the relative rotation: its power is never positive.
  EXPECT_LE(f.couple_on_j * (j.angular_velocity - i.angular_velocity), 0.0);

  // (j, i): the normal and the line reversed; j's couple is now i's.
  if (!k.j_fixed) {
    const ContactForces swapped = contact_forces(turned(g), j, i, 0.0, 2e-6, law);
    EXPECT_NEAR(swapped.couple_on_j, -f.couple_on_j, 1e-12 * scale);
  }
  // Without it the law is the resultant only.
  law.damping_couple = false;
  EXPECT_EQ(contact_forces(g, i, j, 0.0, 2e-6, law).couple_on_j, 0.0);
}

INSTANTIATE_TEST_SUITE_P(
    Spins, DampingCouple,
    ::testing::Values(SpinCase{"OnlyJTurns", Vec2::Zero(), Vec2::Zero(), 0.0, 3.0, false},
                      SpinCase{"BothTurnAndSlide", Vec2(1e-3, -2e-3), Vec2(-4e-4, 1e-3), -2.0, 5.0, false},
                      SpinCase{"CounterRotating", Vec2::Zero(), Vec2(0.0, 3e-3), 4.0, -4.0, false},
                      SpinCase{"OnAWall", Vec2(2e-4, 1e-3), Vec2::Zero(), 7.0, 0.0, true}),
    [](const ::testing::TestParamInfo<SpinCase>& i) { return std::string(i.param.name); });

// A pressure that never pulls exerts at most N l / 2 about the middle of the
// line: a fast spin reaches that bound and not more, on both sides and in
// both orders of the pair (as the couple on j).
TEST(ForceLaw, DampingCoupleIsBoundedByTheRepulsionTimesHalfTheContactLength) {
  FaceContact c;
  ContactLaw law = testing::elastic_only();
  law.normal_damping = 1.0;
  law.damping_couple = true;
  const BodyMotion i = c.body(0.5 * c.side, Vec2::Zero());
  for (const double w : {-5e4, 5e4}) {
    BodyMotion j = c.body(1.5 * c.side - c.depth, Vec2::Zero());
    j.angular_velocity = w;
    const auto orders = both_orders(c.geometry(), i, j, law);
    for (int order = 0; order < 2; ++order) {
      const ContactForces& f = orders[order];
      ASSERT_GT(f.normal_force, 0.0);
      EXPECT_DOUBLE_EQ(std::abs(f.couple_on_j), 0.5 * f.normal_force * c.side) << w << " order " << order;
      EXPECT_LT(f.couple_on_j * w, 0.0) << w << " order " << order;
    }
  }
}

}  // namespace
}  // namespace polygran
