#include "scenes/hopper.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "geometry/polygon.h"
#include "scenes/filling.h"

namespace polygran {

namespace {

// A wall slab from `a` to `b` (its inner face), `thickness` thick on the side
// of `outward`, with its corners ordered counter-clockwise.
std::vector<Vec2> slab(const Vec2& a, const Vec2& b, const Vec2& outward, double thickness) {
  std::vector<Vec2> p = {a, a + thickness * outward, b + thickness * outward, b};
  if (signed_area(p.data(), 4) < 0) std::swap(p[1], p[3]);
  return p;
}

}  // namespace

CraterScene build_hopper(World& world, const HopperConfig& c, SceneRng& rng) {
  const double d = 2.0 * c.particles.radius;
  const double largest = 2.0 * max_radius(c.particles) / d;
  auto require = [](bool ok, const std::string& key, const std::string& what) {
    if (!ok) throw std::invalid_argument("hopper." + key + ": " + what);
  };
  require(c.wall_angle > 0.0 && c.wall_angle <= 90.0, "wall_angle",
          "must be in (0, 90] degrees, got " + message_number(c.wall_angle));
  require(c.outlet_width > 0.0, "outlet_width", "must be positive");
  require(c.fill_height >= 2.1 * largest, "fill_height",
          "holds no row of particles; expected at least " + message_number(2.1 * largest) + " d");
  const double alpha = c.wall_angle * M_PI / 180.0;
  const double cot = std::cos(alpha) / std::sin(alpha);
  const double w = c.outlet_width * d, t = c.wall_thickness * d, D = c.collect_depth * d;
  const double top = (c.fill_height + 5.0) * d;
  const Vec2 left_foot(-0.5 * w, 0.0), right_foot(0.5 * w, 0.0);
  const Vec2 left_top = left_foot + Vec2(-cot * top, top), right_top = right_foot + Vec2(cot * top, top);
  world.add_wall("left wall", slab(left_foot, left_top, Vec2(-std::sin(alpha), -std::cos(alpha)), t));
  world.add_wall("right wall", slab(right_foot, right_top, Vec2(std::sin(alpha), -std::cos(alpha)), t));
  CraterScene scene;
  scene.stopper = world.add_wall("stopper", rectangle(-0.5 * w, -t, 0.5 * w, 0.0));
  const double half_collect = std::max(right_top.x(), 10.0 * w);
  world.add_wall("collecting floor", rectangle(-half_collect - t, -D - t, half_collect + t, -D));
  // A closed container (see scenes/crater.h): nothing can leave the scene.
  const double lid = top + 2.0 * d;
  world.add_wall("enclosure left", rectangle(-half_collect - t, -D, -half_collect, lid));
  world.add_wall("enclosure right", rectangle(half_collect, -D, half_collect + t, lid));
  world.add_wall("enclosure top", rectangle(-half_collect - t, lid, half_collect + t, lid + t));

  const double pitch = 2.1 * max_radius(c.particles);
  const int rows = static_cast<int>(std::floor(c.fill_height * d / pitch));
  FillRegion region{-0.5 * w, 0.5 * w, 0.0, rows, c.rows_per_layer, cot, cot};
  // An outlet narrower than a particle: the filling starts higher up, at the
  // first row where the walls have opened wide enough for one.
  for (int skipped = 1; first_row_slots(c.particles, region) < 1; ++skipped) {
    require(c.wall_angle < 90.0, "outlet_width",  // (cot of 90 degrees rounds to 6e-17, not 0)
            "vertical walls around an outlet of " + message_number(c.outlet_width) +
                " d, narrower than a particle, hold no filling; expected a wider outlet or inclined walls");
    require(skipped < rows, "outlet_width",
            "an outlet of " + message_number(c.outlet_width) + " d between walls at " +
                message_number(c.wall_angle) + " degrees opens wide enough for a particle only above the " +
                "filling height of " + message_number(c.fill_height) +
                " d; expected a wider outlet, flatter walls or a higher filling");
    region.x_min = -0.5 * w - cot * skipped * pitch;
    region.x_max = 0.5 * w + cot * skipped * pitch;
    region.y_min = skipped * pitch;
    region.rows = rows - skipped;
  }
  scene.particle_count = fill_rows(world, c.particles, region, rng);
  scene.diameter = d;
  analysis::CraterGeometry& g = scene.geometry;
  g.x_left = left_top.x();
  g.x_right = right_top.x();
  g.y_floor = 0.0;
  g.x_outlet_left = -0.5 * w;
  g.x_outlet_right = 0.5 * w;
  g.y_collect = -D;
  g.x_collect_left = -half_collect;
  g.x_collect_right = half_collect;
  return scene;
}

}  // namespace polygran
