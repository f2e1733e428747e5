// Linked cells on bounding circles: how the broad phase (neighbour_list.h)
// finds its candidates.
//
// Cells are squares of side at least the largest bounding diameter plus a
// skin, so two particles whose bounding circles come closer than the skin sit
// in the same or in neighbouring cells. Building is a counting sort, O(N); a
// query visits 3 x 3 cells.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "geometry/vec2.h"

namespace polygran {

// The contiguous share [begin, end) of [0, n) for thread t of nt: the one
// partition rule of every parallel stage, so that concatenating the shares in
// thread order gives index order.
inline void thread_share(int n, int t, int nt, int& begin, int& end) {
  begin = static_cast<int>(static_cast<std::int64_t>(n) * t / nt);
  end = static_cast<int>(static_cast<std::int64_t>(n) * (t + 1) / nt);
}

// Whether two bounding circles (centres x, radii r, m) come closer than
// `gap` (m; 0: whether they overlap): the one test of the broad phase, for
// the cells with their skin and for the neighbour list's candidates.
inline bool circles_closer_than(const Vec2& xi, double ri, const Vec2& xj, double rj, double gap) {
  const double reach = ri + rj + gap;
  return (xj - xi).squaredNorm() < reach * reach;
}

class LinkedCells {
 public:
  // Sorts the particles into cells covering their bounding box, of side the
  // largest bounding diameter plus `skin` (m), and keeps a copy of the
  // positions and radii in cell order, so that a query reads its neighbours
  // from contiguous memory: prepare() then fill().
  void build(const std::vector<Vec2>& position, const std::vector<double>& radius,
             double skin = 0.0);

  // Sizes the grid to the particles' bounding box (one thread). Throws if the
  // grid would be far larger than the particle count (particles flown apart).
  void prepare(const std::vector<Vec2>& position, const std::vector<double>& radius,
               double skin = 0.0);

  // The counting sort into the grid of the last prepare(), with the same
  // positions and radii. Called by one thread, or by every thread of an
  // OpenMP parallel region, which then share the work (each counts and places
  // its own share of the particles, and sums its share of the cells); the
  // cells are the same either way. Returns once they are complete (a barrier
  // of the region).
  void fill(const std::vector<Vec2>& position, const std::vector<double>& radius);

  // Calls f(j) for every particle j > i whose bounding circle comes closer to
  // i's than the skin (overlaps it, for no skin), in a fixed order (cells row
  // by row, then particle index), as of the last build.
  template <class F>
  void for_each_neighbour(int i, F&& f) const {
    const Vec2 x = cell_position_[slot_[i]];
    const double ri = cell_radius_[slot_[i]];
    const int cx = cell_x(x), cy = cell_y(x);
    for (int dy = -1; dy <= 1; ++dy) {
      const int y = cy + dy;
      if (y < 0 || y >= ny_) continue;
      // The three cells of a row are adjacent in cell order: one range.
      const int c0 = y * nx_ + std::max(cx - 1, 0), c1 = y * nx_ + std::min(cx + 1, nx_ - 1);
      for (int k = cell_start_[c0]; k < cell_start_[c1 + 1]; ++k) {
        const int j = cell_items_[k];
        if (j <= i) continue;
        if (circles_closer_than(x, ri, cell_position_[k], cell_radius_[k], skin_)) f(j);
      }
    }
  }

 private:
  int cell_x(const Vec2& x) const { return static_cast<int>((x.x() - origin_.x()) / cell_size_); }
  int cell_y(const Vec2& x) const { return static_cast<int>((x.y() - origin_.y()) / cell_size_); }

  Vec2 origin_ = Vec2::Zero();
  double cell_size_ = 1.0;
  double skin_ = 0.0;  // m
  int nx_ = 0, ny_ = 0;
  std::vector<int> cell_start_;  // size nx*ny + 1
  std::vector<int> cell_items_;  // particle indices, sorted by cell then index
  std::vector<Vec2> cell_position_;    // position of cell_items_[k]
  std::vector<double> cell_radius_;    // radius of cell_items_[k]
  std::vector<int> cell_of_;     // cell of each particle
  std::vector<int> slot_;        // where each particle sits in cell_items_
  // Per thread of fill(): its particles' count in each cell, then its cursor
  // there; and the particles in its share of the cells.
  std::vector<std::vector<int>> cursor_;
  std::vector<std::int64_t> block_total_;
};

}  // namespace polygran
