// The adapters from a live World: grains_view, contact_samples, contact_pairs.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "analysis/crater.h"
#include "core/world.h"
#include "geometry/polygon.h"
#include "scenes/filling.h"

namespace polygran::analysis {
namespace {

// A crater of 20 mm with its floor at y = 0; three 15-gons of radius 1 mm
// resting in A, two of them overlapping each other, one overlapping the floor.
TEST(WorldAdapters, LiveWorldIsMeasuredThroughTheAdapters) {
  World world;
  world.add_wall("floor", {{-0.005, -0.002}, {0.025, -0.002}, {0.025, 0.0}, {-0.005, 0.0}});
  auto gon = [](double x, double y) {
    std::vector<Vec2> c = regular_polygon(15, 0.001);
    for (Vec2& p : c) p += Vec2(x, y);
    return c;
  };
  world.add_particle(gon(0.002, 0.00099), 5000.0, Vec2::Zero());  // on the floor
  world.add_particle(gon(0.0039, 0.00099), 5000.0, Vec2::Zero()); // overlaps particle 0
  world.add_particle(gon(0.017, 0.005), 5000.0, Vec2::Zero());    // alone, in B
  world.compute_forces();
  ASSERT_EQ(world.contacts().size(), 1);

  CraterGeometry g;
  g.x_left = 0.0;
  g.x_right = 0.02;
  g.y_floor = 0.0;
  g.x_outlet_left = 0.009;
  g.x_outlet_right = 0.011;
  g.y_collect = -0.01;
  const GrainsView grains = grains_view(world.particles());
  ASSERT_EQ(grains.size(), 3);
  EXPECT_NEAR(mean_diameter(grains), 0.002, 1e-15);
  const std::vector<ContactSample> contacts =
      contact_samples(world.particles(), world.walls(), world.contacts(), world.wall_contacts());
  ASSERT_EQ(contacts.size(), 3u);  // the pair and the two grains on the floor
  int walls = 0;
  for (const ContactSample& c : contacts) {
    walls += c.with_wall();
    if (c.with_wall()) {
      EXPECT_EQ(c.j, -1);  // wall 0
    }
    EXPECT_GT(c.contact_length, 0.0);
    EXPECT_GT(c.overlap_area, 0.0);
  }
  EXPECT_EQ(walls, 2);
  EXPECT_EQ(contact_pairs(world.contacts()), (std::vector<Pair>{{0, 1}}));

  const CraterMeasurements m = measure_crater(grains, contacts, g);
  EXPECT_EQ(m.labels, (std::vector<int>{kRegionA, kRegionA, kRegionB}));
  EXPECT_EQ(m.contacts.length.count, 1);
  EXPECT_NEAR(m.contacts.length.mean, world.contacts().details[0].contact_length / 0.002, 1e-12);
  EXPECT_DOUBLE_EQ(m.coordination.A.mean, 2.0);  // one particle contact and the floor each
  EXPECT_DOUBLE_EQ(m.coordination.B.mean, 0.0);
  ASSERT_TRUE(m.slope_A.valid);
  // The outline of A over bin [1, 2] mm: the top of grain 0 (centre 0.99 mm
  // above the floor, its corners 1 mm from the centre, every 24 degrees).
  EXPECT_NEAR(m.profile_A.bin_width, 0.001, 1e-15);
  EXPECT_NEAR(m.profile_A.height(1), 0.00099 + 0.001, 2e-5);
}

// A state saved between frames has no recorded details (a checkpoint of a
// interrupted run): its lengths and areas are recomputed from the
// corners, and must be the bits the step recorded.
TEST(WorldAdapters, ContactsOfAStepWithoutDetailsMeasureAsTheRecordedOnes) {
  auto pile = [] {
    World w;
    w.add_wall("floor", rectangle(-1e-3, -1e-3, 13e-3, 0.0));
    w.add_wall("left", rectangle(-1e-3, 0.0, 0.0, 20e-3));
    w.add_wall("right", rectangle(12e-3, 0.0, 13e-3, 20e-3));
    ParticleSpec spec;
    spec.polydispersity = 0.25;
    SceneRng rng(11);
    fill_rows(w, spec, FillRegion{0.0, 12e-3, 0.0, 4, 2}, rng);
    return w;
  };
  World recorded = pile(), bare = pile();
  bare.record_contact_details(false);
  for (int k = 0; k < 40000; ++k) {  // 0.08 s: the rows have landed
    recorded.step();
    bare.step();
  }
  ASSERT_GT(bare.contacts().size(), 20);
  ASSERT_GT(bare.wall_contacts().size(), 5);
  ASSERT_FALSE(bare.contacts().has_details());
  ASSERT_FALSE(bare.wall_contacts().has_details());
  const std::vector<ContactSample> a = contact_samples(
      recorded.particles(), recorded.walls(), recorded.contacts(), recorded.wall_contacts());
  const std::vector<ContactSample> b =
      contact_samples(bare.particles(), bare.walls(), bare.contacts(), bare.wall_contacts());
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 40u);
  int with_walls = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].i, b[k].i);
    EXPECT_EQ(a[k].j, b[k].j);
    EXPECT_EQ(a[k].contact_length, b[k].contact_length) << k;
    EXPECT_EQ(a[k].overlap_area, b[k].overlap_area) << k;
    with_walls += b[k].with_wall();
  }
  EXPECT_GT(with_walls, 5);
}

}  // namespace
}  // namespace polygran::analysis
