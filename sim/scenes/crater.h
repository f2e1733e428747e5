// The draining crater (paper Section 3, Fig. 1): a box filled in layers and
// emptied through an outlet in the middle of its floor.
//
// Geometry, in the world frame (m), with d the particle diameter 2 r:
//   box floor        y = 0, inner width W from x = 0 to x = W;
//   side walls       x < 0 and x > W, up to the filling height plus a margin;
//   outlet           [W/2 - w/2, W/2 + w/2] in the floor, closed by the
//                    stopper (a fixed polygon filling the gap) until opened;
//   collecting floor y = -D, under the box, for the heap of region C, with
//                    low walls at its ends so that nothing falls off.
// Every fixed polygon is a convex rectangle wall_thickness thick, and all of
// them obey the particles' force law (paper Section 3).
#pragma once

#include "analysis/inputs.h"
#include "core/world.h"
#include "scenes/particle_spec.h"

namespace polygran {

struct CraterConfig {
  ParticleSpec particles;
  double box_width = 40.0;       // W, in particle diameters (paper: 160-200)
  double fill_height = 30.0;     // height of the loose initial filling, in d
  double outlet_width = 10.0;    // w, in d (paper: 12-40)
  double collect_depth = 30.0;   // D, collecting floor below the box floor, in d
  double collect_width = 3.0;    // collecting floor length, in units of W
  int rows_per_layer = 4;        // rows of particles per filling layer
  double wall_thickness = 2.0;   // in d
};

struct CraterScene {
  analysis::CraterGeometry geometry;
  int stopper = -1;           // wall index of the stopper
  double diameter = 0.0;      // d = 2 r (m)
  int particle_count = 0;
};

// Builds the walls and fills the box. Throws std::invalid_argument naming the
// key for an impossible geometry (an outlet as wide as the box, a filling
// that holds no particle).
CraterScene build_crater(World& world, const CraterConfig& config, SceneRng& rng);

}  // namespace polygran
