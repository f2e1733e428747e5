// Synthetic inputs for the tests of sim/analysis: polygons with known
// outlines, laid out in the arrays a GrainsView reads.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "analysis/inputs.h"
#include "geometry/polygon.h"

namespace polygran::analysis::test {

inline constexpr double kPi = 3.14159265358979323846;

// Polygons (any orientation is accepted by the measurements; the builders
// below list corners counter-clockwise). Position: the corner mean (equal to
// the centroid for the triangles and parallelograms used here; good enough
// for labels otherwise); radius: max distance of a corner from it.
struct PolygonSoup {
  std::vector<Vec2> corners;
  std::vector<int> begin, count;
  std::vector<Vec2> position, velocity;
  std::vector<double> radius;

  int add(const std::vector<Vec2>& poly, const Vec2& v = Vec2::Zero()) {
    begin.push_back(static_cast<int>(corners.size()));
    count.push_back(static_cast<int>(poly.size()));
    Vec2 c = Vec2::Zero();
    for (const Vec2& p : poly) {
      corners.push_back(p);
      c += p;
    }
    c /= static_cast<double>(poly.size());
    double r = 0.0;
    for (const Vec2& p : poly) r = std::max(r, (p - c).norm());
    position.push_back(c);
    radius.push_back(r);
    velocity.push_back(v);
    return static_cast<int>(position.size()) - 1;
  }

  void append(const PolygonSoup& other) {
    for (int p = 0; p < other.size(); ++p)
      add(std::vector<Vec2>(other.corners.begin() + other.begin[p],
                            other.corners.begin() + other.begin[p] + other.count[p]),
          other.velocity[p]);
  }

  int size() const { return static_cast<int>(position.size()); }

  GrainsView view() const {
    GrainsView g;
    g.corners = corners;
    g.corner_begin = begin;
    g.corner_count = count;
    g.position = position;
    g.radius = radius;
    g.velocity = velocity;
    return g;
  }
};

// Axis-aligned square of side a centred at c.
inline std::vector<Vec2> square(const Vec2& c, double a) {
  const double h = 0.5 * a;
  return {c + Vec2(-h, -h), c + Vec2(h, -h), c + Vec2(h, h), c + Vec2(-h, h)};
}

// The triangle (x0, y0), (x0 + sx * base, y0), (x0, y0 + height): a slope
// with its vertical leg at x0 falling towards +x (sx = +1) or -x (sx = -1).
// With n > 1 the triangle is tiled by n^2 similar triangles (the standard
// subdivision), whose union has the same outline.
inline PolygonSoup right_triangle(double x0, double y0, double base, double height, double sx,
                                  int n = 1) {
  PolygonSoup s;
  auto P = [&](int i, int j) { return Vec2(x0 + sx * base * i / n, y0 + height * j / n); };
  auto add_ccw = [&](std::vector<Vec2> t) {
    if (sx < 0) std::reverse(t.begin(), t.end());  // mirroring reverses the orientation
    s.add(t);
  };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i + j < n; ++i) {
      add_ccw({P(i, j), P(i + 1, j), P(i, j + 1)});
      if (i + j <= n - 2) add_ccw({P(i + 1, j), P(i + 1, j + 1), P(i, j + 1)});
    }
  return s;
}

// A heap: the triangle (x_peak - left, y0), (x_peak + right, y0), (x_peak, y0 + height).
inline std::vector<Vec2> heap_triangle(double x_peak, double y0, double left, double right,
                                       double height) {
  return {Vec2(x_peak - left, y0), Vec2(x_peak + right, y0), Vec2(x_peak, y0 + height)};
}

// A crater 0.2 m wide, floor at y = 0.1, outlet [0.09, 0.11], collecting floor at 0.
inline CraterGeometry test_crater() {
  CraterGeometry g;
  g.x_left = 0.0;
  g.x_right = 0.2;
  g.y_floor = 0.1;
  g.x_outlet_left = 0.09;
  g.x_outlet_right = 0.11;
  g.y_collect = 0.0;
  return g;
}

}  // namespace polygran::analysis::test
