// The adapters from a live World: grains_view, contact_samples, contact_pairs.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "analysis/crater.h"
#include "core/world.h"
#include "geometry/polygon.h"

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
      contact_samples(world.contacts(), world.wall_contacts());
  ASSERT_GE(contacts.size(), 3u);  // the pair and the two grains on the floor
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

}  // namespace
}  // namespace polygran::analysis
