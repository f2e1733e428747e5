#include "geometry/polygon.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace polygran {

double signed_area(const Vec2* p, int n) {
  double twice = 0.0;
  for (int k = 0; k < n; ++k) twice += cross(p[k], p[(k + 1) % n]);
  return 0.5 * twice;
}

MassProperties mass_properties(const std::vector<Vec2>& p, double density) {
  // Fan of triangles (c, p_k, p_k+1) about a reference point c near the
  // centroid; the second moment of each triangle about c is
  // (A/6)(|a|^2 + a.b + |b|^2) with a, b the corners relative to c. Working
  // relative to c, not to the frame origin, keeps the sums free of
  // cancellation for a polygon far from the origin (a particle at 10 cm with
  // a 1 mm radius would otherwise lose (10 cm / 1 mm)^2 eps of its moment of
  // inertia in the parallel-axis step). c is the mean of the corners, built
  // from differences to corner 0, which are exact to rounding at the
  // polygon's own scale.
  const int n = static_cast<int>(p.size());
  Vec2 mean_offset = Vec2::Zero();
  for (int k = 0; k < n; ++k) mean_offset += p[k] - p[0];
  mean_offset /= n;
  auto local = [&](int k) { return Vec2((p[k] - p[0]) - mean_offset); };
  double area = 0.0, second_moment = 0.0;
  Vec2 first_moment = Vec2::Zero();
  for (int k = 0; k < n; ++k) {
    const Vec2 a = local(k);
    const Vec2 b = local((k + 1) % n);
    const double tri = 0.5 * cross(a, b);
    area += tri;
    first_moment += tri * (a + b) / 3.0;
    second_moment += tri * (a.squaredNorm() + a.dot(b) + b.squaredNorm()) / 6.0;
  }
  MassProperties m;
  m.area = area;
  const Vec2 centroid_offset = first_moment / area;
  m.centroid = p[0] + (mean_offset + centroid_offset);
  m.mass = density * area;
  // Parallel-axis theorem moves the moment from c to the centroid.
  m.inertia = density * (second_moment - area * centroid_offset.squaredNorm());
  return m;
}

void check_convex_ccw(const std::vector<Vec2>& p, const std::string& what) {
  const int n = static_cast<int>(p.size());
  auto fail = [&](const std::string& why) {
    throw std::invalid_argument(what + ": " + why);
  };
  if (n < 3) fail("a polygon needs at least 3 corners, found " + std::to_string(n));
  for (int k = 0; k < n; ++k) {
    if (!std::isfinite(p[k].x()) || !std::isfinite(p[k].y()))
      fail("corner " + std::to_string(k) + " is not a finite number");
  }
  double scale = 0.0;
  for (const Vec2& c : p) scale = std::max(scale, (c - p[0]).norm());
  // Repeated corners first: a repeated corner also makes a straight "turn",
  // which would otherwise be reported in its place.
  for (int k = 0; k < n; ++k) {
    const Vec2& a = p[k];
    const Vec2& b = p[(k + 1) % n];
    if ((b - a).norm() <= 1e-12 * scale) {
      std::ostringstream os;
      os << "corners " << k << " and " << (k + 1) % n << " coincide at (" << a.x() << ", "
         << a.y() << "); expected distinct corners";
      fail(os.str());
    }
  }
  // Listed clockwise as a whole (negative signed area), before any single
  // corner is blamed.
  {
    double twice = 0.0;
    for (int k = 0; k < n; ++k) twice += cross(p[k] - p[0], p[(k + 1) % n] - p[0]);
    if (twice < 0.0)
      fail("the corners are listed clockwise (negative signed area); expected counter-clockwise");
  }
  for (int k = 0; k < n; ++k) {
    const Vec2& a = p[k];
    const Vec2& b = p[(k + 1) % n];
    const Vec2& c = p[(k + 2) % n];
    const double turn = cross(b - a, c - b);
    if (turn <= 0.0) {
      std::ostringstream os;
      os << "the turn at corner " << (k + 1) % n << " (" << b.x() << ", " << b.y() << ") is "
         << (turn < 0 ? "clockwise (the polygon is not convex)" : "straight")
         << "; expected a strictly convex polygon with counter-clockwise corners";
      fail(os.str());
    }
  }
  // Every turn to the left but winding more than once (a star polygon).
  double total_turn = 0.0;
  for (int k = 0; k < n; ++k) {
    const Vec2 e0 = p[(k + 1) % n] - p[k];
    const Vec2 e1 = p[(k + 2) % n] - p[(k + 1) % n];
    total_turn += std::atan2(cross(e0, e1), e0.dot(e1));
  }
  if (total_turn > 2.0 * M_PI * 1.5)
    fail("the corners wind around more than once; expected a simple convex polygon");
}

std::vector<Vec2> regular_polygon(int n, double r, double phase) {
  if (n < 3) throw std::invalid_argument("regular_polygon: n must be at least 3, got " + std::to_string(n));
  if (!(r > 0.0))
    throw std::invalid_argument("regular_polygon: radius " + std::to_string(r) + " m; expected a positive radius");
  std::vector<Vec2> p(n);
  for (int k = 0; k < n; ++k) {
    const double a = phase + 2.0 * M_PI * k / n;
    p[k] = Vec2(r * std::cos(a), r * std::sin(a));
  }
  return p;
}

}  // namespace polygran
