// Many-particle laws: a pile at rest stays at rest, the result does not
// depend on the number of threads or on the broad phase's skin, and blow-ups
// are reported.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "../../support/test_scenes.h"
#include "core/state_hash.h"
#include "core/world.h"
#include "geometry/overlap.h"
#include "scenes/filling.h"

namespace polygran {
namespace {

using testing::box;

// A box 12 diameters wide with `rows` rows of 15-gons above its floor.
World small_pile(int rows, int threads, double k_coh = 0.0, std::uint64_t seed = 7) {
  WorldSettings s;
  s.threads = threads;
  s.min_particles_per_thread = 1;  // really use every thread, even for a small pile
  s.law.k_coh = k_coh;
  World w(s);
  const double width = 12e-3;
  w.add_wall("floor", box(-1e-3, -1e-3, width + 1e-3, 0.0));
  w.add_wall("left", box(-1e-3, 0.0, 0.0, 20e-3));
  w.add_wall("right", box(width, 0.0, width + 1e-3, 20e-3));
  ParticleSpec spec;
  spec.polydispersity = 0.25;
  SceneRng rng(seed);
  fill_rows(w, spec, FillRegion{0.0, width, 0.0, rows, 2}, rng);
  return w;
}

TEST(Pile, AtRestUnderGravityStaysAtRest) {
  // One thread: 300,000 steps of 30 grains, which two threads only slow down
  // (every step meets at their barriers; the result is the same bits,
  // Determinism below).
  World w = small_pile(3, 1);
  // Settle: 0.4 s of falling and damping out (after 0.2 s a pile may still
  // relax by a few 1e-3 diameters; its creep then decays by ~10x per 0.2 s).
  for (int k = 0; k < 200000; ++k) w.step();
  const std::vector<Vec2> settled = w.particles().position;
  // 1e5 more steps (0.2 s). A pile at rest may only creep by the elastic
  // readjustment of its springs: bound the drift by 1e-3 of a diameter.
  // Its kinetic energy, sampled every 1,000 steps, stays far below m g x for
  // a nanometre per particle: the residual elastic vibration, no gain.
  const double m = w.particles().mass[0];
  const double energy_bound = w.particles().size() * m * 9.81 * 1e-9;
  double largest_energy = 0.0;
  for (int k = 0; k < 100000; ++k) {
    w.step();
    if (k % 1000 == 0) largest_energy = std::max(largest_energy, w.kinetic_energy());
  }
  double drift = 0.0;
  for (int p = 0; p < w.particles().size(); ++p)
    drift = std::max(drift, (w.particles().position[p] - settled[p]).norm());
  EXPECT_LT(drift, 1e-6) << "max drift in m over 1e5 steps";
  EXPECT_LT(largest_energy, energy_bound) << "J";
}

// A World holds at most max_particles; a filling that would exceed it adds
// none (it counts first), and the message names the limit.
TEST(ParticleLimit, IsRefusedBeforeAnyParticleBeyondItIsAdded) {
  WorldSettings s;
  s.max_particles = 40;
  World w(s);
  ParticleSpec spec;
  SceneRng rng(1);
  fill_rows(w, spec, FillRegion{0.0, 5.3e-3, 0.0, 3, 2}, rng);  // 5 per row
  ASSERT_EQ(w.particles().size(), 15);
  try {
    fill_rows(w, spec, FillRegion{0.0, 5.3e-3, 0.01, 6, 2}, rng);  // 30 more: 45
    FAIL() << "expected std::length_error";
  } catch (const std::length_error& e) {
    EXPECT_NE(std::string(e.what()).find("would add 30 particles to the 15 there, 45 in all, more than max_particles = 40"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(w.particles().size(), 15);
  for (int k = 15; k < 40; ++k) w.add_particle(testing::ngon_at(15, 0.5e-3, Vec2(0.0, 0.1 + 2e-3 * k)), 5000.0, Vec2::Zero());
  EXPECT_THROW(w.add_particle(testing::ngon_at(15, 0.5e-3, Vec2(0.0, 0.5)), 5000.0, Vec2::Zero()), std::length_error);
  EXPECT_EQ(w.particles().size(), 40);
}

// The hash the determinism tests compare sees every dynamic field: a
// difference in the last bits of a centre, a velocity or an angular velocity
// (and, a step later, in the angle and the forces) changes it.
struct HashedChange {
  const char* name;
  Vec2 shift, velocity;  // m, m/s
  double angular_velocity;  // rad/s
};

void PrintTo(const HashedChange& c, std::ostream* os) { *os << c.name; }

class StateHashSees : public ::testing::TestWithParam<HashedChange> {};

TEST_P(StateHashSees, ADifferenceInTheLastBits) {
  const HashedChange& c = GetParam();
  auto world = [](const Vec2& shift, const Vec2& v, double omega) {
    World w;
    w.add_wall("floor", box(-0.01, -1e-3, 0.01, 0.0));
    w.add_particle(testing::ngon_at(15, 0.5e-3, Vec2(0.0, 0.49e-3) + shift), 5000.0, Vec2(0.01, 0.0) + v,
                   1.0 + omega);
    return w;
  };
  World a = world(Vec2::Zero(), Vec2::Zero(), 0.0), b = world(c.shift, c.velocity, c.angular_velocity),
        same = world(Vec2::Zero(), Vec2::Zero(), 0.0);
  EXPECT_EQ(state_hash(a), state_hash(same));
  EXPECT_NE(state_hash(a), state_hash(b)) << "before any step";
  a.step();
  b.step();
  same.step();
  EXPECT_EQ(state_hash(a), state_hash(same));
  EXPECT_NE(state_hash(a), state_hash(b)) << "after a step";
}

INSTANTIATE_TEST_SUITE_P(Fields, StateHashSees,
                         ::testing::Values(HashedChange{"Centre", Vec2(1e-18, 0.0), Vec2::Zero(), 0.0},
                                           HashedChange{"Velocity", Vec2::Zero(), Vec2(0.0, 1e-17), 0.0},
                                           HashedChange{"AngularVelocity", Vec2::Zero(), Vec2::Zero(), 1e-15}),
                         [](const ::testing::TestParamInfo<HashedChange>& i) { return std::string(i.param.name); });

TEST(Determinism, StateHashIsTheSameForOneAndTwoThreadsAndAcrossRuns) {
  auto run = [](int threads) {
    World w = small_pile(4, threads, 1e5);
    for (int k = 0; k < 3000; ++k) w.step();
    EXPECT_GT(w.contacts().size() + w.wall_contacts().size(), 0);
    return state_hash(w);
  };
  const std::uint64_t one = run(1);
  EXPECT_EQ(one, run(2));
  EXPECT_EQ(one, run(1));
  EXPECT_EQ(one, run(3));  // an uneven split of the particles
}

// OpenMP may give a step's parallel regions fewer threads than the World
// asks for: here a step inside another parallel region (nesting off) gets a
// team of one for its four shares. Every share is still done, the same way.
TEST(Determinism, StateHashIsTheSameWhenOpenMPGivesFewerThreadsThanAskedFor) {
  auto run = [](int threads, bool nested) {
    World w = small_pile(4, threads, 1e5);
    const int levels = omp_get_max_active_levels();
    omp_set_max_active_levels(1);
    int team = 0;
#pragma omp parallel num_threads(2)
#pragma omp single
    {
      if (nested)
        for (int k = 0; k < 3000; ++k) w.step();
#pragma omp parallel num_threads(4)
#pragma omp single
      team = omp_get_num_threads();
    }
    omp_set_max_active_levels(levels);
    if (!nested)
      for (int k = 0; k < 3000; ++k) w.step();
    EXPECT_EQ(team, 1) << "the nested region was expected to get one thread";
    EXPECT_GT(w.contacts().size() + w.wall_contacts().size(), 0);
    return state_hash(w);
  };
  const std::uint64_t free_team = run(4, false);
  EXPECT_EQ(run(4, true), free_team);
  EXPECT_EQ(run(1, false), free_team);
}

// The neighbour list's skin sets how often the list is built and nothing
// else: the same pairs reach the contact routine in the same order, so a pile
// falling, landing and settling ends in the same state, bit for bit, with a
// list built on every step (skin 0), with the default skin and with a skin of
// a whole radius, on one thread and on two.
class NeighbourSkin : public ::testing::TestWithParam<int> {};

TEST_P(NeighbourSkin, LeavesTheTrajectoryUnchanged) {
  const int threads = GetParam();
  auto run = [&](double skin, std::int64_t& builds) {
    World w = small_pile(4, threads, 1e5);
    w.settings().neighbour_skin = skin;
    for (int k = 0; k < 6000; ++k) w.step();  // the rows land from step 2000 on
    EXPECT_GT(w.contacts().size() + w.wall_contacts().size(), 0);
    builds = w.neighbour_list().builds();
    return state_hash(w);
  };
  std::int64_t every = 0, some = 0, few = 0;
  const std::uint64_t none = run(0.0, every);
  EXPECT_EQ(run(0.2, some), none);
  EXPECT_EQ(run(1.0, few), none);
  EXPECT_EQ(every, 6001) << "a skin of 0 builds the list for every force evaluation";
  EXPECT_LT(some, every / 4);
  EXPECT_LT(few, some);
  EXPECT_GE(few, 2);
}

INSTANTIATE_TEST_SUITE_P(Threads, NeighbourSkin, ::testing::Values(1, 2),
                         [](const ::testing::TestParamInfo<int>& p) {
                           return std::to_string(p.param) + "_threads";
                         });

// Each tangential spring is the integral of v_t dt since its contact began:
// evaluating a configuration again, with no time passing (the draining
// crater does when it switches its stopper off), must leave every spring
// that is not at the Coulomb limit as it was, put every other one on the
// limit, and give the same state when done twice. (Not the same trajectory
// as no re-evaluation: a step evaluates at the half-step velocities, a
// re-evaluation after it at the full-step ones, which changes the damping.)
class TangentialSprings : public ::testing::TestWithParam<int> {};

TEST_P(TangentialSprings, AreNotLoadedWhenAStateIsEvaluatedAgain) {
  World w = small_pile(3, GetParam(), 2e4);
  for (int k = 0; k < 8000; ++k) w.step();  // the rows land (from step 2000 on) and load their springs
  const std::vector<Contact> earlier = w.contacts().items;
  w.step();
  const std::vector<Contact> pairs = w.contacts().items, on_walls = w.wall_contacts().items;
  int moving = 0;  // springs the last step loaded: a spurious load would show
  for (std::size_t k = 0; k < std::min(earlier.size(), pairs.size()); ++k)
    moving += pairs[k].i == earlier[k].i && pairs[k].j == earlier[k].j &&
              pairs[k].spring != earlier[k].spring;
  ASSERT_GT(moving, 10) << "the test needs springs that a step loads";

  w.compute_forces();
  int kept = 0;
  for (const auto& [now, old] :
       {std::pair{&w.contacts(), &pairs}, std::pair{&w.wall_contacts(), &on_walls}}) {
    ASSERT_EQ(now->items.size(), old->size()) << "the same positions have the same contacts";
    for (std::size_t k = 0; k < old->size(); ++k) {
      const Contact& c = now->items[k];
      const ContactDetail& d = now->details[k];
      ASSERT_EQ(c.i, (*old)[k].i);
      ASSERT_EQ(c.j, (*old)[k].j);
      if (d.sliding) {
        EXPECT_EQ(std::abs(c.spring), w.settings().law.mu * d.normal_force) << "contact " << k;
      } else {
        EXPECT_EQ(c.spring, (*old)[k].spring) << "contact " << k << " (" << c.i << ", " << c.j << ")";
        ++kept;
      }
      EXPECT_EQ(c.start_time, (*old)[k].start_time);
    }
  }
  EXPECT_GT(kept, 10);
  const std::uint64_t once = state_hash(w);
  w.compute_forces();
  EXPECT_EQ(state_hash(w), once) << "a second evaluation of the same state changed it";
}

INSTANTIATE_TEST_SUITE_P(Threads, TangentialSprings, ::testing::Values(1, 2),
                         [](const ::testing::TestParamInfo<int>& p) {
                           return std::to_string(p.param) + "_threads";
                         });

// A run records the contacts' details (geometry, force split) only on the
// steps it writes; the steps in between must evolve exactly as if they had
// recorded them too, and the details of a recording step must be the same.
class ContactDetails : public ::testing::TestWithParam<int> {};

TEST_P(ContactDetails, RecordedOnSomeStepsLeaveTheDynamicsUnchanged) {
  const int threads = GetParam();
  World every = small_pile(4, threads, 1e5);
  World some = small_pile(4, threads, 1e5);
  int compared = 0;
  for (int k = 0; k < 6000; ++k) {  // the rows land from step 2000 on
    const bool record = k % 7 == 3;
    some.record_contact_details(record);
    every.step();
    some.step();
    ASSERT_EQ(state_hash(every), state_hash(some)) << "step " << k;
    for (const auto& [a, b] : {std::pair(&every.contacts(), &some.contacts()),
                               std::pair(&every.wall_contacts(), &some.wall_contacts())}) {
      ASSERT_TRUE(a->has_details());
      if (!record) {
        EXPECT_TRUE(b->details.empty()) << "step " << k;
        continue;
      }
      ASSERT_EQ(b->details.size(), a->details.size()) << "step " << k;
      for (std::size_t c = 0; c < b->details.size(); ++c) {
        // The positions are those the step evaluated: its geometry, recomputed, is the same.
        const Contact& ct = b->items[c];
        const ContactDetail& d = b->details[c];
        const Particles& p = some.particles();
        const Overlap g = overlap(p.view(ct.i), b == &some.contacts() ? p.view(ct.j)
                                                                      : some.walls()[ct.j].view());
        EXPECT_EQ(d.overlap_area, g.overlap_area);
        EXPECT_EQ(d.contact_length, g.contact_length);
        EXPECT_EQ(d.normal, g.normal);
        const Vec2 force = (d.normal_force - d.cohesive_force) * d.normal +
                           d.tangential_force * perp(d.normal);
        EXPECT_NEAR((force - ct.force_on_j).norm(), 0.0, 1e-12 * ct.force_on_j.norm());
      }
      for (std::size_t c = 0; c < a->details.size(); ++c, ++compared) {
        EXPECT_EQ(b->details[c].overlap_area, a->details[c].overlap_area);
        EXPECT_EQ(b->details[c].contact_length, a->details[c].contact_length);
        EXPECT_EQ(b->details[c].normal, a->details[c].normal);
        EXPECT_EQ(b->details[c].s1, a->details[c].s1);
        EXPECT_EQ(b->details[c].s2, a->details[c].s2);
        EXPECT_EQ(b->details[c].normal_force, a->details[c].normal_force);
        EXPECT_EQ(b->details[c].cohesive_force, a->details[c].cohesive_force);
        EXPECT_EQ(b->details[c].tangential_force, a->details[c].tangential_force);
        EXPECT_EQ(b->details[c].sliding, a->details[c].sliding);
      }
    }
  }
  EXPECT_GT(compared, 1000);  // the pile had contacts to compare
  // A reader that needs the details of a step that did not record them is told so.
  ASSERT_GT(some.contacts().size(), 0);
  try {
    some.contacts().required_details("the test's reader");
    ADD_FAILURE() << "details of an unrecorded step were handed out";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("the test's reader"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("record_contact_details(true)"), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(Threads, ContactDetails, ::testing::Values(1, 2),
                         [](const ::testing::TestParamInfo<int>& info) {
                           return std::to_string(info.param) + "_threads";
                         });

TEST(BlowUp, TooLargeATimeStepStopsWithAMessageNamingStepParticleAndCause) {
  World w = small_pile(2, 0);
  w.settings().dt = 2e-4;  // a hundred times the paper's step
  try {
    for (int k = 0; k < 100000; ++k) w.step();
    FAIL() << "the run should have blown up";
  } catch (const SimulationError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("step "), std::string::npos) << m;
    EXPECT_NE(m.find("particle "), std::string::npos) << m;
    EXPECT_NE(m.find("time step"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace polygran
