// The broad phase: linked cells and the neighbour list built on them find
// every pair of overlapping bounding circles (against all pairs), the list
// keeps finding them, in increasing j, until a particle has moved half the
// skin, and cells and list are the same whether one thread or several build
// them. A step tests a particle against the walls that were near it at the
// last build, and a wall added later is among them.
#include <gtest/gtest.h>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "contacts/linked_cells.h"
#include "contacts/neighbour_list.h"
#include "core/state_hash.h"
#include "core/world.h"
#include "geometry/polygon.h"

namespace polygran {
namespace {

// n particles at random in a box w x h (m), bounding radii 0.375-0.625 mm.
void scatter(int n, double w, double h, std::uint64_t seed, std::vector<Vec2>& x,
             std::vector<double>& r) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  x.resize(n);
  r.resize(n);
  for (int k = 0; k < n; ++k) {
    x[k] = Vec2(w * u(rng), h * u(rng));
    r[k] = 0.5e-3 * (0.75 + 0.5 * u(rng));
  }
}

// Calls f() on every thread of a parallel region of `threads` threads;
// returns the size of the team it got.
template <class F>
int in_parallel(int threads, F&& f) {
  int team = 0;
#pragma omp parallel num_threads(threads)
  {
    f();
#pragma omp single
    team = omp_get_num_threads();
  }
  return team;
}

// Every j > i whose bounding circle overlaps i's, in increasing j: all pairs.
std::vector<std::vector<int>> overlapping_pairs(const std::vector<Vec2>& x, const std::vector<double>& r) {
  const int n = static_cast<int>(x.size());
  std::vector<std::vector<int>> out(n);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if ((x[j] - x[i]).squaredNorm() < (r[i] + r[j]) * (r[i] + r[j])) out[i].push_back(j);
  return out;
}

TEST(LinkedCells, FindEveryPairOfOverlappingBoundingCircles) {
  const int n = 2000;
  std::vector<Vec2> x;
  std::vector<double> r;
  scatter(n, 0.05, 0.03, 3, x, r);
  LinkedCells cells;
  cells.build(x, r);
  long found = 0, expected = 0;
  for (int i = 0; i < n; ++i) {
    std::vector<int> near;
    cells.for_each_neighbour(i, [&](int j) { near.push_back(j); });
    found += static_cast<long>(near.size());
    for (int j = i + 1; j < n; ++j) {
      const bool overlap = (x[i] - x[j]).norm() < r[i] + r[j];
      expected += overlap;
      if (overlap) {
        EXPECT_NE(std::find(near.begin(), near.end(), j), near.end()) << i << " " << j;
      }
    }
  }
  EXPECT_EQ(found, expected);
  EXPECT_GT(expected, 100);
}

// Filled by several threads of a parallel region, the cells are those one
// thread builds: every particle's neighbours, in the same order.
class LinkedCellsThreads : public ::testing::TestWithParam<int> {};

TEST_P(LinkedCellsThreads, FillingInParallelGivesTheCellsOfOneThread) {
  const int threads = GetParam();
  const int n = 3001;  // not a multiple of any thread count
  std::vector<Vec2> x;
  std::vector<double> r;
  scatter(n, 0.06, 0.02, 11, x, r);
  auto neighbours = [&](const LinkedCells& cells) {
    std::vector<std::vector<int>> out(n);
    for (int i = 0; i < n; ++i) cells.for_each_neighbour(i, [&](int j) { out[i].push_back(j); });
    return out;
  };
  LinkedCells serial;
  serial.build(x, r);
  LinkedCells shared;
  shared.prepare(x, r);
  ASSERT_EQ(in_parallel(threads, [&] { shared.fill(x, r); }), threads)
      << "the parallel region did not get the threads asked for";
  const auto expected = neighbours(serial), found = neighbours(shared);
  long pairs = 0;
  for (int i = 0; i < n; ++i) {
    ASSERT_EQ(found[i], expected[i]) << "particle " << i << ", " << threads << " threads";
    pairs += static_cast<long>(expected[i].size());
  }
  EXPECT_GT(pairs, 500);
}

INSTANTIATE_TEST_SUITE_P(Threads, LinkedCellsThreads, ::testing::Values(1, 2, 3, 4),
                         [](const ::testing::TestParamInfo<int>& p) {
                           return std::to_string(p.param) + "_threads";
                         });


// Built with a skin and then moved, each particle by up to 0.44 skin in a
// random direction, four times over from the same build: the list still
// gives exactly the overlapping pairs of the moved particles, in increasing
// j, and is not stale; a single particle moved by 0.46 skin makes it stale,
// and so does another particle count.
class NeighbourListSkin : public ::testing::TestWithParam<double> {};

TEST_P(NeighbourListSkin, HoldsEveryOverlappingPairUntilAParticleMovesHalfTheSkin) {
  const double fraction = GetParam();
  std::vector<Vec2> x;
  std::vector<double> r;
  scatter(2000, 0.05, 0.03, 5, x, r);
  NeighbourList list;
  ASSERT_TRUE(list.stale(x));
  list.prepare(x, r, fraction);
  list.build(x, r);
  const double skin = list.skin();
  EXPECT_DOUBLE_EQ(skin, fraction * *std::max_element(r.begin(), r.end()));
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  long pairs = 0;
  for (int round = 0; round < 4; ++round) {
    std::vector<Vec2> moved = x;
    for (Vec2& m : moved) {
      const double a = 2.0 * M_PI * u(rng), d = 0.44 * skin * u(rng);
      m += d * Vec2(std::cos(a), std::sin(a));
    }
    ASSERT_FALSE(list.stale(moved)) << "round " << round;
    const auto expected = overlapping_pairs(moved, r);
    for (int i = 0; i < static_cast<int>(x.size()); ++i) {
      std::vector<int> found;
      list.for_each_neighbour(i, moved, r, [&](int j) { found.push_back(j); });
      ASSERT_EQ(found, expected[i]) << "particle " << i << ", round " << round;
      pairs += static_cast<long>(found.size());
    }
  }
  EXPECT_GT(pairs, 4 * 100);
  EXPECT_EQ(list.builds(), 1);
  std::vector<Vec2> one_far = x;
  one_far[1234] += Vec2(0.0, skin > 0.0 ? 0.46 * skin : 1e-12);  // with no skin, any move
  EXPECT_TRUE(list.stale(one_far));
  std::vector<Vec2> fewer(x.begin(), x.end() - 1);
  EXPECT_TRUE(list.stale(fewer));
  list.invalidate();
  EXPECT_TRUE(list.stale(x));
}

INSTANTIATE_TEST_SUITE_P(Fractions, NeighbourListSkin, ::testing::Values(0.0, 0.1, 0.2, 1.0),
                         [](const ::testing::TestParamInfo<double>& p) {
                           return "skin_" + std::to_string(static_cast<int>(p.param * 100)) + "_percent";
                         });

TEST(NeighbourList, RefusesANegativeSkin) {
  std::vector<Vec2> x;
  std::vector<double> r;
  scatter(10, 0.01, 0.01, 1, x, r);
  NeighbourList list;
  try {
    list.prepare(x, r, -0.1);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("skin fraction -0.1"), std::string::npos) << e.what();
  }
}

// A particle flown far away makes the cells refuse to be sized; the list
// that was built before must then not pass for valid at the old positions.
TEST(NeighbourList, IsStaleAfterAPrepareThatFailed) {
  std::vector<Vec2> x;
  std::vector<double> r;
  scatter(500, 0.02, 0.02, 2, x, r);
  NeighbourList list;
  list.prepare(x, r, 0.2);
  list.build(x, r);
  ASSERT_FALSE(list.stale(x));
  std::vector<Vec2> flown = x;
  flown[7] = Vec2(1e4, 1e4);
  EXPECT_THROW(list.prepare(flown, r, 0.2), std::runtime_error);
  EXPECT_TRUE(list.stale(x));
}

// Built by several threads of a parallel region, the list is the one one
// thread builds: every particle's candidates, in the same order.
class NeighbourListThreads : public ::testing::TestWithParam<int> {};

TEST_P(NeighbourListThreads, BuildingInParallelGivesTheListOfOneThread) {
  const int threads = GetParam();
  std::vector<Vec2> x;
  std::vector<double> r;
  scatter(3001, 0.06, 0.02, 11, x, r);  // not a multiple of any thread count
  NeighbourList serial, shared;
  serial.prepare(x, r, 0.3);
  serial.build(x, r);
  shared.prepare(x, r, 0.3);
  ASSERT_EQ(in_parallel(threads, [&] { shared.build(x, r); }), threads)
      << "the parallel region did not get the threads asked for";
  ASSERT_EQ(shared.candidates(), serial.candidates());
  // Moved by a quarter of the skin, so that the candidates beyond the
  // overlapping pairs are tested too.
  std::vector<Vec2> moved = x;
  for (int k = 0; k < static_cast<int>(x.size()); ++k) moved[k].x() += (k % 2 ? 0.2 : -0.2) * serial.skin();
  long pairs = 0;
  for (int i = 0; i < static_cast<int>(x.size()); ++i) {
    std::vector<int> a, b;
    serial.for_each_neighbour(i, moved, r, [&](int j) { a.push_back(j); });
    shared.for_each_neighbour(i, moved, r, [&](int j) { b.push_back(j); });
    ASSERT_EQ(b, a) << "particle " << i << ", " << threads << " threads";
    pairs += static_cast<long>(a.size());
  }
  EXPECT_GT(pairs, 500);
}

INSTANTIATE_TEST_SUITE_P(Threads, NeighbourListThreads, ::testing::Values(1, 2, 3, 4),
                         [](const ::testing::TestParamInfo<int>& p) {
                           return std::to_string(p.param) + "_threads";
                         });

// A 15-gon (circumradius 0.5 mm) flies at 0.5 m/s, without gravity, at a
// wall 0.2 mm beyond its reach that is added after the first step, i.e.
// after the neighbour list (and with it the walls near each particle) was
// built. It must bounce off the wall, and the trajectory must not depend on
// the skin: with a skin of 0 the list is built for every step; with 10 r_max
// the particle never moves far enough to make it stale, so only the wall's
// own addition brings the new wall into the particle's list.
class NearWalls : public ::testing::TestWithParam<double> {};

TEST_P(NearWalls, AWallAddedAfterTheListWasBuiltStopsTheParticle) {
  auto run = [](double skin, double& final_velocity, double& reach) {
    WorldSettings s;
    s.gravity = Vec2::Zero();
    s.neighbour_skin = skin;
    World w(s);
    const double r = 0.5e-3;
    w.add_particle(regular_polygon(15, r), 5000.0, Vec2(0.5, 0.0));
    w.step();
    const double wall_x = w.particles().position[0].x() + r + 0.2e-3;
    w.add_wall("wall", rectangle(wall_x, -2e-3, wall_x + 1e-3, 2e-3));
    reach = 0.0;
    for (int k = 0; k < 3000; ++k) {
      w.step();
      reach = std::max(reach, w.particles().position[0].x() + r - wall_x);
    }
    final_velocity = w.particles().velocity[0].x();
    return state_hash(w);
  };
  double v = 0.0, reach = 0.0, v0 = 0.0, reach0 = 0.0;
  const std::uint64_t hash = run(GetParam(), v, reach);
  const std::uint64_t every_step = run(0.0, v0, reach0);
  EXPECT_LT(v, -0.1) << "the particle did not bounce off the wall (skin " << GetParam() << " r_max)";
  EXPECT_GT(reach, 0.0) << "the particle never reached the wall";
  EXPECT_LT(reach, 0.05e-3) << "the particle went " << reach << " m into the wall";
  EXPECT_EQ(hash, every_step) << "skin " << GetParam() << " r_max against a build every step";
}

INSTANTIATE_TEST_SUITE_P(Skins, NearWalls, ::testing::Values(0.0, 0.2, 10.0),
                         [](const ::testing::TestParamInfo<double>& p) {
                           return "skin_" + std::to_string(static_cast<int>(p.param * 100)) +
                                  "_percent";
                         });

}  // namespace
}  // namespace polygran
