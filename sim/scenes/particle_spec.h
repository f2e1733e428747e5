// What the particles of a scene look like and how they are generated.
#pragma once

#include <random>
#include <vector>

#include "geometry/vec2.h"

namespace polygran {

struct ParticleSpec {
  int corners = 15;             // regular n-gons (paper: 15 or 63)
  double radius = 0.5e-3;       // circumradius r, m (paper: diameter 1 mm)
  // Radii uniform in [(1 - polydispersity) r, (1 + polydispersity) r];
  // the paper's polydisperse series uses 0.25.
  double polydispersity = 0.0;
  double density = 5000.0;      // kg/m^2 (paper)
};

// The random source of a scene: one engine, seeded from the configuration,
// used in a fixed order, so that a scene is a function of its seed.
using SceneRng = std::mt19937_64;

// Draws a circumradius and an orientation and returns the corners of the
// particle centred at c (counter-clockwise).
std::vector<Vec2> draw_particle(const ParticleSpec& spec, const Vec2& c, SceneRng& rng);

}  // namespace polygran
