#include "geometry/overlap.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>

namespace polygran {

void polar_angles(const Vec2* corners, int n, const Vec2& centre, double* angles) {
  for (int k = 0; k < n; ++k) {
    const Vec2 d = corners[k] - centre;
    double a = std::atan2(d.y(), d.x());
    if (k > 0)
      while (a < angles[k - 1]) a += 2.0 * M_PI;
    angles[k] = a;
  }
}

namespace {

constexpr double kTwoPi = 2.0 * M_PI;

// A contiguous run of a polygon's edges: edges first, first+1, ..., first+count-1
// (modulo n); the corners first .. first+count belong to it.
struct EdgeWindow {
  int first = 0;
  int count = 0;
};

// The edges of `p` that can touch the disk (c, r). Every point of p inside
// that disk has a polar angle (about p.centre) within the cone the disk
// subtends; the corners of a convex polygon are ordered by polar angle about
// an interior point, so the edges spanning that cone form one window, found by
// binary search in the polar-angle table.
EdgeWindow facing_edges(const PolygonView& p, const Vec2& c, double r) {
  const Vec2 d = c - p.centre;
  const double dist = d.norm();
  if (dist <= r) return {0, p.n};  // the disk covers p's centre: all edges
  const double half_cone = std::asin(r / dist);
  const double a0 = p.polar_angle[0];
  const double* begin = p.polar_angle;
  const double* end = p.polar_angle + p.n;
  double lo = std::atan2(d.y(), d.x()) - p.rotation - half_cone;
  lo = a0 + std::fmod(std::fmod(lo - a0, kTwoPi) + kTwoPi, kTwoPi);  // into [a0, a0 + 2pi)
  const double hi = lo + 2.0 * half_cone;
  // Last corner at or before lo: the edge leaving it enters the cone.
  const int first = static_cast<int>(std::upper_bound(begin, end, lo) - begin) - 1;
  // First corner at or after hi, counted past n when the cone wraps.
  const int last = hi < a0 + kTwoPi
                       ? static_cast<int>(std::lower_bound(begin, end, hi) - begin)
                       : p.n + static_cast<int>(std::lower_bound(begin, end, hi - kTwoPi) - begin);
  return {first, std::min(last - first, p.n)};
}

inline int wrap(int k, int n) { return k >= n ? k - n : k; }

// True if x is inside or on the boundary of the half-planes of p's edges in w.
// By convexity this equals "x in p" for any x in the other polygon's disk,
// provided the two polygons intersect (see overlap() below).
bool inside_window(const PolygonView& p, const EdgeWindow& w, const Vec2& x) {
  for (int e = 0; e < w.count; ++e) {
    const int k = wrap(w.first + e, p.n);
    const Vec2& a = p.corners[k];
    const Vec2& b = p.corners[wrap(k + 1, p.n)];
    if (cross(b - a, x - a) < 0.0) return false;
  }
  return true;
}

bool inside_all(const PolygonView& p, const Vec2& x) { return inside_window(p, {0, p.n}, x); }

// Distance from x to the nearest edge of p in window w.
double distance_to_outline(const PolygonView& p, const EdgeWindow& w, const Vec2& x) {
  double best = INFINITY;
  for (int e = 0; e < w.count; ++e) {
    const int k = wrap(w.first + e, p.n);
    const Vec2& a = p.corners[k];
    const Vec2 ab = p.corners[wrap(k + 1, p.n)] - a;
    const double t = std::clamp((x - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (a + t * ab - x).norm());
  }
  return best;
}

enum class Side : unsigned char { i, j, both };

// A position on the boundary of the overlap polygon: edge index and the
// fraction of the way along it.
struct BoundaryPosition {
  int edge;
  double fraction;
};

// Largest number of points the overlap polygon can have: the corners of both
// polygons plus their crossings.
constexpr int kMaxOverlapPoints = 4 * kMaxCorners;

}  // namespace

Overlap overlap(const PolygonView& pi, const PolygonView& pj) {
  Overlap out;
  const EdgeWindow wi = facing_edges(pi, pj.centre, pj.radius);
  const EdgeWindow wj = facing_edges(pj, pi.centre, pi.radius);

  std::array<Vec2, kMaxOverlapPoints> pts;
  int count = 0;

  // Crossings of the outlines. Every crossing lies in both polygons, hence in
  // both bounding disks, hence on edges of both windows.
  int crossings = 0;
  for (int ei = 0; ei < wi.count; ++ei) {
    const int a = wrap(wi.first + ei, pi.n);
    const Vec2& p = pi.corners[a];
    const Vec2 r = pi.corners[wrap(a + 1, pi.n)] - p;
    for (int ej = 0; ej < wj.count; ++ej) {
      const int b = wrap(wj.first + ej, pj.n);
      const Vec2& q = pj.corners[b];
      const Vec2 s = pj.corners[wrap(b + 1, pj.n)] - q;
      const double denom = cross(r, s);
      if (denom == 0.0) continue;  // parallel: shared segments appear as corners inside
      const Vec2 qp = q - p;
      const double t = cross(qp, s) / denom;
      const double u = cross(qp, r) / denom;
      if (t < 0.0 || t > 1.0 || u < 0.0 || u > 1.0) continue;
      pts[count++] = p + t * r;
      ++crossings;
    }
  }

  const double centre_distance = (pj.centre - pi.centre).norm();
  if (crossings == 0) {
    // No crossing: disjoint, or one polygon inside the other. Containment
    // needs the inner centre inside the outer bounding circle.
    if (centre_distance < std::max(pi.radius, pj.radius) &&
        (inside_all(pj, pi.corners[0]) || inside_all(pi, pj.corners[0])))
      out.status = OverlapStatus::contained;
    return out;
  }

  // The polygons intersect, so an edge of j outside window wj cannot cut
  // polygon i (its segment lies outside i's disk) and its half-plane contains
  // the whole overlap: testing the window's half-planes is testing "in j".
  for (int e = 0; e <= wi.count && e < pi.n; ++e) {
    const Vec2& x = pi.corners[wrap(wi.first + e, pi.n)];
    if (inside_window(pj, wj, x)) pts[count++] = x;
  }
  for (int e = 0; e <= wj.count && e < pj.n; ++e) {
    const Vec2& x = pj.corners[wrap(wj.first + e, pj.n)];
    if (inside_window(pi, wi, x)) pts[count++] = x;
  }

  // The overlap polygon is convex: order its points by angle about their mean.
  Vec2 mean = Vec2::Zero();
  for (int k = 0; k < count; ++k) mean += pts[k];
  mean /= count;
  std::array<double, kMaxOverlapPoints> angle;
  std::array<int, kMaxOverlapPoints> order;
  for (int k = 0; k < count; ++k) {
    const Vec2 d = pts[k] - mean;
    angle[k] = std::atan2(d.y(), d.x());
    order[k] = k;
  }
  std::sort(order.begin(), order.begin() + count,
            [&](int a, int b) { return angle[a] < angle[b]; });
  std::array<Vec2, kMaxOverlapPoints> o;  // overlap polygon, counter-clockwise
  for (int k = 0; k < count; ++k) o[k] = pts[order[k]];

  // Area and centroid (shoelace about the mean, for accuracy).
  double twice_area = 0.0;
  Vec2 moment = Vec2::Zero();
  for (int k = 0; k < count; ++k) {
    const Vec2 a = o[k] - mean;
    const Vec2 b = o[(k + 1) % count] - mean;
    const double c = cross(a, b);
    twice_area += c;
    moment += c * (a + b);
  }
  const double area = 0.5 * twice_area;
  // Below this the polygons only touch (a corner on an edge, collinear edges):
  // the area is rounding noise of the shoelace sum, not an overlap.
  const double scale = pi.radius + pj.radius;
  if (!(area > 1e-15 * scale * scale)) return out;
  out.overlap_area = area;
  out.overlap_centroid = mean + moment / (6.0 * area);

  // Which outline each edge of O lies on; shared where both do (collinear).
  const double tol = 1e-11 * scale;
  std::array<Side, kMaxOverlapPoints> side;
  std::array<double, kMaxOverlapPoints> length;
  for (int k = 0; k < count; ++k) {
    const Vec2& a = o[k];
    const Vec2& b = o[(k + 1) % count];
    const Vec2 mid = 0.5 * (a + b);
    const bool on_i = distance_to_outline(pi, wi, mid) <= tol;
    const bool on_j = distance_to_outline(pj, wj, mid) <= tol;
    assert(on_i || on_j);
    side[k] = on_i && !on_j ? Side::i : (on_j && !on_i ? Side::j : Side::both);
    length[k] = (b - a).norm();
  }

  // Walk the boundary from an edge that lies on one outline only; every
  // switch between outlines is a crossing point, placed at the middle of any
  // shared stretch between the two chains.
  int start = -1;
  for (int k = 0; k < count; ++k)
    if (side[k] != Side::both) { start = k; break; }
  if (start < 0) {
    // Every edge lies on both outlines: either a sliver thinner than the
    // tolerance between two coincident edges (the polygons only touch), or
    // two identical polygons (one inside the other).
    double perimeter = 0.0;
    for (int k = 0; k < count; ++k) perimeter += length[k];
    const bool sliver = area <= 2.0 * tol * perimeter;
    out = Overlap();
    out.status = sliver ? OverlapStatus::separate : OverlapStatus::contained;
    return out;
  }
  constexpr int kMaxCrossings = 2 * kMaxCorners;
  std::array<BoundaryPosition, kMaxCrossings> cross_at;
  std::array<Side, kMaxCrossings> chain_before;  // outline of the chain ending at the crossing
  int ncross = 0;
  Side current = side[start];
  int shared_first = -1;  // first edge of the current shared stretch
  double shared_length = 0.0;
  for (int step = 1; step <= count; ++step) {
    const int k = (start + step) % count;
    if (side[k] == Side::both) {
      if (shared_first < 0) shared_first = k;
      shared_length += length[k];
      continue;
    }
    if (side[k] != current) {
      BoundaryPosition pos{k, 0.0};
      if (shared_first >= 0) {  // the middle of the shared stretch
        double remaining = 0.5 * shared_length;
        int e = shared_first;
        while (remaining > length[e] && e != k) {
          remaining -= length[e];
          e = (e + 1) % count;
        }
        pos = {e, length[e] > 0.0 ? remaining / length[e] : 0.0};
      }
      cross_at[ncross] = pos;
      chain_before[ncross] = current;
      ++ncross;
      current = side[k];
    }
    shared_first = -1;
    shared_length = 0.0;
  }
  if (ncross < 2) {  // O's outline is one polygon's own: it lies inside the other
    out = Overlap();
    out.status = OverlapStatus::contained;
    return out;
  }
  // The walk ends on the starting edge, so the crossings come in order and
  // the chain before crossing 0 is the last chain walked.
  auto point_at = [&](const BoundaryPosition& p) {
    const Vec2& a = o[p.edge];
    const Vec2& b = o[(p.edge + 1) % count];
    return Vec2(a + p.fraction * (b - a));
  };

  Vec2 weighted_normal = Vec2::Zero();
  Vec2 weighted_point = Vec2::Zero();
  Vec2 midpoint_sum = Vec2::Zero();
  double weight_sum = 0.0, chord_sum = 0.0;
  for (int m = 0; m < ncross; ++m) {
    const BoundaryPosition from = cross_at[m];
    const BoundaryPosition to = cross_at[(m + 1) % ncross];
    const Vec2 c0 = point_at(from);
    const Vec2 c1 = point_at(to);
    // Cap area: the chain from c0 to c1 along O, closed by the chord.
    double cap_twice = 0.0;
    Vec2 prev = c0;
    const int between = (to.edge - from.edge + count) % count;  // corners of O passed
    for (int v = 1; v <= between; ++v) {
      const Vec2& x = o[(from.edge + v) % count];
      cap_twice += cross(prev - c0, x - c0);
      prev = x;
    }
    cap_twice += cross(prev - c0, c1 - c0);
    const double cap = 0.5 * std::abs(cap_twice);
    const Vec2 t = c1 - c0;
    const double chord = t.norm();
    // The chain between crossing m and m+1 is the one that ends at m+1.
    const Side chain = chain_before[(m + 1) % ncross];
    Vec2 n = chain == Side::i ? Vec2(t.y(), -t.x()) : Vec2(-t.y(), t.x());
    if (chord > 0.0) n /= chord;
    weighted_normal += cap * n;
    weighted_point += cap * 0.5 * (c0 + c1);
    midpoint_sum += 0.5 * (c0 + c1);
    weight_sum += cap;
    chord_sum += chord;
  }

  out.status = OverlapStatus::overlapping;
  out.crossing_count = ncross;
  out.contact_length = 0.5 * chord_sum;
  const double wn = weighted_normal.norm();
  if (wn > 0.0 && weight_sum > 0.0) {
    out.normal = weighted_normal / wn;
    out.contact_point = weighted_point / weight_sum;
  } else {
    out.normal = (pj.centre - pi.centre) / centre_distance;
    out.contact_point = midpoint_sum / ncross;
  }
  const Vec2 half = 0.5 * out.contact_length * perp(out.normal);
  out.s1 = out.contact_point - half;
  out.s2 = out.contact_point + half;
  return out;
}

}  // namespace polygran
