// Throughput of the exact contact geometry, overlap(), in pairs per second,
// for regular 15- and 63-gons at shallow and deep overlaps, for near misses
// (bounding circles overlap, polygons do not) and for particles resting on a
// floor (a rectangle 40 r long, shallow overlaps). In the same process a
// brute-force baseline clips every edge against every edge (Sutherland-Hodgman,
// O(n m)) and computes the same area, centroid and crossing points, so the
// speed-up is a ratio of two numbers measured under the same conditions.
// items_per_second is pairs per second.
//
//   bench_overlap --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "geometry/overlap.h"
#include "geometry/polygon.h"

namespace {

using namespace polygran;

struct Shape {
  std::vector<Vec2> body, world;
  std::vector<double> angles;
  Vec2 position = Vec2::Zero();
  double rotation = 0.0, radius = 0.0, angle_step = 0.0;

  PolygonView view() const {
    PolygonView v;
    v.corners = world.data();
    v.n = static_cast<int>(world.size());
    v.centre = position;
    v.radius = radius;
    v.polar_angle = angles.data();
    v.rotation = rotation;
    v.angle_step = angle_step;
    return v;
  }
};

Shape place(const std::vector<Vec2>& body, const Vec2& position, double rotation) {
  Shape s;
  s.body = body;
  s.position = position;
  s.rotation = rotation;
  s.angles.resize(body.size());
  polar_angles(body.data(), static_cast<int>(body.size()), Vec2::Zero(), s.angles.data());
  s.angle_step = uniform_angle_step(s.angles.data(), static_cast<int>(body.size()));
  const double c = std::cos(rotation), sn = std::sin(rotation);
  for (const Vec2& b : body) {
    s.world.push_back(position + rotate(b, c, sn));
    s.radius = std::max(s.radius, b.norm());
  }
  return s;
}

// Offset along u at which j (centre at i.position + D u) just touches i: the
// ray cast of the Minkowski sum of i and -j.
double touching_distance(const Shape& i, const Shape& j, const Vec2& u) {
  std::vector<Vec2> p, q;
  for (const Vec2& x : i.world) p.push_back(x - i.position);
  for (const Vec2& x : j.world) q.push_back(j.position - x);
  auto support = [](const std::vector<Vec2>& pts, const Vec2& nu) {
    double h = -INFINITY;
    for (const Vec2& x : pts) h = std::max(h, x.dot(nu));
    return h;
  };
  double best = INFINITY;
  for (const auto* poly : {&p, &q}) {
    const std::size_t n = poly->size();
    for (std::size_t k = 0; k < n; ++k) {
      const Vec2 e = (*poly)[(k + 1) % n] - (*poly)[k];
      const Vec2 nu = Vec2(e.y(), -e.x()).normalized();
      if (nu.dot(u) <= 0.0) continue;
      best = std::min(best, (support(p, nu) + support(q, nu)) / nu.dot(u));
    }
  }
  return best;
}

enum Placement { kShallow = 0, kDeep = 1, kNearMiss = 2, kOnFloor = 3 };

struct Pair {
  Shape i, j;
};

// 1024 random pairs of n-gons (circumradius 0.75-1.25 mm, random orientation
// and approach direction) at the given placement: shallow = penetration
// 1e-6..1e-2 r (log-uniform), deep = 0.05..0.5 r, near miss = a gap of
// 1e-6..1e-2 r with overlapping bounding circles; on a floor = j is a
// rectangle 40 r x 3 r below i, anywhere along it, pressed in 1e-4..1e-2 r
// (the weight of a pile 50 particles high presses its bottom row ~1e-3 r;
// far shallower contacts with a long edge are rounded beyond the 1e-9 the
// baseline is checked to, see overlap_cgal_test.cpp).
const std::vector<Pair>& pairs(int n, int placement) {
  static std::array<std::array<std::vector<Pair>, 4>, 2> cache;
  std::vector<Pair>& out = cache[n == 15 ? 0 : 1][placement];
  if (!out.empty()) return out;
  std::mt19937_64 rng(12345 + 7 * n + placement);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  while (out.size() < 1024) {
    const double ri = 0.75e-3 + 0.5e-3 * unit(rng), rj = 0.75e-3 + 0.5e-3 * unit(rng);
    const double rot_i = 2 * M_PI * unit(rng), rot_j = 2 * M_PI * unit(rng);
    Shape a = place(regular_polygon(n, ri), Vec2(1e-3 * unit(rng), 1e-3 * unit(rng)), rot_i);
    if (placement == kOnFloor) {
      const double hx = 20.0 * ri, hy = 1.5 * ri;
      const Shape floor =
          place({Vec2(-hx, -hy), Vec2(hx, -hy), Vec2(hx, hy), Vec2(-hx, hy)}, Vec2::Zero(), 0.0);
      const Vec2 u = Vec2(hx * (1.8 * unit(rng) - 0.9), -hy - ri).normalized();
      const double d = touching_distance(a, floor, u) - ri * std::pow(10.0, -4.0 + 2.0 * unit(rng));
      out.push_back({a, place(floor.body, a.position + d * u, 0.0)});
      continue;
    }
    Shape b = place(regular_polygon(n, rj), Vec2::Zero(), rot_j);
    const double phi = 2 * M_PI * unit(rng);
    const Vec2 u(std::cos(phi), std::sin(phi));
    const double r = std::min(ri, rj);
    double depth = 0.0;
    if (placement == kShallow) depth = r * std::pow(10.0, -6.0 + 4.0 * unit(rng));
    if (placement == kDeep) depth = r * (0.05 + 0.45 * unit(rng));
    if (placement == kNearMiss) depth = -r * std::pow(10.0, -6.0 + 4.0 * unit(rng));
    const double d = touching_distance(a, b, u) - depth;
    if (placement == kNearMiss && d >= ri + rj) continue;  // circles apart: not a near miss
    out.push_back({a, place(regular_polygon(n, rj), a.position + d * u, rot_j)});
  }
  return out;
}

const char* placement_name(int p) {
  return p == kShallow ? "shallow" : p == kDeep ? "deep" : p == kNearMiss ? "near_miss" : "on_floor";
}

// The benchmark's 1,024 pairs (range 0: corners, range 1: placement) as
// views.
struct Views {
  std::vector<PolygonView> i, j;
};

Views views(const benchmark::State& state) {
  Views v;
  for (const Pair& p : pairs(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)))) {
    v.i.push_back(p.i.view());
    v.j.push_back(p.j.view());
  }
  return v;
}

// Times `contact(i, j)` cycling through the pairs: pairs per second.
template <class Contact>
void time_pairs(benchmark::State& state, const Views& v, Contact contact) {
  std::size_t k = 0;
  for (auto _ : state) {
    auto o = contact(v.i[k], v.j[k]);
    benchmark::DoNotOptimize(o);
    k = (k + 1) & 1023;
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(placement_name(static_cast<int>(state.range(1))));
}

void BM_Overlap(benchmark::State& state) {
  time_pairs(state, views(state), [](const PolygonView& i, const PolygonView& j) { return overlap(i, j); });
}

// The brute-force baseline: clip all of i by every edge of j, then the area,
// centroid and the crossing points (the clipped vertices that are not corners
// of i or j). Cost O(n m) whatever the placement.
struct BruteResult {
  double area = 0.0;
  Vec2 centroid = Vec2::Zero();
  int crossings = 0;
  Vec2 s1 = Vec2::Zero(), s2 = Vec2::Zero();
};

BruteResult brute_force(const PolygonView& pi, const PolygonView& pj) {
  // Every vertex knows whether the boundary leaving it runs along i's outline
  // (else along a cut line of j) and whether it is a crossing of the outlines.
  struct V {
    Vec2 x;
    bool out_i;
    bool crossing;
  };
  std::array<V, 2 * kMaxCorners + 8> buf_a, buf_b;
  V* cur = buf_a.data();
  V* next = buf_b.data();
  int count = pi.n;
  for (int k = 0; k < pi.n; ++k) cur[k] = {pi.corners[k], true, false};
  for (int e = 0; e < pj.n && count > 0; ++e) {
    const Vec2& a = pj.corners[e];
    const Vec2 ab = pj.corners[e + 1 == pj.n ? 0 : e + 1] - a;
    int m = 0;
    for (int k = 0; k < count; ++k) {
      const V& p = cur[k];
      const V& q = cur[k + 1 == count ? 0 : k + 1];
      const double sp = cross(ab, p.x - a), sq = cross(ab, q.x - a);
      if (sp >= 0.0) next[m++] = p;
      if ((sp >= 0.0) != (sq >= 0.0)) {
        // A cut of a stretch of i's outline is a crossing; a cut of an
        // earlier cut line is a corner of j.
        const double t = sp / (sp - sq);
        next[m++] = {p.x + t * (q.x - p.x), sp < 0.0 ? p.out_i : false, p.out_i};
      }
    }
    std::swap(cur, next);
    count = m;
  }
  BruteResult r;
  if (count < 3) return r;
  double twice = 0.0;
  Vec2 moment = Vec2::Zero();
  const Vec2 o = cur[0].x;
  for (int k = 1; k + 1 < count; ++k) {
    const Vec2 a = cur[k].x - o, b = cur[k + 1].x - o;
    const double c = cross(a, b);
    twice += c;
    moment += c * (a + b);
  }
  r.area = 0.5 * twice;
  if (r.area > 0.0) r.centroid = o + moment / (3.0 * twice);
  for (int k = 0; k < count; ++k)
    if (cur[k].crossing) {
      (r.crossings == 0 ? r.s1 : r.s2) = cur[k].x;
      ++r.crossings;
    }
  return r;
}

void BM_BruteForce(benchmark::State& state) {
  const Views v = views(state);
  // The baseline must compute the same thing: its area agrees with overlap()'s.
  for (std::size_t k = 0; k < v.i.size(); ++k) {
    const double a = overlap(v.i[k], v.j[k]).overlap_area, b = brute_force(v.i[k], v.j[k]).area;
    if (std::abs(a - b) > 1e-9 * std::max(a, b) + 1e-24) {
      state.SkipWithError("the brute-force baseline disagrees with overlap()");
      return;
    }
  }
  time_pairs(state, v, brute_force);
}

void Args(benchmark::internal::Benchmark* b) {
  for (int n : {15, 63})
    for (int p : {kShallow, kDeep, kNearMiss, kOnFloor}) b->Args({n, p});
  b->ArgNames({"n", "placement"});
}

BENCHMARK(BM_Overlap)->Apply(Args);
BENCHMARK(BM_BruteForce)->Apply(Args);

}  // namespace

BENCHMARK_MAIN();
