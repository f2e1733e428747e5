// The broad phase: a Verlet neighbour list on bounding circles.
//
// A build stores, for every particle i, the particles j > i whose bounding
// circles came closer to i's than a skin (found by linked cells, sorted by
// j). Until some particle has moved by half the skin, every pair whose
// bounding circles overlap is among them: a settled pile keeps one list for
// hundreds of steps (docs/performance.md), and a step reads each particle's few candidates instead
// of sorting everything into cells and scanning 3 x 3 of them.
//
// The candidates a step is given are those whose bounding circles overlap
// now, in increasing j: the same pairs, tested by the same arithmetic, and in
// the same order whatever the skin and whenever the list was last built. So
// the trajectories do not depend on the skin, on the build times or on a
// restart from a checkpoint (which builds afresh).
#pragma once

#include <cstdint>
#include <vector>

#include "contacts/linked_cells.h"
#include "geometry/vec2.h"

namespace polygran {

class NeighbourList {
 public:
  // Forgets the list (particles added, the state replaced): the next stale()
  // is true.
  void invalidate() { built_ = false; }

  // True unless the last build's candidates still hold every pair whose
  // bounding circles overlap at `position`: no build yet, another particle
  // count, or some particle moved further than skin / 2 from where it was
  // then (less 10% for the rounding of the distances). One thread, O(N).
  bool stale(const std::vector<Vec2>& position) const;

  // Sizes the cells for a build at these positions (one thread), with a skin
  // of skin_fraction (>= 0) times the largest bounding radius; a skin of 0
  // builds the list anew on every step that moves a particle. Throws as
  // LinkedCells::prepare does for particles flown apart. The bounding radii
  // must not change until the next build.
  void prepare(const std::vector<Vec2>& position, const std::vector<double>& radius,
               double skin_fraction);

  // The build prepared: called by one thread, or by every thread of an OpenMP
  // parallel region, which share it; the list is the same either way.
  // Returns once it is complete (a barrier of the region).
  void build(const std::vector<Vec2>& position, const std::vector<double>& radius);

  // Calls f(j) for every j > i whose bounding circle overlaps i's at
  // `position` (circles_closer_than with no gap), in increasing j.
  template <class F>
  void for_each_neighbour(int i, const std::vector<Vec2>& position,
                          const std::vector<double>& radius, F&& f) const {
    const Vec2 x = position[i];
    const double ri = radius[i];
    for (int k = first_[i]; k < first_[i + 1]; ++k) {
      const int j = candidate_[k];
      if (circles_closer_than(x, ri, position[j], radius[j], 0.0)) f(j);
    }
  }

  double skin() const { return skin_; }                 // m, of the last build
  std::int64_t builds() const { return builds_; }       // builds so far
  int candidates() const { return static_cast<int>(candidate_.size()); }

 private:
  double skin_ = 0.0;  // m
  bool built_ = false;
  std::int64_t builds_ = 0;
  LinkedCells cells_;
  std::vector<Vec2> built_at_;  // positions at the last build
  std::vector<int> first_;      // size N + 1: i's candidates are [first_[i], first_[i + 1])
  std::vector<int> candidate_;
  std::vector<int> count_;      // candidates of each particle, while building
  // Per thread of build(): the candidates of its share of the particles, and
  // where they go in candidate_.
  std::vector<std::vector<int>> thread_candidates_;
  std::vector<int> thread_offset_;
};

}  // namespace polygran
