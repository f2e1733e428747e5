#include "contacts/linked_cells.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace polygran {

void LinkedCells::build(const std::vector<Vec2>& position, const std::vector<double>& radius) {
  const int n = static_cast<int>(position.size());
  double max_radius = 0.0;
  for (double r : radius) max_radius = std::max(max_radius, r);
  Vec2 lo(INFINITY, INFINITY), hi(-INFINITY, -INFINITY);
  for (const Vec2& x : position) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  if (n == 0) lo = hi = Vec2::Zero();
  cell_size_ = n > 0 ? 2.0 * max_radius : 1.0;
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
  const int nc = nx_ * ny_;
  cell_start_.assign(nc + 1, 0);
  cell_of_.resize(n);
  for (int p = 0; p < n; ++p) {
    const int c = cell_y(position[p]) * nx_ + cell_x(position[p]);
    cell_of_[p] = c;
    ++cell_start_[c + 1];
  }
  for (int c = 0; c < nc; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_items_.resize(n);
  // Filling in index order keeps each cell's particles sorted by index.
  std::vector<int>& cursor = scratch_;
  cursor.assign(cell_start_.begin(), cell_start_.end() - 1);
  slot_.resize(n);
  cell_position_.resize(n);
  cell_radius_.resize(n);
  for (int p = 0; p < n; ++p) {
    const int k = cursor[cell_of_[p]]++;
    cell_items_[k] = p;
    slot_[p] = k;
    cell_position_[k] = position[p];
    cell_radius_[k] = radius[p];
  }
}

}  // namespace polygran
