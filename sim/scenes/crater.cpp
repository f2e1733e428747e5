#include "scenes/crater.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "geometry/polygon.h"
#include "scenes/filling.h"

namespace polygran {

namespace {

void require(bool ok, const std::string& key, const std::string& what) {
  if (!ok) throw std::invalid_argument("crater." + key + ": " + what);
}

}  // namespace

CraterScene build_crater(World& world, const CraterConfig& c, SceneRng& rng) {
  const double d = 2.0 * c.particles.radius;
  const double largest = 2.0 * max_radius(c.particles) / d;  // largest diameter, in d
  require(c.box_width > 0, "box_width", "must be positive, got " + message_number(c.box_width));
  require(c.outlet_width > 0, "outlet_width",
          "must be positive, got " + message_number(c.outlet_width));
  require(c.outlet_width <= c.box_width - 2.0 * largest, "outlet_width",
          "an outlet of " + message_number(c.outlet_width) + " d leaves no floor in a box of " +
              message_number(c.box_width) + " d; expected at most box_width - " +
              message_number(2.0 * largest) + " d");
  require(c.fill_height >= 2.1 * largest, "fill_height",
          "a filling of " + message_number(c.fill_height) +
              " d holds no row of particles; expected at least " + message_number(2.1 * largest) + " d");
  require(c.collect_depth >= 2.0 * largest, "collect_depth",
          "must leave room for the particles under the outlet, got " + message_number(c.collect_depth) + " d");
  require(c.collect_width >= 1.0, "collect_width",
          "must be at least the box width (1), got " + message_number(c.collect_width));

  const double W = c.box_width * d, w = c.outlet_width * d, t = c.wall_thickness * d;
  const double D = c.collect_depth * d;
  const double wall_top = (c.fill_height + 5.0) * d;
  const double x_ol = 0.5 * (W - w), x_or = 0.5 * (W + w);
  const double half_collect = 0.5 * c.collect_width * W;
  const double x_cl = 0.5 * W - half_collect, x_cr = 0.5 * W + half_collect;

  world.add_wall("left wall", rectangle(-t, 0.0, 0.0, wall_top));
  world.add_wall("right wall", rectangle(W, 0.0, W + t, wall_top));
  world.add_wall("floor left", rectangle(-t, -t, x_ol, 0.0));
  world.add_wall("floor right", rectangle(x_or, -t, W + t, 0.0));
  CraterScene scene;
  scene.stopper = world.add_wall("stopper", rectangle(x_ol, -t, x_or, 0.0));
  world.add_wall("collecting floor", rectangle(x_cl - t, -D - t, x_cr + t, -D));
  // A closed container around everything: particles set free when cohesion
  // is switched off (the unclogging test) release the elastic energy of their
  // cohesive contacts and may jump; none can leave the scene.
  const double lid = wall_top + 2.0 * d;
  world.add_wall("enclosure left", rectangle(x_cl - t, -D, x_cl, lid));
  world.add_wall("enclosure right", rectangle(x_cr, -D, x_cr + t, lid));
  world.add_wall("enclosure top", rectangle(x_cl - t, lid, x_cr + t, lid + t));

  const double pitch = 2.1 * max_radius(c.particles);
  FillRegion region{0.0, W, 0.0, static_cast<int>(std::floor(c.fill_height * d / pitch)),
                    c.rows_per_layer};
  scene.particle_count = fill_rows(world, c.particles, region, rng);

  scene.diameter = d;
  analysis::CraterGeometry& g = scene.geometry;
  g.x_left = 0.0;
  g.x_right = W;
  g.y_floor = 0.0;
  g.x_outlet_left = x_ol;
  g.x_outlet_right = x_or;
  g.y_collect = -D;
  g.x_collect_left = x_cl;
  g.x_collect_right = x_cr;
  return scene;
}

}  // namespace polygran
