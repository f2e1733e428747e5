#include "analysis/persistence.h"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

#include "analysis/profile.h"

namespace polygran::analysis {

double PairFraction::fraction() const {
  return pairs > 0 ? static_cast<double>(kept) / static_cast<double>(pairs) : kNaN;
}

std::vector<Pair> normalized_pairs(Span<Pair> pairs) {
  std::vector<Pair> out;
  out.reserve(pairs.size());
  for (const Pair& p : pairs)
    if (p.first != p.second)
      out.emplace_back(std::min(p.first, p.second), std::max(p.first, p.second));
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::vector<Pair> next_nearest_pairs(Span<Pair> contacts) {
  const std::vector<Pair> pairs = normalized_pairs(contacts);
  int n = 0;
  for (const Pair& p : pairs) n = std::max(n, p.second + 1);
  std::vector<std::vector<int>> neighbours(n);
  for (const Pair& p : pairs) {
    neighbours[p.first].push_back(p.second);
    neighbours[p.second].push_back(p.first);
  }
  std::vector<Pair> out;
  for (int c = 0; c < n; ++c) {
    std::vector<int>& nb = neighbours[c];
    std::sort(nb.begin(), nb.end());
    for (std::size_t a = 0; a < nb.size(); ++a)
      for (std::size_t b = a + 1; b < nb.size(); ++b) {
        const Pair q(nb[a], nb[b]);
        if (!std::binary_search(pairs.begin(), pairs.end(), q)) out.push_back(q);
      }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

namespace {

double point_segment_distance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  double t = len2 > 0.0 ? (p - a).dot(ab) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

// True if an edge normal of `a` separates the two polygons (any orientation).
bool separated_by_edges_of(const Vec2* a, int na, const Vec2* b, int nb) {
  for (int e = 0; e < na; ++e) {
    const Vec2 d = a[(e + 1) % na] - a[e];
    const Vec2 axis(d.y(), -d.x());
    double a_lo = std::numeric_limits<double>::infinity(), a_hi = -a_lo;
    double b_lo = a_lo, b_hi = -a_lo;
    for (int k = 0; k < na; ++k) {
      const double s = axis.dot(a[k]);
      a_lo = std::min(a_lo, s);
      a_hi = std::max(a_hi, s);
    }
    for (int k = 0; k < nb; ++k) {
      const double s = axis.dot(b[k]);
      b_lo = std::min(b_lo, s);
      b_hi = std::max(b_hi, s);
    }
    if (b_lo > a_hi || a_lo > b_hi) return true;
  }
  return false;
}

}  // namespace

double polygon_gap(const Vec2* a, int na, const Vec2* b, int nb) {
  if (na <= 0 || nb <= 0) return kNaN;
  if (!separated_by_edges_of(a, na, b, nb) && !separated_by_edges_of(b, nb, a, na)) return 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < na; ++k)
    for (int e = 0; e < nb; ++e)
      best = std::min(best, point_segment_distance(a[k], b[e], b[(e + 1) % nb]));
  for (int k = 0; k < nb; ++k)
    for (int e = 0; e < na; ++e)
      best = std::min(best, point_segment_distance(b[k], a[e], a[(e + 1) % na]));
  return best;
}

PersistenceResult persistence(Span<Pair> start_contacts, Span<Pair> end_contacts,
                              const GrainsView& end_grains, Span<int> end_labels,
                              double diameter, double max_gap_d) {
  if (!(diameter > 0.0))
    throw std::invalid_argument("persistence: the particle diameter must be positive");
  const std::vector<Pair> start = normalized_pairs(start_contacts);
  const std::vector<Pair> end = normalized_pairs(end_contacts);
  const std::vector<Pair> second = next_nearest_pairs(start);
  const int n = end_grains.size();
  // Only the start pairs (and the next-nearest pairs built from them) index
  // the end configuration; an end pair is only looked up.
  for (const Pair& p : start)
    if (p.first < 0 || p.second >= n)
      throw std::invalid_argument("persistence: start pair (" + std::to_string(p.first) + ", " +
                                  std::to_string(p.second) + ") is not a particle pair of the "
                                  "end configuration (" + std::to_string(n) + " particles)");

  PersistenceResult r;
  r.max_gap = max_gap_d * diameter;
  auto in_c = [&](const Pair& p) {
    return static_cast<std::size_t>(p.second) < end_labels.size() &&
           end_labels[p.first] == kRegionC && end_labels[p.second] == kRegionC;
  };
  auto near = [&](const Pair& p) {
    const int i = p.first, j = p.second;
    const double dist = (end_grains.position[i] - end_grains.position[j]).norm();
    if (dist <= r.max_gap) return true;  // the centres lie inside the polygons
    if (dist - end_grains.radius[i] - end_grains.radius[j] > r.max_gap) return false;
    return polygon_gap(end_grains.polygon(i), end_grains.polygon_size(i), end_grains.polygon(j),
                       end_grains.polygon_size(j)) <= r.max_gap;
  };
  auto count = [](PairFraction& f, bool kept) {
    ++f.pairs;
    f.kept += kept;
  };
  std::vector<unsigned char> had_contact(n, 0), kept_one(n, 0);
  for (const Pair& p : start) {
    const bool still = std::binary_search(end.begin(), end.end(), p);
    const bool close = near(p);
    count(r.contact_all, still);
    count(r.nearest_all, close);
    if (in_c(p)) {
      count(r.contact_C, still);
      count(r.nearest_C, close);
    }
    had_contact[p.first] = had_contact[p.second] = 1;
    if (still) kept_one[p.first] = kept_one[p.second] = 1;
  }
  for (int k = 0; k < n; ++k) {
    if (!had_contact[k]) continue;
    count(r.particles_all, kept_one[k]);
    if (static_cast<std::size_t>(k) < end_labels.size() && end_labels[k] == kRegionC) count(r.particles_C, kept_one[k]);
  }
  for (const Pair& p : second) {
    const bool close = near(p);
    count(r.next_nearest_all, close);
    if (in_c(p)) count(r.next_nearest_C, close);
  }
  return r;
}

}  // namespace polygran::analysis
