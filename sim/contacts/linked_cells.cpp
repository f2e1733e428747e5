#include "contacts/linked_cells.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace polygran {

void LinkedCells::build(const std::vector<Vec2>& position, const std::vector<double>& radius,
                        double skin) {
  prepare(position, radius, skin);
  fill(position, radius);
}

void LinkedCells::prepare(const std::vector<Vec2>& position, const std::vector<double>& radius,
                          double skin) {
  const int n = static_cast<int>(position.size());
  double max_radius = 0.0;
  for (double r : radius) max_radius = std::max(max_radius, r);
  Vec2 lo(INFINITY, INFINITY), hi(-INFINITY, -INFINITY);
  for (const Vec2& x : position) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  if (n == 0) lo = hi = Vec2::Zero();
  skin_ = skin;
  cell_size_ = n > 0 ? 2.0 * max_radius + skin : 1.0;
  origin_ = lo;
  nx_ = static_cast<int>((hi.x() - lo.x()) / cell_size_) + 1;
  ny_ = static_cast<int>((hi.y() - lo.y()) / cell_size_) + 1;
  // A grid far larger than the particle count means particles have flown
  // apart (a blow-up the integrator did not catch): refuse, rather than
  // allocate without bound.
  const double cells = static_cast<double>(nx_) * ny_;
  if (cells > 64.0 * n + 1e6) {
    std::ostringstream os;
    os << "linked cells: the particles span " << (hi - lo).x() << " m x " << (hi - lo).y()
       << " m, " << cells << " cells of " << cell_size_
       << " m; expected a compact system (did particles escape the walls?)";
    throw std::runtime_error(os.str());
  }
}

// Thread t counts its particles per cell; then, for its share of the cells,
// turns the counts of every thread into cursors: in cell c, thread 0's
// particles come first, then thread 1's, ..., and the shares are ascending
// index ranges, so each cell's particles end up sorted by index, exactly as
// one thread filling them in index order would place them.
void LinkedCells::fill(const std::vector<Vec2>& position, const std::vector<double>& radius) {
  const int n = static_cast<int>(position.size());
  const int nc = nx_ * ny_;
  const int nt = omp_get_num_threads(), t = omp_get_thread_num();
#pragma omp single
  {
    cursor_.resize(nt);
    block_total_.resize(nt);
    cell_start_.resize(nc + 1);
    cell_of_.resize(n);
    cell_items_.resize(n);
    slot_.resize(n);
    cell_position_.resize(n);
    cell_radius_.resize(n);
  }
  int begin, end;
  thread_share(n, t, nt, begin, end);
  std::vector<int>& mine = cursor_[t];
  mine.assign(nc, 0);
  for (int p = begin; p < end; ++p) {
    const int c = cell_y(position[p]) * nx_ + cell_x(position[p]);
    cell_of_[p] = c;
    ++mine[c];
  }
#pragma omp barrier
  int c_begin, c_end;
  thread_share(nc, t, nt, c_begin, c_end);
  std::int64_t total = 0;
  for (int c = c_begin; c < c_end; ++c)
    for (int u = 0; u < nt; ++u) total += cursor_[u][c];
  block_total_[t] = total;
#pragma omp barrier
  std::int64_t offset = 0;
  for (int u = 0; u < t; ++u) offset += block_total_[u];
  for (int c = c_begin; c < c_end; ++c) {
    cell_start_[c] = static_cast<int>(offset);
    for (int u = 0; u < nt; ++u) {
      const int count = cursor_[u][c];
      cursor_[u][c] = static_cast<int>(offset);
      offset += count;
    }
  }
  if (t == nt - 1) cell_start_[nc] = n;
#pragma omp barrier
  for (int p = begin; p < end; ++p) {
    const int k = mine[cell_of_[p]]++;
    cell_items_[k] = p;
    slot_[p] = k;
    cell_position_[k] = position[p];
    cell_radius_[k] = radius[p];
  }
#pragma omp barrier
}

}  // namespace polygran
