// Filling a rectangular region with particles in horizontal layers.
//
// The particles are put on a square grid of pitch 2 r_max (no two bounding
// circles overlap, so the first step starts without contacts) with a small
// random horizontal offset, row by row from the bottom. Every `rows_per_layer`
// rows form one filling layer; the layer index is kept for the paper's
// shaded figures (Figs. 4, 5).
#pragma once

#include <string>

#include "core/world.h"
#include "scenes/particle_spec.h"

namespace polygran {

struct FillRegion {
  double x_min, x_max;  // m, at height y_min: the bounding circles stay inside
  double y_min;         // m, bottom of the first row
  int rows;             // number of rows
  int rows_per_layer = 4;
  // Inclined sides (a hopper): the left side moves by -cot_left and the right
  // side by +cot_right per metre of height (0: vertical walls).
  double cot_left = 0.0, cot_right = 0.0;
};

// How many particles the first row of the region holds (0: the region is
// narrower than a particle, which fill_rows refuses).
int first_row_slots(const ParticleSpec& spec, const FillRegion& region);

// Adds the particles and returns how many were added. Throws
// std::invalid_argument if not even one particle fits across the region, and
// std::length_error, before adding any, if the World's max_particles would
// be exceeded.
int fill_rows(World& world, const ParticleSpec& spec, const FillRegion& region, SceneRng& rng,
              int first_layer = 0);

// The largest circumradius the spec can draw.
double max_radius(const ParticleSpec& spec);

// A number as the scenes' messages show it: six significant digits, no
// trailing zeros (1e-09, 0.5, 22), where std::to_string gives 0.000000.
std::string message_number(double v);

}  // namespace polygran
