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
  // Fan of triangles (0, p_k, p_k+1) about the frame origin; the second
  // moment of each triangle about the origin is (A/6)(|a|^2 + a.b + |b|^2).
  const int n = static_cast<int>(p.size());
  double area = 0.0, second_moment = 0.0;
  Vec2 first_moment = Vec2::Zero();
  for (int k = 0; k < n; ++k) {
    const Vec2& a = p[k];
    const Vec2& b = p[(k + 1) % n];
    const double tri = 0.5 * cross(a, b);
    area += tri;
    first_moment += tri * (a + b) / 3.0;
    second_moment += tri * (a.squaredNorm() + a.dot(b) + b.squaredNorm()) / 6.0;
  }
  MassProperties m;
  m.area = area;
  m.centroid = first_moment / area;
  m.mass = density * area;
  // Parallel-axis theorem moves the moment from the origin to the centroid.
  m.inertia = density * (second_moment - area * m.centroid.squaredNorm());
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
  for (int k = 0; k < n; ++k) {
    const Vec2& a = p[k];
    const Vec2& b = p[(k + 1) % n];
    const Vec2& c = p[(k + 2) % n];
    if ((b - a).norm() <= 1e-12 * scale) {
      std::ostringstream os;
      os << "corners " << k << " and " << (k + 1) % n << " coincide at (" << a.x() << ", "
         << a.y() << "); expected distinct corners";
      fail(os.str());
    }
    const double turn = cross(b - a, c - b);
    if (turn <= 0.0) {
      std::ostringstream os;
      os << "the turn at corner " << (k + 1) % n << " (" << b.x() << ", " << b.y() << ") is "
         << (turn < 0 ? "clockwise" : "straight")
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
  if (!(r > 0.0)) throw std::invalid_argument("regular_polygon: radius must be positive");
  std::vector<Vec2> p(n);
  for (int k = 0; k < n; ++k) {
    const double a = phase + 2.0 * M_PI * k / n;
    p[k] = Vec2(r * std::cos(a), r * std::sin(a));
  }
  return p;
}

}  // namespace polygran
