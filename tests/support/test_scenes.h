// Small hand-made scenes shared by the physics tests.
#pragma once

#include <cmath>
#include <vector>

#include "core/world.h"
#include "geometry/polygon.h"

namespace polygran::testing {

// Corners of a regular n-gon of circumradius r centred at c, corner 0 at `phase`.
inline std::vector<Vec2> ngon_at(int n, double r, const Vec2& c, double phase = 0.0) {
  std::vector<Vec2> p = regular_polygon(n, r, phase);
  for (Vec2& x : p) x += c;
  return p;
}

// An axis-aligned rectangle, counter-clockwise.
inline std::vector<Vec2> box(double x0, double y0, double x1, double y1) {
  return rectangle(x0, y0, x1, y1);
}

// A law with every dissipative and tangential effect switched off.
inline ContactLaw elastic_only() {
  ContactLaw law;
  law.normal_damping = 0.0;
  law.tangential_damping = 0.0;
  law.tangential_stiffness_ratio = 0.0;
  law.mu = 0.0;
  law.k_coh = 0.0;
  return law;
}

}  // namespace polygran::testing
