#include "geometry_support.h"

#include <CGAL/Boolean_set_operations_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_with_holes_2.h>

#include <cmath>
#include <cstdio>
#include <iterator>
#include <list>
#include <sstream>
#include <stdexcept>

#include "geometry/polygon.h"

namespace polygran::test {

namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;
using Point = K::Point_2;
using CgalPolygon = CGAL::Polygon_2<K>;
using CgalPolygonWithHoles = CGAL::Polygon_with_holes_2<K>;

CgalPolygon to_cgal(const Shape& s) {
  CgalPolygon p;
  for (const Vec2& c : s.world) p.push_back(Point(c.x(), c.y()));
  return p;
}

// CGAL::to_double of a lazy exact number only guarantees a relative precision
// of 1e-5 (it rounds the interval approximation when that is narrow enough):
// convert the exact value instead.
double to_double(const K::FT& x) { return CGAL::to_double(CGAL::exact(x)); }

Vec2 to_vec(const Point& p) { return Vec2(to_double(p.x()), to_double(p.y())); }

bool is_corner(const std::vector<Point>& corners, const Point& x) {
  for (const Point& c : corners)
    if (c == x) return true;
  return false;
}

// True if the segment (a, b) lies on an edge of the polygon `corners` (on the
// edge's line, which for a segment of the boundary of a subset of a convex
// polygon means on the edge itself).
bool on_outline(const std::vector<Point>& corners, const Point& a, const Point& b) {
  const std::size_t n = corners.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Point& p = corners[k];
    const Point& q = corners[(k + 1) % n];
    if (CGAL::orientation(p, q, a) == CGAL::COLLINEAR &&
        CGAL::orientation(p, q, b) == CGAL::COLLINEAR)
      return true;
  }
  return false;
}

enum class Side { i, j, both };

std::string fmt(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

}  // namespace

std::vector<Vec2> centred(const std::vector<Vec2>& corners) {
  const Vec2 c = mass_properties(corners, 1.0).centroid;
  std::vector<Vec2> out;
  out.reserve(corners.size());
  for (const Vec2& x : corners) out.push_back(x - c);
  return out;
}

Shape place(const std::vector<Vec2>& body, const Vec2& position, double rotation) {
  Shape s;
  s.body = centred(body);
  s.position = position;
  s.rotation = rotation;
  const int n = static_cast<int>(s.body.size());
  s.angles.resize(n);
  polar_angles(s.body.data(), n, Vec2::Zero(), s.angles.data());
  s.angle_step = uniform_angle_step(s.angles.data(), n);
  const double c = std::cos(rotation), sn = std::sin(rotation);
  for (const Vec2& b : s.body) {
    s.world.push_back(position + rotate(b, c, sn));
    s.radius = std::max(s.radius, b.norm());
  }
  return s;
}

Shape world_polygon(const std::vector<Vec2>& corners) {
  Shape s;
  s.position = mass_properties(corners, 1.0).centroid;
  s.world = corners;
  for (const Vec2& c : corners) {
    s.body.push_back(c - s.position);
    s.radius = std::max(s.radius, (c - s.position).norm());
  }
  s.angles.resize(corners.size());
  polar_angles(corners.data(), static_cast<int>(corners.size()), s.position, s.angles.data());
  s.angle_step = uniform_angle_step(s.angles.data(), static_cast<int>(corners.size()));
  return s;
}

std::string describe(const Shape& s) {
  std::ostringstream os;
  os << "{n = " << s.world.size() << ", position = (" << fmt(s.position.x()) << ", "
     << fmt(s.position.y()) << "), rotation = " << fmt(s.rotation) << ", radius = " << fmt(s.radius)
     << ", world corners = [";
  for (std::size_t k = 0; k < s.world.size(); ++k)
    os << (k ? ", " : "") << "(" << fmt(s.world[k].x()) << ", " << fmt(s.world[k].y()) << ")";
  os << "]}";
  return os.str();
}

std::string describe(const Overlap& o) {
  std::ostringstream os;
  const char* st = o.status == OverlapStatus::separate      ? "separate"
                   : o.status == OverlapStatus::overlapping ? "overlapping"
                                                            : "contained";
  os << "{status = " << st << ", area = " << fmt(o.overlap_area)
     << ", crossings = " << o.crossing_count << ", s1 = (" << fmt(o.s1.x()) << ", "
     << fmt(o.s1.y()) << "), s2 = (" << fmt(o.s2.x()) << ", " << fmt(o.s2.y())
     << "), length = " << fmt(o.contact_length) << ", normal = (" << fmt(o.normal.x()) << ", "
     << fmt(o.normal.y()) << "), point = (" << fmt(o.contact_point.x()) << ", "
     << fmt(o.contact_point.y()) << ")}";
  return os.str();
}

ExactOverlap exact_overlap(const Shape& si, const Shape& sj) {
  ExactOverlap e;
  const CgalPolygon pi = to_cgal(si), pj = to_cgal(sj);
  if (!pi.is_simple() || !pi.is_convex() || pi.orientation() != CGAL::COUNTERCLOCKWISE ||
      !pj.is_simple() || !pj.is_convex() || pj.orientation() != CGAL::COUNTERCLOCKWISE)
    throw std::logic_error("exact_overlap: the inputs must be convex and counter-clockwise");
  std::list<CgalPolygonWithHoles> result;
  CGAL::intersection(pi, pj, std::back_inserter(result));
  if (result.empty()) return e;
  if (result.size() != 1 || result.front().number_of_holes() != 0)
    throw std::logic_error("exact_overlap: the intersection of convex polygons must be one polygon");
  const CgalPolygon& o = result.front().outer_boundary();
  std::vector<Point> v(o.vertices_begin(), o.vertices_end());
  const int count = static_cast<int>(v.size());
  const K::FT area = o.area();
  if (area <= 0) return e;
  e.empty = false;
  e.area = to_double(area);
  {
    K::FT cx = 0, cy = 0;
    for (int k = 0; k < count; ++k) {
      const Point& a = v[k];
      const Point& b = v[(k + 1) % count];
      const K::FT c = a.x() * b.y() - a.y() * b.x();
      cx += c * (a.x() + b.x());
      cy += c * (a.y() + b.y());
    }
    e.centroid = Vec2(to_double(cx / (6 * area)), to_double(cy / (6 * area)));
  }
  for (const Point& x : v) e.boundary.push_back(to_vec(x));
  for (int k = 0; k < count; ++k) e.perimeter += (e.boundary[(k + 1) % count] - e.boundary[k]).norm();

  const std::vector<Point> ci(pi.vertices_begin(), pi.vertices_end());
  const std::vector<Point> cj(pj.vertices_begin(), pj.vertices_end());
  std::vector<Side> side(count);
  for (int k = 0; k < count; ++k) {
    const Point& a = v[k];
    const Point& b = v[(k + 1) % count];
    const bool on_i = on_outline(ci, a, b), on_j = on_outline(cj, a, b);
    if (!on_i && !on_j) throw std::logic_error("exact_overlap: an edge on neither outline");
    side[k] = on_i && on_j ? Side::both : (on_i ? Side::i : Side::j);
  }
  int start = -1;
  for (int k = 0; k < count; ++k)
    if (side[k] != Side::both) {
      start = k;
      break;
    }
  if (start < 0) {  // the polygons coincide
    e.contained = true;
    return e;
  }

  // Walk the boundary: a crossing wherever the outline switches, at the
  // middle of a shared stretch between the two chains.
  struct Crossing {
    int edge;       // the crossing lies on edge `edge` of O ...
    Point point;    // ... here
    Side before;    // outline of the chain ending at the crossing
  };
  std::vector<Crossing> crossings;
  Side current = side[start];
  int shared_first = -1, shared_count = 0;
  for (int step = 1; step <= count; ++step) {
    const int k = (start + step) % count;
    if (side[k] == Side::both) {
      if (shared_first < 0) shared_first = k;
      ++shared_count;
      continue;
    }
    if (side[k] != current) {
      Crossing c{k, v[k], current};
      if (shared_first >= 0) {
        if (shared_count == 1) {
          c.edge = shared_first;
          c.point = CGAL::midpoint(v[shared_first], v[(shared_first + 1) % count]);
        } else {  // several shared edges: the middle by arc length
          std::vector<double> len(shared_count);
          double total = 0.0;
          for (int s = 0; s < shared_count; ++s) {
            const int ed = (shared_first + s) % count;
            len[s] = std::sqrt(to_double(CGAL::squared_distance(v[ed], v[(ed + 1) % count])));
            total += len[s];
          }
          double remaining = 0.5 * total;
          int s = 0;
          while (s + 1 < shared_count && remaining > len[s]) remaining -= len[s++];
          const int ed = (shared_first + s) % count;
          const double f = len[s] > 0 ? remaining / len[s] : 0.0;
          c.edge = ed;
          c.point = v[ed] + (v[(ed + 1) % count] - v[ed]) * K::FT(f);
        }
        e.general_position = false;
      }
      if (is_corner(ci, c.point) || is_corner(cj, c.point)) e.general_position = false;
      crossings.push_back(c);
      current = side[k];
    }
    shared_first = -1;
    shared_count = 0;
  }
  if (crossings.size() < 2) {  // O is one polygon's own outline
    e.contained = true;
    return e;
  }
  // Crossings in boundary order starting from the lowest edge index.
  const int nc = static_cast<int>(crossings.size());
  for (const Crossing& c : crossings) e.crossings.push_back(to_vec(c.point));
  // A crossing vertex of O is one that is a corner of neither polygon. In
  // general position these are exactly the crossings found by the walk.
  int vertex_crossings = 0;
  for (int k = 0; k < count; ++k) {
    if (is_corner(ci, v[k]) || is_corner(cj, v[k])) continue;
    ++vertex_crossings;
    const Vec2 a = e.boundary[k] - e.boundary[(k + count - 1) % count];
    const Vec2 b = e.boundary[(k + 1) % count] - e.boundary[k];
    e.min_crossing_sine = std::min(e.min_crossing_sine, std::abs(cross(a, b)) / (a.norm() * b.norm()));
  }
  if (vertex_crossings != nc) e.general_position = false;

  // The caps and overlap.h's area-weighted rule.
  Vec2 weighted_normal = Vec2::Zero(), weighted_point = Vec2::Zero(), midpoint_sum = Vec2::Zero();
  double chord_sum = 0.0;
  bool all_caps_zero = true;
  for (int m = 0; m < nc; ++m) {
    const Crossing& from = crossings[m];
    const Crossing& to = crossings[(m + 1) % nc];
    std::vector<Point> cap{from.point};
    int k = (from.edge + 1) % count;
    // Corners of O strictly after `from` up to and including to.edge's start.
    const int passed = (to.edge - from.edge + count) % count;
    for (int s = 0; s < passed; ++s, k = (k + 1) % count) cap.push_back(v[k]);
    cap.push_back(to.point);
    K::FT twice = 0;
    for (std::size_t s = 1; s + 1 < cap.size(); ++s) {
      const auto a = cap[s] - cap[0], b = cap[s + 1] - cap[0];
      twice += a.x() * b.y() - a.y() * b.x();
    }
    if (twice != 0) all_caps_zero = false;
    const double a_m = std::abs(to_double(twice)) / 2;
    const Vec2 c0 = to_vec(from.point), c1 = to_vec(to.point);
    const Vec2 t = to_vec(Point(0, 0) + (to.point - from.point));
    const double chord = t.norm();
    Vec2 n = to.before == Side::i ? Vec2(t.y(), -t.x()) : Vec2(-t.y(), t.x());
    if (chord > 0) n /= chord;
    weighted_normal += a_m * n;
    weighted_point += a_m * 0.5 * (c0 + c1);
    midpoint_sum += 0.5 * (c0 + c1);
    e.cap_sum += a_m;
    e.caps.push_back(a_m);
    e.chords.push_back(chord);
    chord_sum += chord;
  }
  e.cap_vector_norm = weighted_normal.norm();
  e.contact_length = 0.5 * chord_sum;
  if (!all_caps_zero) {
    e.normal = weighted_normal / e.cap_vector_norm;
    e.contact_point = weighted_point / e.cap_sum;
  } else {
    const Vec2 d = sj.position - si.position;
    e.normal = d / d.norm();
    e.contact_point = midpoint_sum / nc;
  }
  return e;
}

double touching_distance(const Shape& i, const std::vector<Vec2>& j_body, double j_rotation,
                         const Vec2& u) {
  const double c = std::cos(j_rotation), s = std::sin(j_rotation);
  std::vector<Vec2> p, q;  // i about its centre; -j about its centre
  for (const Vec2& x : i.world) p.push_back(x - i.position);
  for (const Vec2& b : centred(j_body)) q.push_back(-rotate(b, c, s));
  auto support = [](const std::vector<Vec2>& pts, const Vec2& nu) {
    double h = -INFINITY;
    for (const Vec2& x : pts) h = std::max(h, x.dot(nu));
    return h;
  };
  // The Minkowski sum p + q is convex and contains the origin; its edges'
  // outward normals are those of p and of q. The ray along u leaves it at the
  // smallest h(nu) / (nu . u) over the normals facing u.
  double best = INFINITY;
  for (const std::vector<Vec2>* poly : {&p, &q}) {
    const std::size_t n = poly->size();
    for (std::size_t k = 0; k < n; ++k) {
      const Vec2 edge = (*poly)[(k + 1) % n] - (*poly)[k];
      const Vec2 nu = Vec2(edge.y(), -edge.x()).normalized();
      const double facing = nu.dot(u);
      if (facing <= 0.0) continue;
      best = std::min(best, (support(p, nu) + support(q, nu)) / facing);
    }
  }
  return best;
}

}  // namespace polygran::test
