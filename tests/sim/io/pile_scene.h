// A small pile of 15-gons in a box, shared by the io tests and the helper
// program they spawn: particles of circumradius 0.5 mm (density 5000 kg/m^2,
// the paper's values) on a triangular grid with 5 um gaps, the bottom row
// 1 um above the floor, between two walls, with small deterministic
// velocities, so that within a few hundred steps (dt = 2e-6 s) they collide
// and settle with sliding and sticking contacts under gravity.
#pragma once

#include <cmath>
#include <vector>

#include "core/world.h"
#include "geometry/polygon.h"

namespace polygran::test {

struct PileOptions {
  int columns = 6;
  int rows = 6;
  double k_coh = 0.0;  // N/m
  int threads = 0;
};

inline std::vector<Vec2> shifted(std::vector<Vec2> corners, const Vec2& by) {
  for (Vec2& c : corners) c += by;
  return corners;
}

inline World make_pile(const PileOptions& o = PileOptions()) {
  WorldSettings s;
  s.dt = 2e-6;
  s.law.k_coh = o.k_coh;
  s.threads = o.threads;
  World world(s);
  const double r = 0.5e-3, pitch = 1.005e-3, row_pitch = pitch * std::sqrt(3.0) / 2;
  const double width = (o.columns + 0.5) * pitch + 0.2e-3;
  const double height = (o.rows + 2) * pitch;
  const double t = 2e-3;  // wall thickness
  world.add_wall("floor", {{-t, -t}, {width + t, -t}, {width + t, 0.0}, {-t, 0.0}});
  world.add_wall("left", {{-t, 0.0}, {0.0, 0.0}, {0.0, height}, {-t, height}});
  world.add_wall("right", {{width, 0.0}, {width + t, 0.0}, {width + t, height}, {width, height}});
  for (int row = 0; row < o.rows; ++row)
    for (int col = 0; col < o.columns; ++col) {
      const int k = row * o.columns + col;
      const double x = 0.6e-3 + col * pitch + (row % 2) * 0.5 * pitch;
      const double y = r + 1e-6 + row * row_pitch;
      const double phase = 0.37 * k;
      const Vec2 v(0.01 * std::sin(1.3 * k), -0.02 * std::cos(0.7 * k));
      world.add_particle(shifted(regular_polygon(15, r, phase), Vec2(x, y)), 5000.0, v,
                         5.0 * std::sin(2.1 * k), row / 2);
    }
  return world;
}

}  // namespace polygran::test
