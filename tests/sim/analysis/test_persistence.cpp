// Persistence of contacts and neighbourhoods (Fig. 11).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "analysis/persistence.h"
#include "analysis/profile.h"
#include "analysis_test_support.h"

namespace polygran::analysis {
namespace {

using test::PolygonSoup;

TEST(PolygonGap, DistanceBetweenConvexPolygons) {
  const std::vector<Vec2> a = test::square({0, 0}, 1.0);
  const std::vector<Vec2> far = test::square({2, 3}, 1.0);       // corner to corner (1, 2)
  const std::vector<Vec2> over = test::square({0.5, 0.5}, 1.0);  // overlapping
  const std::vector<Vec2> touch = test::square({1, 0.2}, 1.0);   // sharing an edge segment
  const std::vector<Vec2> diamond = {{3, -1}, {4, 0}, {3, 1}, {2, 0}};
  const std::vector<Vec2> big = test::square({0, 0}, 2.0);       // its edge at x = 1
  EXPECT_NEAR(polygon_gap(a.data(), 4, far.data(), 4), std::sqrt(5.0), 1e-12);
  EXPECT_EQ(polygon_gap(a.data(), 4, over.data(), 4), 0.0);
  EXPECT_NEAR(polygon_gap(a.data(), 4, touch.data(), 4), 0.0, 1e-15);
  EXPECT_NEAR(polygon_gap(big.data(), 4, diamond.data(), 4), 1.0, 1e-12);
  EXPECT_NEAR(polygon_gap(diamond.data(), 4, big.data(), 4), 1.0, 1e-12);
}

TEST(NextNearest, PairsAtGraphDistanceTwo) {
  // A ring 0-1-2-3-0, a triangle 4-5-6 (whose corners are nearest, not
  // next-nearest, neighbours of each other) and 7 hanging on 6.
  const std::vector<Pair> contacts = {{0, 1}, {2, 1}, {2, 3}, {3, 0}, {4, 5},
                                      {5, 6}, {6, 4}, {6, 7}, {1, 0}};
  EXPECT_EQ(next_nearest_pairs(contacts), (std::vector<Pair>{{0, 2}, {1, 3}, {4, 7}, {5, 7}}));
  EXPECT_EQ(normalized_pairs(contacts).size(), 8u);  // (1, 0) repeats (0, 1)
}

// End configuration: squares of side a = d on the line y = 0 at
//   x / mm = 0, 1, 1.9, 6, 20, 22.2      (particles 0 .. 5; 1 and 2 overlap)
// so that the outline gaps / mm are
//   (0,1) 0  (1,2) 0  (2,3) 3.1  (0,3) 5  (4,5) 1.2  (0,2) 0.9  (1,3) 4.
// (4,5) is the case where the outline gap (1.2 d) and the centre distance
// minus the circumradii (2.2 - 1.41 = 0.79 d) fall on different sides of 1 d.
// Labels at the end: 0-3 in C, 4-5 in A.
// Start contacts: the ring (0,1) (1,2) (2,3) (0,3) and (4,5); next-nearest at
// the start: (0,2) and (1,3). End contacts (given apart from the positions):
// (0,1) (2,3) (4,5) (1,3).
struct PersistenceFixture : ::testing::Test {
  static constexpr double d = 1e-3;
  PolygonSoup end;
  std::vector<int> labels = {kRegionC, kRegionC, kRegionC, kRegionC, kRegionA, kRegionA};
  std::vector<Pair> start_pairs = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}};
  std::vector<Pair> end_pairs = {{0, 1}, {3, 2}, {4, 5}, {1, 3}};
  void SetUp() override {
    for (double x : {0.0, 1.0, 1.9, 6.0, 20.0, 22.2}) end.add(test::square({x * 1e-3, 0.0}, d));
  }
};

TEST_F(PersistenceFixture, FractionOfStartContactsStillInContact) {
  const PersistenceResult r = persistence(start_pairs, end_pairs, end.view(), labels, d);
  EXPECT_EQ(r.contact_all.pairs, 5);
  EXPECT_EQ(r.contact_all.kept, 3);
  EXPECT_DOUBLE_EQ(r.contact_all.fraction(), 0.6);
  EXPECT_EQ(r.contact_C.pairs, 4);
  EXPECT_DOUBLE_EQ(r.contact_C.fraction(), 0.5);
}

// Counted over particles (Fig. 11's caption): the fixture's end contacts keep
// a bond of every particle (0-1, 2-3, 4-5): all of them. With only (0, 1)
// kept (and (1, 3), no start pair), particles 0 and 1 keep one: 2 of 6, and
// of the four in C, 2 (while 1 of 5 pairs and 1 of the 4 C pairs survive).
TEST_F(PersistenceFixture, FractionOfParticlesStillTouchingAStartPartner) {
  const PersistenceResult all_kept = persistence(start_pairs, end_pairs, end.view(), labels, d);
  EXPECT_EQ(all_kept.particles_all.pairs, 6);
  EXPECT_DOUBLE_EQ(all_kept.particles_all.fraction(), 1.0);
  EXPECT_DOUBLE_EQ(all_kept.particles_C.fraction(), 1.0);
  const std::vector<Pair> few = {{1, 0}, {1, 3}};
  const PersistenceResult r = persistence(start_pairs, few, end.view(), labels, d);
  EXPECT_EQ(r.particles_all.kept, 2);
  EXPECT_DOUBLE_EQ(r.particles_all.fraction(), 2.0 / 6.0);
  EXPECT_EQ(r.particles_C.pairs, 4);
  EXPECT_DOUBLE_EQ(r.particles_C.fraction(), 0.5);
  EXPECT_DOUBLE_EQ(r.contact_all.fraction(), 0.2);
  EXPECT_DOUBLE_EQ(r.contact_C.fraction(), 0.25);
  // A particle with no contact at the start is not counted.
  const std::vector<Pair> ring_only = {{0, 1}, {1, 2}, {2, 3}, {3, 0}};
  EXPECT_EQ(persistence(ring_only, few, end.view(), labels, d).particles_all.pairs, 4);
}

TEST_F(PersistenceFixture, NeighboursWithinOneDiameterAtTheEnd) {
  const PersistenceResult r = persistence(start_pairs, end_pairs, end.view(), labels, d);
  EXPECT_DOUBLE_EQ(r.max_gap, d);
  // nearest: (0,1) (1,2) within 1 d; (2,3), (0,3) and (4,5) not.
  EXPECT_EQ(r.nearest_all.kept, 2);
  EXPECT_DOUBLE_EQ(r.nearest_all.fraction(), 0.4);
  EXPECT_DOUBLE_EQ(r.nearest_C.fraction(), 0.5);
  // next-nearest: (0,2) within, (1,3) not.
  EXPECT_EQ(r.next_nearest_all.pairs, 2);
  EXPECT_DOUBLE_EQ(r.next_nearest_all.fraction(), 0.5);
  EXPECT_DOUBLE_EQ(r.next_nearest_C.fraction(), 0.5);
}

TEST_F(PersistenceFixture, TheDistanceThresholdIsAParameter) {
  const PersistenceResult r = persistence(start_pairs, end_pairs, end.view(), labels, d, 3.5);
  EXPECT_EQ(r.nearest_all.kept, 4);      // (4,5) at 1.2 mm and (2,3) at 3.1 mm now count
  EXPECT_EQ(r.next_nearest_all.kept, 1);  // (1,3) at 4 mm still does not
}

TEST_F(PersistenceFixture, WithoutLabelsThereIsNoRegionC) {
  const PersistenceResult r = persistence(start_pairs, end_pairs, end.view(), {}, d);
  EXPECT_EQ(r.contact_C.pairs, 0);
  EXPECT_TRUE(std::isnan(r.contact_C.fraction()));
  EXPECT_DOUBLE_EQ(r.contact_all.fraction(), 0.6);
}

TEST_F(PersistenceFixture, StartPairsOutsideTheEndConfigurationAreRejected) {
  const std::vector<Pair> bad = {{0, 9}};
  EXPECT_THROW(persistence(bad, end_pairs, end.view(), labels, d), std::invalid_argument);
}

}  // namespace
}  // namespace polygran::analysis
