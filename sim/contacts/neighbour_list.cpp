#include "contacts/neighbour_list.h"

#include <omp.h>

#include <algorithm>
#include <stdexcept>
#include <string>

namespace polygran {

// If no particle has moved more than 0.45 skin, two whose bounding circles
// overlap now (computed distance below r_i + r_j) were closer than
// r_i + r_j + 0.9 skin at the build: a candidate, the rounding of the
// distances (~1e-16 of the coordinates) being far inside the 0.1 skin left.
bool NeighbourList::stale(const std::vector<Vec2>& position) const {
  if (!built_ || position.size() != built_at_.size()) return true;
  const double limit = 0.45 * skin_;
  const double limit2 = limit * limit;
  for (std::size_t k = 0; k < position.size(); ++k)
    if (!((position[k] - built_at_[k]).squaredNorm() <= limit2)) return true;
  return false;
}

void NeighbourList::prepare(const std::vector<Vec2>& position, const std::vector<double>& radius,
                            double skin_fraction) {
  if (!(skin_fraction >= 0.0))
    throw std::invalid_argument("neighbour list: skin fraction " + std::to_string(skin_fraction) +
                                "; expected a fraction of the largest radius >= 0");
  built_ = false;  // until build(): a failed prepare leaves no list that looks valid
  double max_radius = 0.0;
  for (double r : radius) max_radius = std::max(max_radius, r);
  skin_ = skin_fraction * max_radius;
  cells_.prepare(position, radius, skin_);
  const int n = static_cast<int>(position.size());
  built_at_.resize(n);
  first_.resize(n + 1);
  count_.resize(n);
}

// Each thread scans the cells for its share of the particles into its own
// buffer; the shares are ascending index ranges, so the buffers laid end to
// end in thread order are the list one thread builds.
void NeighbourList::build(const std::vector<Vec2>& position, const std::vector<double>& radius) {
  const int n = static_cast<int>(position.size());
  const int nt = omp_get_num_threads(), t = omp_get_thread_num();
#pragma omp single
  {
    thread_candidates_.resize(nt);
    thread_offset_.resize(nt + 1);
  }
  cells_.fill(position, radius);
  int begin, end;
  thread_share(n, t, nt, begin, end);
  std::vector<int>& mine = thread_candidates_[t];
  mine.clear();
  for (int i = begin; i < end; ++i) {
    const std::size_t before = mine.size();
    cells_.for_each_neighbour(i, [&](int j) { mine.push_back(j); });
    std::sort(mine.begin() + static_cast<std::ptrdiff_t>(before), mine.end());
    count_[i] = static_cast<int>(mine.size() - before);
    built_at_[i] = position[i];
  }
#pragma omp barrier
#pragma omp single
  {
    thread_offset_[0] = 0;
    for (int u = 0; u < nt; ++u)
      thread_offset_[u + 1] = thread_offset_[u] + static_cast<int>(thread_candidates_[u].size());
    candidate_.resize(thread_offset_[nt]);
    first_[n] = thread_offset_[nt];
    built_ = true;
    ++builds_;
  }
  int at = thread_offset_[t];
  std::copy(mine.begin(), mine.end(), candidate_.begin() + at);
  for (int i = begin; i < end; ++i) {
    first_[i] = at;
    at += count_[i];
  }
#pragma omp barrier
}

}  // namespace polygran
