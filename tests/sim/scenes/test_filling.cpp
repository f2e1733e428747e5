// The promises of the scenes' fillings (scenes/filling.h, crater.h,
// hopper.h): the first step starts without any contact, every particle lies
// inside its container, the rows form layers of rows_per_layer rows, and an
// impossible geometry is refused with its key named, before any particle is
// added.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "scenes/crater.h"
#include "scenes/filling.h"
#include "scenes/hopper.h"

namespace polygran {
namespace {

struct FillingCase {
  const char* name;
  bool hopper;
  int corners;
  double polydispersity;
  double outlet_width;  // d
  double wall_angle;    // degrees (hopper only)
};

void PrintTo(const FillingCase& c, std::ostream* os) { *os << c.name; }

CraterScene build(World& world, const FillingCase& c, int rows_per_layer) {
  SceneRng rng(17);
  ParticleSpec spec;
  spec.corners = c.corners;
  spec.polydispersity = c.polydispersity;
  if (c.hopper) {
    HopperConfig h;
    h.particles = spec;
    h.outlet_width = c.outlet_width;
    h.wall_angle = c.wall_angle;
    h.fill_height = 12.0;
    h.rows_per_layer = rows_per_layer;
    return build_hopper(world, h, rng);
  }
  CraterConfig k;
  k.particles = spec;
  k.box_width = 16.0;
  k.fill_height = 12.0;
  k.outlet_width = c.outlet_width;
  k.rows_per_layer = rows_per_layer;
  return build_crater(world, k, rng);
}

class Filling : public ::testing::TestWithParam<FillingCase> {};

TEST_P(Filling, StartsWithoutAnyContactInsideItsContainer) {
  const FillingCase& c = GetParam();
  World world;
  const CraterScene scene = build(world, c, 4);
  const Particles& p = world.particles();
  ASSERT_GE(p.size(), 10);
  EXPECT_EQ(scene.particle_count, p.size());
  // No two bounding circles overlap (so no two polygons do) ...
  for (int i = 0; i < p.size(); ++i)
    for (int j = i + 1; j < p.size(); ++j)
      ASSERT_GT((p.position[i] - p.position[j]).norm(), p.radius[i] + p.radius[j]) << i << ", " << j;
  // ... nor does any particle touch a wall: the exact contact routine finds
  // no contact at all.
  world.compute_forces();
  EXPECT_EQ(world.contacts().size(), 0);
  EXPECT_EQ(world.wall_contacts().size(), 0);
  // Above the outlet's level (the floor of the box, or the hopper's stopper),
  // between the walls.
  const analysis::CraterGeometry& g = scene.geometry;
  for (int k = 0; k < p.size(); ++k) {
    EXPECT_GT(p.position[k].y() - p.radius[k], g.y_floor) << k;
    EXPECT_LT(p.position[k].y() + p.radius[k], g.y_floor + 12.0 * scene.diameter) << k << ": above the filling height";
    if (!c.hopper) {
      EXPECT_GT(p.position[k].x() - p.radius[k], g.x_left) << k;
      EXPECT_LT(p.position[k].x() + p.radius[k], g.x_right) << k;
    }
  }
}

TEST_P(Filling, RowsFormLayersOfRowsPerLayerRows) {
  const FillingCase& c = GetParam();
  for (int rows_per_layer : {1, 3}) {
    World world;
    build(world, c, rows_per_layer);
    const Particles& p = world.particles();
    // The rows are the heights of the centres (the random offsets are
    // horizontal; a centre of mass is rounded differently for each random
    // orientation, so a row's heights agree only to rounding): a new row
    // starts where the sorted heights jump by half a particle or more.
    std::vector<double> heights(p.position.size());
    for (int k = 0; k < p.size(); ++k) heights[k] = p.position[k].y();
    std::sort(heights.begin(), heights.end());
    std::vector<double> row_bottom = {heights.front()};
    for (std::size_t k = 1; k < heights.size(); ++k)
      if (heights[k] - heights[k - 1] >= p.radius[0] * 0.5) row_bottom.push_back(heights[k]);
    ASSERT_GE(row_bottom.size(), 4u);
    for (int k = 0; k < p.size(); ++k) {
      const int row = static_cast<int>(std::upper_bound(row_bottom.begin(), row_bottom.end(), p.position[k].y()) -
                                       row_bottom.begin()) - 1;
      EXPECT_EQ(world.info().layer[k], row / rows_per_layer) << "particle " << k << " in row " << row;
    }
  }
}

// The geometry the analysis measures with is the one the walls were built
// with: the outlet is the stopper's span, outlet_width diameters wide, its top
// the floor, centred in the box (a crater) or on x = 0 (a hopper).
TEST_P(Filling, TheOutletOfTheGeometryIsTheStoppersSpan) {
  const FillingCase& c = GetParam();
  World world;
  const CraterScene scene = build(world, c, 4);
  const analysis::CraterGeometry& g = scene.geometry;
  ASSERT_GE(scene.stopper, 0);
  const Wall& stopper = world.walls()[static_cast<std::size_t>(scene.stopper)];
  double lo = INFINITY, hi = -INFINITY, top = -INFINITY;
  for (const Vec2& x : stopper.corners) {
    lo = std::min(lo, x.x());
    hi = std::max(hi, x.x());
    top = std::max(top, x.y());
  }
  const double d = scene.diameter, tol = 1e-12 * d;
  EXPECT_NEAR(g.x_outlet_left, lo, tol);
  EXPECT_NEAR(g.x_outlet_right, hi, tol);
  EXPECT_NEAR(g.y_floor, top, tol);
  EXPECT_NEAR(g.x_outlet_right - g.x_outlet_left, c.outlet_width * d, tol);
  const double centre = c.hopper ? 0.0 : 0.5 * 16.0 * d;
  EXPECT_NEAR(0.5 * (g.x_outlet_left + g.x_outlet_right), centre, tol);
}

// The set-up is mirror-symmetric about the outlet's centre line, so that
// regions A and B differ by chance alone (the crater ensemble's A - B test
// can only bound a bias statistically): every wall has a mirror image among
// the walls, corner for corner, and the box's sides lie equally far from the
// outlet's centre.
TEST_P(Filling, TheWallsAreMirrorImagesAboutTheOutletsCentre) {
  const FillingCase& c = GetParam();
  World world;
  const CraterScene scene = build(world, c, 4);
  const analysis::CraterGeometry& g = scene.geometry;
  const double centre = 0.5 * (g.x_outlet_left + g.x_outlet_right), tol = 1e-12 * scene.diameter;
  EXPECT_NEAR(g.x_left + g.x_right, 2.0 * centre, tol);
  auto mirrored = [&](const Wall& w) {
    std::vector<Vec2> m;
    for (const Vec2& x : w.corners) m.emplace_back(2.0 * centre - x.x(), x.y());
    return m;
  };
  auto same_corners = [&](std::vector<Vec2> a, std::vector<Vec2> b) {
    if (a.size() != b.size()) return false;
    auto order = [](const Vec2& p, const Vec2& q) { return p.x() != q.x() ? p.x() < q.x() : p.y() < q.y(); };
    std::sort(a.begin(), a.end(), order);
    std::sort(b.begin(), b.end(), order);
    for (std::size_t k = 0; k < a.size(); ++k)
      if ((a[k] - b[k]).norm() > tol) return false;
    return true;
  };
  for (const Wall& w : world.walls()) {
    const std::vector<Vec2> image = mirrored(w);
    const bool found = std::any_of(world.walls().begin(), world.walls().end(),
                                   [&](const Wall& v) { return same_corners(image, v.corners); });
    EXPECT_TRUE(found) << "wall '" << w.name << "' has no mirror image about x = " << centre << " m";
  }
}

// Polydisperse radii are uniform in [(1 - p) r, (1 + p) r] (the paper's
// [0.75 r, 1.25 r] for p = 0.25): over a filling of hundreds the extremes come
// within 5% of the range's ends and the mean within 3% of r.
TEST(Filling, PolydisperseRadiiSpanTheWholeRange) {
  World world;
  const CraterScene scene = build(world, FillingCase{"crater", false, 15, 0.25, 6.0, 0.0}, 4);
  const Particles& p = world.particles();
  ASSERT_GE(p.size(), 100);
  const double r = 0.5 * scene.diameter;
  double smallest = INFINITY, largest = 0.0, mean = 0.0;
  for (int k = 0; k < p.size(); ++k) {
    smallest = std::min(smallest, p.radius[k]);
    largest = std::max(largest, p.radius[k]);
    mean += p.radius[k];
  }
  mean /= p.size();
  EXPECT_GE(smallest, 0.75 * r * (1.0 - 1e-12));
  EXPECT_LE(largest, 1.25 * r * (1.0 + 1e-12));
  EXPECT_LT(smallest, 0.775 * r);
  EXPECT_GT(largest, 1.225 * r);
  EXPECT_NEAR(mean, r, 0.03 * r);
}

INSTANTIATE_TEST_SUITE_P(
    Scenes, Filling,
    ::testing::Values(FillingCase{"crater_15gons", false, 15, 0.0, 6.0, 0.0},
                      FillingCase{"crater_63gons_polydisperse", false, 63, 0.25, 3.0, 0.0},
                      FillingCase{"hopper_60deg", true, 15, 0.0, 4.0, 60.0},
                      FillingCase{"hopper_30deg_polydisperse", true, 15, 0.25, 2.5, 30.0},
                      // Outlets narrower than a particle: the filling starts
                      // where the inclined walls have opened.
                      FillingCase{"hopper_45deg_outlet_of_half_a_particle", true, 15, 0.0, 0.5, 45.0},
                      FillingCase{"hopper_75deg_outlet_of_0.9d_polydisperse", true, 63, 0.25, 0.9, 75.0},
                      FillingCase{"hopper_84deg_outlet_of_half_a_particle", true, 15, 0.0, 0.5, 84.0}),
    [](const ::testing::TestParamInfo<FillingCase>& i) {
      std::string s = i.param.name;
      std::replace(s.begin(), s.end(), '.', '_');
      return s;
    });

// The message of `build`'s std::invalid_argument, "" if it succeeded.
template <class Build>
std::string refusal(Build build) {
  try {
    build();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Filling, AnOutletNarrowerThanAParticleBetweenVerticalWallsIsRefusedNamingTheKey) {
  World world;
  SceneRng rng(1);
  HopperConfig h;
  h.wall_angle = 90.0;
  h.outlet_width = 0.9;
  const std::string m = refusal([&] { build_hopper(world, h, rng); });
  EXPECT_NE(m.find("hopper.outlet_width: vertical walls around an outlet of 0.9 d"), std::string::npos) << m;
  EXPECT_EQ(world.particles().size(), 0);
  // Walls so steep that they open to a particle's width only above the
  // filling height (0.55 d wider at 1 / cot 89 degrees = 57 d / 2 up).
  World steep;
  h.wall_angle = 89.0;
  h.outlet_width = 0.5;
  h.fill_height = 12.0;
  const std::string s = refusal([&] { build_hopper(steep, h, rng); });
  EXPECT_NE(s.find("hopper.outlet_width"), std::string::npos) << s;
  EXPECT_NE(s.find("only above the filling height of 12 d"), std::string::npos) << s;
  EXPECT_EQ(steep.particles().size(), 0);
  // One particle fits: filled.
  h.wall_angle = 90.0;
  World wide;
  h.outlet_width = 1.2;
  EXPECT_EQ(refusal([&] { build_hopper(wide, h, rng); }), "");
  EXPECT_GT(wide.particles().size(), 0);
}

TEST(Filling, ARegionNarrowerThanAParticleIsRefusedWithTheWidthItNeeds) {
  World world;
  SceneRng rng(1);
  ParticleSpec spec;  // r = 0.5 mm: a pitch of 1.05 mm
  FillRegion region{0.0, 1.0e-3, 0.0, 3, 4};
  EXPECT_EQ(first_row_slots(spec, region), 0);
  const std::string m = refusal([&] { fill_rows(world, spec, region, rng); });
  EXPECT_NE(m.find("holds no particle"), std::string::npos) << m;
  EXPECT_NE(m.find("at least 0.00105 m"), std::string::npos) << m;
  EXPECT_EQ(world.particles().size(), 0);
  region.x_max = 2.2e-3;  // two slots
  EXPECT_EQ(first_row_slots(spec, region), 2);
  EXPECT_EQ(fill_rows(world, spec, region, rng), 6);
}

TEST(Filling, AFillingBeyondMaxParticlesIsRefusedBeforeAnyParticleIsAdded) {
  WorldSettings s;
  s.max_particles = 50;
  World world(s);
  SceneRng rng(1);
  CraterConfig k;
  k.box_width = 16.0;
  k.fill_height = 12.0;
  k.outlet_width = 4.0;
  try {
    build_crater(world, k, rng);
    FAIL() << "a filling of more than 50 particles was accepted";
  } catch (const std::length_error& e) {
    EXPECT_NE(std::string(e.what()).find("max_particles = 50"), std::string::npos) << e.what();
  }
  EXPECT_EQ(world.particles().size(), 0);
}

}  // namespace
}  // namespace polygran
