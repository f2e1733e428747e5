// A hopper (paper Section 5): two inclined walls ending in an outlet, closed
// by a stopper until the filling has settled, and a collecting floor below.
// The paper reports that clogging happens at about the same
// particle-to-outlet ratio as in the crater.
//
// Geometry (m, d the particle diameter): the outlet spans
// [-w/2, w/2] at y = 0; the walls rise from its edges at `wall_angle` from
// the horizontal up to the filling height plus a margin.
#pragma once

#include "core/world.h"
#include "scenes/crater.h"
#include "scenes/particle_spec.h"

namespace polygran {

struct HopperConfig {
  ParticleSpec particles;
  double outlet_width = 8.0;    // w, in d
  double wall_angle = 60.0;     // degrees from the horizontal, in (0, 90]
  double fill_height = 30.0;    // height of the loose filling above the outlet, in d
  double collect_depth = 20.0;  // collecting floor below the outlet, in d
  int rows_per_layer = 4;
  double wall_thickness = 2.0;  // in d
};

// Builds the hopper; the returned scene's geometry has the outlet and the
// collecting floor (x_left/x_right are the hopper's extent at the top), and
// its stopper. Throws std::invalid_argument naming the key for an impossible
// geometry.
CraterScene build_hopper(World& world, const HopperConfig& config, SceneRng& rng);

}  // namespace polygran
