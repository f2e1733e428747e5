#include "geometry/overlap.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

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

double uniform_angle_step(const double* angles, int n) {
  const double step = 2.0 * M_PI / n;
  for (int k = 1; k < n; ++k)
    if (!(std::abs(angles[k] - angles[0] - k * step) <= 1e-9)) return 0.0;
  return step;
}

namespace {

constexpr double kTwoPi = 2.0 * M_PI;
constexpr double kEps = std::numeric_limits<double>::epsilon();

// The bounding radius enlarged by the rounding of the world corners
// (position + R * body is rounded at the scale of the position), so that every
// corner is inside its padded disk.
inline double padded_radius(const PolygonView& p) {
  return p.radius * (1.0 + 1e-9) + 8.0 * kEps * (std::abs(p.centre.x()) + std::abs(p.centre.y()));
}

// A contiguous run of a polygon's edges: edges first, first+1, ...,
// first+count-1 (modulo n); the corners first .. first+count belong to it.
// `full` means all n edges (count == n, first == 0).
// The functions returning one are forced inline: returned through the stack,
// its fields were stored one by one and loaded back as one word, a failed
// store-to-load forwarding that cost a quarter of lens_window's time.
struct EdgeWindow {
  int first = 0;
  int count = 0;
  bool full = false;
};

// A rough atan2 (error below 0.004 rad), only to guess where a binary search
// should start: every decision below is then made exactly.
inline double rough_atan2(double y, double x) {
  const double ax = std::abs(x), ay = std::abs(y);
  const double mx = std::max(ax, ay);
  if (mx == 0.0) return 0.0;
  const double z = std::min(ax, ay) / mx;
  double a = z * (0.25 * M_PI + 0.273 * (1.0 - z));
  if (ay > ax) a = 0.5 * M_PI - a;
  if (x < 0.0) a = M_PI - a;
  return y < 0.0 ? -a : a;
}

// lens_window for a polygon whose corners advance in equal polar-angle steps
// (a regular polygon): corner k lies at the world polar angle
// polar_angle[0] + rotation + k step, and edge k spans the polar angles of its
// two corners (the centre is inside), so the edges meeting the cone of
// half-angle a about u are those from floor((alpha - a) / step) to
// ceil((alpha + a) / step) - 1, alpha the polar angle of u. `direction` is
// alpha from rough_atan2 (largest error 0.0038 rad on a scan of 2e7 angles);
// up to 45 degrees a = asin s is bounded from above by s (1 + 0.2215 s^2),
// without a division: asin(x) / x has a Taylor series in x^2 with positive
// coefficients, so it is convex in x^2 and lies below its chord from x = 0
// (value 1) to x^2 = 1/2 (value pi / (2 sqrt 2) = 1 + 0.22144 / 2). Beyond 45
// degrees a is bounded by rough_atan2 plus its error. The cone is widened by
// kSlack against the error of alpha and the rounding of the world corners,
// so the window may hold an edge more than needed, never one less; the
// slack also covers the rounding of (c, s) itself (some 1e-16 rad), which
// the table search of other polygons is widened against instead (cone_window).
// (c, s): cosine and sine of the half-angle, c > 1e-6.
inline __attribute__((always_inline)) EdgeWindow regular_window(const PolygonView& p,
                                                                double direction, double c,
                                                                double s) {
  constexpr double kSlack = 0.01;  // rad
  constexpr double kInvTwoPi = 1.0 / kTwoPi;
  const int n = p.n;
  const double half = (s <= c ? s * (1.0 + 0.2215 * s * s) : rough_atan2(s, c) + kSlack) + kSlack;
  // Into [0, 2 pi): truncation, then a turn added to what is negative.
  double alpha = direction - p.rotation - p.polar_angle[0];
  alpha -= kTwoPi * static_cast<double>(static_cast<long long>(alpha * kInvTwoPi));
  alpha += alpha < 0.0 ? kTwoPi : 0.0;
  const double corners_per_radian = n * kInvTwoPi;
  const double lo = (alpha - half) * corners_per_radian, hi = (alpha + half) * corners_per_radian;
  // floor(lo) and ceil(hi) by truncating positive numbers: the half-angle is
  // below 90 degrees + slack and alpha below 2 pi, so -n < lo < n, hi < 2 n.
  const int first = static_cast<int>(lo + n) - n, last = 2 * n - static_cast<int>(2 * n - hi);
  if (last - first >= n) return {0, n, true};
  return {first < 0 ? first + n : first, last - first, false};
}

// The edges of p that meet the cone of half-angle a about the unit vector u
// at p's centre, given c = cos a and s = sin a, or the whole polygon for a
// cone of half the plane or more. The corners of a convex polygon are ordered by polar
// angle about an interior point, so the edges spanning the cone form one
// window: for a regular polygon it follows in closed form (regular_window);
// otherwise the polar-angle table locates its first corner in O(log n), a
// scan its last. No exact trigonometry: the cone's edges are the rotations of
// u by -a and +a, built from cos a and sin a, and every decision is a cross
// product of the world corners; the table (searched with a rough angle) only
// says where to look, so the window is exact even if the table were stale.
// `direction`: the polar angle of u from rough_atan2 (used for regular
// polygons only).
inline __attribute__((always_inline)) EdgeWindow cone_window(const PolygonView& p, const Vec2& u,
                                                             double direction, double c,
                                                             double s) {
  const int n = p.n;
  if (!(c > 1e-6)) return {0, n, true};
  // (The closed form reduces the rotation by truncation to an integer.)
  if (p.angle_step > 0.0 && std::abs(p.rotation) < 1e15) return regular_window(p, direction, c, s);
  // The cone widened by 1e-9 rad against rounding (a first-order rotation):
  // the search below decides by exact cross products, with no slack of its own.
  constexpr double kPad = 1e-9;
  const double cw = c - kPad * s, sw = s + kPad * c;
  if (!(cw > 1e-6)) return {0, n, true};
  const Vec2 lo(cw * u.x() + sw * u.y(), cw * u.y() - sw * u.x());  // u turned by -a
  const Vec2 hi(cw * u.x() - sw * u.y(), cw * u.y() + sw * u.x());  // u turned by +a
  const Vec2& centre = p.centre;
  const Vec2* corner = p.corners;
  // Angles counted counter-clockwise from corner 0's direction v0, in
  // [0, 2 pi): corner k comes no later than lo if it lies in an earlier
  // half-turn, or in the same one and turning from it to lo is counter-clockwise.
  const Vec2 v0 = corner[0] - centre;
  auto second_half = [&](const Vec2& v) {
    const double x = cross(v0, v);
    return x < 0.0 || (x == 0.0 && v0.dot(v) < 0.0);
  };
  const bool lo_second = second_half(lo);
  auto not_after_lo = [&](int k) {
    const Vec2 v = corner[k] - centre;
    const bool h = second_half(v);
    return h != lo_second ? !h : cross(v, lo) >= 0.0;
  };
  // Last corner at or before lo (corner 0, at angle 0, always is): guessed
  // from the table, then settled exactly.
  const double* table = p.polar_angle;
  int first = 0;
  double a = rough_atan2(lo.y(), lo.x()) - p.rotation - (table != nullptr ? table[0] : 0.0);
  if (table != nullptr && std::abs(a) < 1e15) {
    // Into [0, 2 pi) (truncation is cheaper than floor; the hint needs no care).
    a -= kTwoPi * static_cast<double>(static_cast<long long>(a / kTwoPi));
    if (a < 0.0) a += kTwoPi;
    first = std::max(0, static_cast<int>(std::upper_bound(table, table + n, table[0] + a) - table) - 1);
  }
  while (first > 0 && !not_after_lo(first)) --first;
  while (first + 1 < n && not_after_lo(first + 1)) ++first;
  // First corner at or after hi: the corners after `first` strictly inside
  // the cone (between lo and hi, less than half a turn apart) are skipped.
  int last = first + 1;
  for (int k = last < n ? last : 0; last < first + n; ++last) {
    const Vec2 v = corner[k] - centre;
    if (!(cross(lo, v) > 0.0 && cross(v, hi) > 0.0)) break;
    if (++k == n) k = 0;
  }
  if (last - first >= n) return {0, n, true};
  return {first, last - first, false};
}

// The edges of p that can meet the lens D_p ∩ D_o of p's (padded) bounding
// disk and the other polygon's, whose centre lies at distance `dist` in the
// direction of the unit vector `u` from p's centre. The overlap lies in the
// lens, the lens in the cone it subtends at p's centre.
//
// The cone's half-angle a: if the tangent point of the other circle seen from
// p's centre lies inside D_p, the lens reaches it (sin a = ro / dist); else the
// lens is widest, as seen from p's centre, at the intersection points of the
// two circles (law of cosines). For a shallow contact this is a sliver of
// ~sqrt(depth / r) radians instead of the ~60 degrees of the whole other disk.
// When p's centre lies in the other disk (a particle on a long wall) the lens
// holds it and the window is the whole polygon: facing_window then narrows it.
// `heron` is what both windows share (see overlap()): sqrt of
// (rp + ro - dist)(dist + ro - rp)(dist + rp - ro)(dist + rp + ro), four times
// the area of the triangle of the two centres and an intersection point, so
// that sin a = heron / (2 dist rp).
inline __attribute__((always_inline)) EdgeWindow lens_window(const PolygonView& p, const Vec2& u,
                                                             double direction, double dist,
                                                             double rp, double ro, double heron) {
  if (dist <= ro) return {0, p.n, true};  // p's centre is in the lens: all edges
  double c, s;
  if (dist * dist - ro * ro <= rp * rp) {
    s = ro / dist;
    c = std::sqrt((1.0 - s) * (1.0 + s));
  } else {
    // 1 - cos a as a product of differences, free of cancellation.
    const double inv_two = 0.5 / (dist * rp);
    c = 1.0 - (ro - dist + rp) * (ro + dist - rp) * inv_two;
    s = heron * inv_two;
  }
  return cone_window(p, u, direction, c, s);
}

// The point of the segment from a to a + ab nearest to x.
inline Vec2 nearest_on_segment(const Vec2& a, const Vec2& ab, const Vec2& x) {
  const double t = std::clamp((x - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return a + t * ab;
}

// The edges of p that can meet the other polygon o, from o's outline rather
// than its bounding circle: for the whole-polygon windows of lens_window,
// where o is much larger than p (a wall, a floor). If p's centre x lies
// outside o, let q be the point of o nearest to x: o lies in the half-plane
// beyond the line through q perpendicular to q - x (o is convex), so the
// overlap lies in the segment of p's disk beyond that line, at distance at
// least |q - x| from x along u = (q - x) / |q - x|: in the cone of half-angle
// a, cos a = |q - x| / rp, about u. The distance is shortened by a margin
// far above the rounding of q (so the cone is never too narrow). A particle
// resting on a floor then tests two or three of its edges, not all of them.
EdgeWindow facing_window(const PolygonView& p, const PolygonView& o, double rp) {
  const EdgeWindow all{0, p.n, true};
  const Vec2& x = p.centre;
  bool outside = false;
  double best = INFINITY;
  Vec2 q = Vec2::Zero();
  for (int k = 0; k < o.n; ++k) {
    const Vec2& a = o.corners[k];
    const Vec2 ab = o.corners[k + 1 == o.n ? 0 : k + 1] - a;
    if (cross(ab, x - a) < 0.0) outside = true;  // x beyond edge k's line
    const Vec2 y = nearest_on_segment(a, ab, x);
    const double d2 = (y - x).squaredNorm();
    if (d2 < best) {
      best = d2;
      q = y;
    }
  }
  if (!outside) return all;
  const double margin = 1e-9 * rp + 64.0 * kEps * (std::abs(x.x()) + std::abs(x.y()) + o.radius);
  const double dq = std::sqrt(best);
  const double reach = dq - margin;
  if (!(reach > 0.0)) return all;
  const Vec2 u = (q - x) / dq;
  const double c = std::min(1.0, reach / rp);
  const double s = std::sqrt((1.0 - c) * (1.0 + c));
  return cone_window(p, u, rough_atan2(u.y(), u.x()), c, s);
}

// The window's corners relative to `origin` (local coordinates keep the
// rounding at the scale of the contact, not of the world position):
// corner[0 .. count], with corner[count] = corner[0] for a full window; its
// edges edge[e] = corner[e + 1] - corner[e] and their tolerances
// edge_tol[e] = tol2 |edge[e]|^2, in the same pass.
inline void load_window(const PolygonView& p, const EdgeWindow& w, const Vec2& origin, double tol2,
                        Vec2* corner, Vec2* edge, double* edge_tol) {
  int k = w.first;
  Vec2 prev = p.corners[k] - origin;
  corner[0] = prev;
  for (int e = 0; e < w.count; ++e) {
    if (++k == p.n) k = 0;
    const Vec2 next = p.corners[k] - origin;
    corner[e + 1] = next;
    edge[e] = next - prev;
    edge_tol[e] = tol2 * edge[e].squaredNorm();
    prev = next;
  }
}

// Edges (window-local indices, < kMaxCorners) a point of the overlap lies on,
// for one polygon, as a bit set. Trivial (no member initialisers) so that the
// point buffers below cost nothing to create: start from EdgeSet::none().
struct EdgeSet {
  static_assert(kMaxCorners <= 128, "EdgeSet holds 128 edges");
  std::uint64_t lo, hi;
  static EdgeSet none() { return {0, 0}; }
  void add(int e) {
    if (e < 0) return;
    if (e < 64) lo |= std::uint64_t{1} << e;
    else hi |= std::uint64_t{1} << (e - 64);
  }
  bool shares(const EdgeSet& o) const { return ((lo & o.lo) | (hi & o.hi)) != 0; }
  EdgeSet operator|(const EdgeSet& o) const { return {lo | o.lo, hi | o.hi}; }
};

// Window-local edge before / after local corner c (-1 outside the window).
inline int edge_before(const EdgeWindow& w, int c) { return c > 0 ? c - 1 : (w.full ? w.count - 1 : -1); }
inline int edge_after(const EdgeWindow& w, int c) {
  return c < w.count ? c : (w.full ? c - w.count : -1);
}

// A point of the overlap polygon with the edges it lies on: by construction
// or by an exact zero side test (on_*), and within the tolerance (near_*).
struct Point {
  Vec2 x;  // local coordinates
  EdgeSet on_i, on_j, near_i, near_j;
};

// A monotone stand-in for atan2(y, x) on (-pi, pi]: values in (-2, 2].
inline double pseudo_angle(const Vec2& v) {
  const double s = std::abs(v.x()) + std::abs(v.y());
  if (s == 0.0) return 0.0;
  const double a = v.y() / s;
  return v.x() >= 0.0 ? a : (v.y() >= 0.0 ? 2.0 - a : -2.0 - a);
}

// True if x (world frame) is inside or on p (every edge, used only when the
// outlines do not cross).
bool inside_all(const PolygonView& p, const Vec2& x) {
  for (int k = 0; k < p.n; ++k) {
    const Vec2& a = p.corners[k];
    const Vec2& b = p.corners[k + 1 == p.n ? 0 : k + 1];
    if (cross(b - a, x - a) < 0.0) return false;
  }
  return true;
}

// Distance from x to the nearest edge of the window corners c[0 .. count].
double distance_to_chain(const Vec2* c, int count, const Vec2& x) {
  double best = INFINITY;
  for (int e = 0; e < count; ++e) {
    best = std::min(best, (nearest_on_segment(c[e], c[e + 1] - c[e], x) - x).squaredNorm());
  }
  return std::sqrt(best);
}

// True if every corner of `inner` is inside `outer` or within tol of its
// outline (world frame; only on the rare degenerate path).
bool inside_within(const PolygonView& outer, const PolygonView& inner, double tol) {
  for (int c = 0; c < inner.n; ++c)
    for (int k = 0; k < outer.n; ++k) {
      const Vec2& a = outer.corners[k];
      const Vec2 ab = outer.corners[k + 1 == outer.n ? 0 : k + 1] - a;
      if (cross(ab, inner.corners[c] - a) < -tol * ab.norm()) return false;
    }
  return true;
}

// Lexicographic order of two polygons' corner lists (the tie-break of the
// normal when nothing else distinguishes i from j).
bool precedes(const PolygonView& a, const PolygonView& b) {
  if (a.n != b.n) return a.n < b.n;
  for (int k = 0; k < a.n; ++k) {
    if (a.corners[k].x() != b.corners[k].x()) return a.corners[k].x() < b.corners[k].x();
    if (a.corners[k].y() != b.corners[k].y()) return a.corners[k].y() < b.corners[k].y();
  }
  return false;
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

// The window corners and edges of both polygons in the local frame at the
// lens: what every stage after the windows reads.
struct LocalFrame {
  EdgeWindow wi, wj;
  int ki = 0, kj = 0;                // edges in the windows
  Vec2 origin, ci, cj;               // origin (world); centres (local)
  double ri = 0.0, rj = 0.0;         // padded bounding radii
  double scale = 0.0, tol = 0.0, tol2 = 0.0;
  std::array<Vec2, kMaxCorners + 1> P, Q;  // window corners of i and j
  std::array<Vec2, kMaxCorners> E, F;      // window edges of i and j
  std::array<double, kMaxCorners> tol_e, tol_f;  // tol^2 |edge|^2
};

// A crossing of i's window edge e with j's window edge f (local indices):
// x = P[e] + t E[e] = Q[f] + u F[f], u = s0 / (s0 - s1) from the sides s0, s1
// of the ends of f with respect to e (computed only where needed).
struct Crossing {
  Vec2 x;
  int e, f;
  double t, s0, s1;
  double u() const { return s0 / (s0 - s1); }
};

constexpr int kMaxCrossings = 2 * kMaxCorners;

// The usual contact: two crossings, nothing within tol of an edge it does not
// lie on, neither window the whole polygon. The outline of i then enters j at
// one crossing and leaves it at the other; the overlap polygon is i's chain
// between them followed by j's chain back, both counter-clockwise, so it needs
// no sorting and no labelling of its edges. It is the general walk's answer in
// this case (every point's provenance is exact, no edge is shared). Returns
// false, leaving `out` alone, when any precondition fails: the general path
// then decides.
bool two_crossing_overlap(const LocalFrame& L, const Crossing& a, const Crossing& b, Overlap& out) {
  // i enters j where i's edge points to the inner side of j's edge.
  const double turn_a = cross(L.F[a.f], L.E[a.e]), turn_b = cross(L.F[b.f], L.E[b.e]);
  const Crossing* in = &a;
  const Crossing* exit = &b;
  if (turn_a < 0.0 && turn_b > 0.0) std::swap(in, exit);
  else if (!(turn_a > 0.0 && turn_b < 0.0)) return false;
  // i's chain runs forward from the entry to the exit, j's from the exit to
  // the entry; within a window that is not the whole polygon neither wraps.
  if (exit->e < in->e || (exit->e == in->e && !(exit->t > in->t))) return false;
  if (in->f < exit->f || (in->f == exit->f && !((in->x - exit->x).dot(L.F[in->f]) > 0.0)))
    return false;
  // i's corners on its chain must be strictly inside j (beyond tol of every
  // window edge), as the general path's own test would find them. j's corners
  // were all found beyond tol of i's edge lines by the crossing loop (`near`),
  // so their sides, and with them the topology above, are not in doubt.
  for (int c = in->e + 1; c <= exit->e; ++c)
    for (int f = 0; f < L.kj; ++f) {
      const double sv = cross(L.F[f], L.P[c] - L.Q[f]);
      if (!(sv > 0.0 && sv * sv > L.tol_f[f])) return false;
    }
  // Area and centroid, shoelace about the entry point.
  const Vec2 m = in->x;
  double twice_area = 0.0;
  Vec2 moment = Vec2::Zero();
  Vec2 prev = Vec2::Zero();  // in->x - m
  // (Forced inline: called out of line, its running sums lived in memory.)
  auto add = [&](const Vec2& x) __attribute__((always_inline)) {
    const Vec2 next = x - m;
    const double c = cross(prev, next);
    twice_area += c;
    moment += c * (prev + next);
    prev = next;
  };
  for (int c = in->e + 1; c <= exit->e; ++c) add(L.P[c]);
  add(exit->x);
  for (int c = exit->f + 1; c <= in->f; ++c) add(L.Q[c]);
  add(m);
  const double area = 0.5 * twice_area;
  if (!(area > 1e-15 * L.scale * L.scale)) return false;
  const Vec2 t = exit->x - in->x;
  const double chord = t.norm();
  if (!(chord > 0.0)) return false;
  out.status = OverlapStatus::overlapping;
  out.overlap_area = area;
  out.overlap_centroid = L.origin + m + moment / (6.0 * area);
  out.crossing_count = 2;
  // s1 starts i's chain, so s2 - s1 = contact_length * perp(normal) with the
  // normal towards j.
  out.s1 = L.origin + in->x;
  out.s2 = L.origin + exit->x;
  out.contact_length = chord;
  out.normal = Vec2(t.y(), -t.x()) / chord;
  out.contact_point = L.origin + 0.5 * (in->x + exit->x);
  return true;
}

// Every other overlap: any number of crossings, points on or near edges they
// were not built on, collinear stretches, full windows. Steps (5)-(9). Kept
// out of line: inlined, its buffers (some 80 kB) made the stack frame of
// every call of overlap() that size.
__attribute__((noinline)) Overlap general_overlap(const PolygonView& pi, const PolygonView& pj,
                                                  const LocalFrame& L, const Crossing* crossing,
                                                  int crossings);

}  // namespace

// The steps: (1) bounding circles apart -> separate; (2) the edge windows
// facing the lens of the two circles (or, for a polygon whose centre is in
// the other's circle, facing the other's nearest point); (3) the window
// corners in a local frame at the lens (rounding at the contact's scale, not
// the world position's);
// (4) crossings of window edges; then for the usual two crossings in general
// position the overlap polygon directly, otherwise: (5) corners inside the
// other polygon; (6) the points ordered by a pseudo-angle about their mean;
// (7) area and centroid; (8) each edge of the overlap assigned to i's
// outline, j's or both, from the edges its end points were built on, and the
// walk that finds the crossing points; (9) the contact line by overlap.h's
// rule. No allocation, no call of a trigonometric function.
Overlap overlap(const PolygonView& pi, const PolygonView& pj) {
  const Vec2 d = pj.centre - pi.centre;
  const double dist2 = d.squaredNorm();
  const double ri = padded_radius(pi), rj = padded_radius(pj);
  if (!(dist2 < (ri + rj) * (ri + rj))) return Overlap();  // bounding circles apart
  const double dist = std::sqrt(dist2);
  const double inv_dist = 1.0 / dist;
  const Vec2 u = dist > 0.0 ? Vec2(inv_dist * d) : Vec2(1.0, 0.0);

  LocalFrame L;
  // (Of d rather than u: the same angle, and off the chain of the square root
  // and the division that u waits for.)
  const double direction = rough_atan2(d.y(), d.x());  // -u points the other way: + pi
  // (The four factors are positive where a window uses them: the other
  // centre outside each disk, lens_window's second case.)
  const double heron =
      std::sqrt(std::max(0.0, (ri + rj - dist) * (dist + rj - ri) * ((dist + ri - rj) * (dist + ri + rj))));
  L.wi = lens_window(pi, u, direction, dist, ri, rj, heron);
  L.wj = lens_window(pj, -u, direction + M_PI, dist, rj, ri, heron);
  if (L.wi.full) L.wi = facing_window(pi, pj, ri);
  if (L.wj.full) L.wj = facing_window(pj, pi, rj);
  const int ki = L.ki = L.wi.count, kj = L.kj = L.wj.count;
  L.ri = ri;
  L.rj = rj;
  // Local frame: the origin is the middle of the lens on the line of centres.
  L.origin = dist > 0.0 ? Vec2(pi.centre + (0.5 * (ri - rj + dist) * inv_dist) * d) : pi.centre;
  L.ci = pi.centre - L.origin;
  L.cj = pj.centre - L.origin;

  // Points within `tol` of an edge count as lying on it (a corner on the
  // other's edge, collinear edges): well above the rounding of the crossing
  // computations (~eps r), far below any physical overlap. An overlap thinner
  // than tol, whose sides the tolerance cannot tell apart, is classified again
  // without it (see the walk below).
  L.scale = pi.radius + pj.radius;
  L.tol = 1e-11 * L.scale;
  L.tol2 = L.tol * L.tol;
  load_window(pi, L.wi, L.origin, L.tol2, L.P.data(), L.E.data(), L.tol_e.data());
  load_window(pj, L.wj, L.origin, L.tol2, L.Q.data(), L.F.data(), L.tol_f.data());

  // Crossings of the outlines. Every crossing lies in the lens, hence on edges
  // of both windows. s is the side of j's corner f with respect to i's edge e
  // (cross product, > 0 on the inner side), p the side of i's corners with
  // respect to j's edge f. `near`: some corner lies within tol of an edge's
  // line, the case the general path's tolerances are for.
  std::array<Crossing, kMaxCrossings> crossing;
  int crossings = 0;
  bool near = false;
  for (int e = 0; e < ki; ++e) {
    const Vec2 a = L.P[e];
    const Vec2 Ee = L.E[e];
    double s0 = cross(Ee, L.Q[0] - a);
    near |= s0 * s0 <= L.tol_e[e];
    for (int f = 0; f < kj; ++f) {
      const double s1 = cross(Ee, L.Q[f + 1] - a);
      near |= s1 * s1 <= L.tol_e[e];
      // j's edge f reaches the line of i's edge e unless both ends are
      // strictly on one side (or both on the line: collinear, no crossing).
      const bool apart = (s0 > 0.0) == (s1 > 0.0) && (s0 < 0.0) == (s1 < 0.0);
      if (!apart) {
        const double p0 = cross(L.F[f], a - L.Q[f]), p1 = cross(L.F[f], L.P[e + 1] - L.Q[f]);
        if (!((p0 > 0.0 && p1 > 0.0) || (p0 < 0.0 && p1 < 0.0) || p0 == p1)) {
          near |= p0 * p0 <= L.tol_f[f] || p1 * p1 <= L.tol_f[f];
          Crossing& x = crossing[crossings++];
          x.t = p0 / (p0 - p1);  // along i's edge e
          x.s0 = s0;
          x.s1 = s1;
          x.x = a + x.t * Ee;
          x.e = e;
          x.f = f;
        }
      }
      s0 = s1;
    }
  }

  if (crossings == 0) {
    // No crossing: disjoint, or one polygon inside the other. Containment
    // needs the inner centre inside the outer bounding circle.
    Overlap out;
    if (dist < std::max(pi.radius, pj.radius) &&
        (inside_all(pj, pi.corners[0]) || inside_all(pi, pj.corners[0])))
      out.status = OverlapStatus::contained;
    return out;
  }
  Overlap out;
  if (crossings == 2 && !near && !L.wi.full && !L.wj.full &&
      two_crossing_overlap(L, crossing[0], crossing[1], out))
    return out;
  return general_overlap(pi, pj, L, crossing.data(), crossings);
}

namespace {

Overlap general_overlap(const PolygonView& pi, const PolygonView& pj, const LocalFrame& L,
                        const Crossing* crossing, int crossings) {
  Overlap out;
  const auto& P = L.P;
  const auto& Q = L.Q;
  const auto& F = L.F;
  const auto& tol_f = L.tol_f;
  const EdgeWindow& wi = L.wi;
  const EdgeWindow& wj = L.wj;
  const int ki = L.ki, kj = L.kj;
  const Vec2& origin = L.origin;
  const Vec2& ci = L.ci;
  const Vec2& cj = L.cj;
  const double ri = L.ri, rj = L.rj, scale = L.scale, tol = L.tol, tol2 = L.tol2;
  const Vec2 d = pj.centre - pi.centre;
  const double dist = d.norm();
  const int corners_i = wi.full ? ki : ki + 1;  // distinct corners in the window
  const int corners_j = wj.full ? kj : kj + 1;

  std::array<Point, kMaxOverlapPoints> pts;
  int count = 0;

  // The crossings with the edges they lie on: a crossing at (or within tol
  // of) a corner also lies on the next edge.
  for (int k = 0; k < crossings; ++k) {
    const Crossing& c = crossing[k];
    Point& x = pts[count++];
    x.x = c.x;
    x.on_i = x.on_j = x.near_i = x.near_j = EdgeSet::none();
    x.on_i.add(c.e);
    x.on_j.add(c.f);
    const double t = c.t, u = c.u();
    const double e2 = L.E[c.e].squaredNorm(), f2 = F[c.f].squaredNorm();
    (t == 0.0 ? x.on_i : x.near_i).add(t * t * e2 <= tol2 ? edge_before(wi, c.e) : -1);
    (t == 1.0 ? x.on_i : x.near_i).add((1.0 - t) * (1.0 - t) * e2 <= tol2 ? edge_after(wi, c.e + 1) : -1);
    (u == 0.0 ? x.on_j : x.near_j).add(u * u * f2 <= tol2 ? edge_before(wj, c.f) : -1);
    (u == 1.0 ? x.on_j : x.near_j).add((1.0 - u) * (1.0 - u) * f2 <= tol2 ? edge_after(wj, c.f + 1) : -1);
  }

  // The side of each of j's corners with respect to i's window edges, by the
  // crossing loop's own arithmetic (so the decisions cannot contradict it):
  // min_s[f] decides below whether the corner is inside i, on_i_of_q[f] and
  // near_i_of_q[f] collect the edges of i it lies on (exactly, within tol).
  std::array<double, kMaxCorners + 1> min_s;
  std::array<EdgeSet, kMaxCorners + 1> on_i_of_q, near_i_of_q;
  for (int f = 0; f <= kj; ++f) {
    min_s[f] = INFINITY;
    on_i_of_q[f] = near_i_of_q[f] = EdgeSet::none();
  }
  for (int e = 0; e < ki; ++e)
    for (int f = 0; f <= kj; ++f) {
      const double sv = cross(L.E[e], Q[f] - P[e]);
      min_s[f] = std::min(min_s[f], sv);
      if (sv == 0.0) on_i_of_q[f].add(e);
      else if (sv * sv <= L.tol_e[e]) near_i_of_q[f].add(e);
    }

  // Corners inside the other polygon. The outlines cross, so a corner x of i
  // on the inner side of every edge of j's window is in j: were it outside,
  // the segment from x to an interior point of the overlap (inside i) would
  // leave j at a point of the overlap, hence of the lens, hence on an edge of
  // the window, and x would lie outside that edge's half-plane. Likewise for
  // j's corners against i's window (min_s). The disk tests only reject far
  // corners quickly.
  for (int c = 0; c < corners_i; ++c) {
    const Vec2& x = P[c];
    if ((x - cj).squaredNorm() > rj * rj) continue;
    EdgeSet on_j = EdgeSet::none(), near_j = EdgeSet::none();
    bool inside = true;
    for (int f = 0; f < kj; ++f) {
      const double sv = cross(F[f], x - Q[f]);
      if (sv < 0.0) {
        inside = false;
        break;
      }
      if (sv == 0.0) on_j.add(f);
      else if (sv * sv <= tol_f[f]) near_j.add(f);
    }
    if (!inside) continue;
    Point& p = pts[count++];
    p.x = x;
    p.on_i = p.near_i = EdgeSet::none();
    p.on_i.add(edge_before(wi, c));
    p.on_i.add(edge_after(wi, c));
    p.on_j = on_j;
    p.near_j = near_j;
  }
  for (int c = 0; c < corners_j; ++c) {
    const Vec2& x = Q[c];
    if (min_s[c] < 0.0 || (x - ci).squaredNorm() > ri * ri) continue;
    Point& p = pts[count++];
    p.x = x;
    p.on_i = on_i_of_q[c];
    p.near_i = near_i_of_q[c];
    p.on_j = p.near_j = EdgeSet::none();
    p.on_j.add(edge_before(wj, c));
    p.on_j.add(edge_after(wj, c));
  }


  // The overlap polygon is convex: order its points by angle about their mean.
  Vec2 mean = Vec2::Zero();
  for (int k = 0; k < count; ++k) mean += pts[k].x;
  mean /= count;
  std::array<double, kMaxOverlapPoints> key;
  std::array<int, kMaxOverlapPoints> order;
  for (int k = 0; k < count; ++k) {
    key[k] = pseudo_angle(pts[k].x - mean);
    order[k] = k;
  }
  if (count <= 24) {  // insertion sort: the usual handful of points
    for (int k = 1; k < count; ++k) {
      const int v = order[k];
      int m = k;
      for (; m > 0 && key[order[m - 1]] > key[v]; --m) order[m] = order[m - 1];
      order[m] = v;
    }
  } else {
    std::sort(order.begin(), order.begin() + count, [&](int a, int b) { return key[a] < key[b]; });
  }
  std::array<Vec2, kMaxOverlapPoints> o;  // overlap polygon, counter-clockwise, local
  for (int k = 0; k < count; ++k) o[k] = pts[order[k]].x;

  // Area and centroid (shoelace about the mean, for accuracy).
  double twice_area = 0.0;
  Vec2 moment = Vec2::Zero();
  for (int k = 0; k < count; ++k) {
    const Vec2 a = o[k] - mean;
    const Vec2 b = o[k + 1 == count ? 0 : k + 1] - mean;
    const double c = cross(a, b);
    twice_area += c;
    moment += c * (a + b);
  }
  const double area = 0.5 * twice_area;
  // Below this the polygons only touch (a corner on an edge, collinear edges):
  // the area is rounding noise of the shoelace sum, not an overlap.
  if (!(area > 1e-15 * scale * scale)) return out;
  out.overlap_area = area;
  out.overlap_centroid = origin + mean + moment / (6.0 * area);

  // Which outline each edge of O lies on; shared where both do (collinear).
  // Two consecutive points lie on a common edge of i exactly when the edge of
  // O between them does (both are on the line of that edge, which bounds i).
  // Should rounding have ordered two nearly coincident points the wrong way,
  // the edge between them is classified by its distance to the outlines.
  // Then walk the boundary from an edge that lies on one outline only; every
  // switch between outlines is a crossing point, placed at the middle of any
  // shared stretch between the two chains. `tolerant`: points within tol of
  // an edge count as on it (the convention for collinear edges); otherwise
  // only the exact provenance counts. Returns the number of crossings, or -1
  // if every edge is shared.
  std::array<Side, kMaxOverlapPoints> side;
  std::array<BoundaryPosition, kMaxCrossings> cross_at;
  std::array<Side, kMaxCrossings> chain_before;  // outline of the chain ending at the crossing
  auto length = [&](int k) { return (o[k + 1 == count ? 0 : k + 1] - o[k]).norm(); };
  auto classify_and_walk = [&](bool tolerant) {
    for (int k = 0; k < count; ++k) {
      const Point& a = pts[order[k]];
      const Point& b = pts[order[k + 1 == count ? 0 : k + 1]];
      bool on_i, on_j;
      if (tolerant) {
        on_i = (a.on_i | a.near_i).shares(b.on_i | b.near_i);
        on_j = (a.on_j | a.near_j).shares(b.on_j | b.near_j);
      } else {
        on_i = a.on_i.shares(b.on_i);
        on_j = a.on_j.shares(b.on_j);
      }
      if (!on_i && !on_j) {
        const Vec2 mid = 0.5 * (a.x + b.x);
        const double di = distance_to_chain(P.data(), ki, mid), dj = distance_to_chain(Q.data(), kj, mid);
        on_i = (tolerant && di <= tol) || di <= dj;
        on_j = (tolerant && dj <= tol) || dj <= di;
      }
      side[k] = on_i && !on_j ? Side::i : (on_j && !on_i ? Side::j : Side::both);
    }
    int start = -1;
    for (int k = 0; k < count; ++k)
      if (side[k] != Side::both) {
        start = k;
        break;
      }
    if (start < 0) return -1;
    int n = 0;
    Side current = side[start];
    int shared_first = -1;  // first edge of the current shared stretch
    double shared_length = 0.0;
    for (int step = 1, k = start; step <= count; ++step) {
      if (++k == count) k = 0;
      if (side[k] == Side::both) {
        if (shared_first < 0) shared_first = k;
        shared_length += length(k);
        continue;
      }
      if (side[k] != current) {
        BoundaryPosition pos{k, 0.0};
        if (shared_first >= 0) {  // the middle of the shared stretch
          double remaining = 0.5 * shared_length;
          int e = shared_first;
          double le = length(e);
          while (remaining > le && e != k) {
            remaining -= le;
            if (++e == count) e = 0;
            le = length(e);
          }
          pos = {e, le > 0.0 ? remaining / le : 0.0};
        }
        cross_at[n] = pos;
        chain_before[n] = current;
        ++n;
        current = side[k];
      }
      shared_first = -1;
      shared_length = 0.0;
    }
    return n;
  };
  int ncross = classify_and_walk(true);
  if (ncross < 2) {
    // No switch between outlines: O's outline is one polygon's own, so that
    // polygon lies inside the other (or they coincide) ... unless the overlap
    // is a sliver thinner than tol, whose two sides the tolerance cannot tell
    // apart. Containment is checked directly; a sliver is classified again by
    // the exact provenance alone.
    if (inside_within(pj, pi, tol) || inside_within(pi, pj, tol)) {
      out = Overlap();
      out.status = OverlapStatus::contained;
      return out;
    }
    ncross = classify_and_walk(false);
    if (ncross < 2) return Overlap();  // nothing left to tell the outlines apart: touching
  }
  // The walk ends on the starting edge, so the crossings come in order and
  // the chain before crossing 0 is the last chain walked.
  auto point_at = [&](const BoundaryPosition& p) {
    const Vec2& a = o[p.edge];
    const Vec2& b = o[(p.edge + 1) % count];
    return Vec2(a + p.fraction * (b - a));
  };
  out.status = OverlapStatus::overlapping;
  out.crossing_count = ncross;
  // The direction between the centres, or for coincident centres a fixed
  // axis whose sign is antisymmetric in i and j.
  auto fallback_normal = [&]() {
    return dist > 0.0 ? Vec2(d / dist) : Vec2(precedes(pi, pj) ? 1.0 : -1.0, 0.0);
  };

  if (ncross == 2) {
    // The two chords coincide: the contact line is S1 S2 itself, its normal
    // the chord's, turned towards j (the chain of i ends at crossing 1 or 0).
    const Vec2 c0 = point_at(cross_at[0]), c1 = point_at(cross_at[1]);
    const Vec2 t = c1 - c0;
    const double chord = t.norm();
    const bool i_chain_first = chain_before[1] == Side::i;  // chain c0 -> c1 runs along i
    out.contact_length = chord;
    out.contact_point = origin + 0.5 * (c0 + c1);
    out.normal = chord > 0.0 ? Vec2((i_chain_first ? Vec2(t.y(), -t.x()) : Vec2(-t.y(), t.x())) / chord)
                             : fallback_normal();
    // s2 - s1 = contact_length * perp(normal).
    out.s1 = origin + (i_chain_first ? c0 : c1);
    out.s2 = origin + (i_chain_first ? c1 : c0);
    return out;
  }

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

  out.contact_length = 0.5 * chord_sum;
  const double wn = weighted_normal.norm();
  // The caps cancel when their weighted normals sum to rounding noise (every
  // cap of zero area, or a symmetric deep overlap).
  if (weight_sum > 0.0 && wn > 1e-12 * weight_sum) {
    out.normal = weighted_normal / wn;
    out.contact_point = origin + weighted_point / weight_sum;
  } else {
    out.normal = fallback_normal();
    out.contact_point = origin + midpoint_sum / ncross;
  }
  const Vec2 half = 0.5 * out.contact_length * perp(out.normal);
  out.s1 = out.contact_point - half;
  out.s2 = out.contact_point + half;
  return out;
}

}  // namespace

}  // namespace polygran
