#include "analysis/histogram.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace polygran::analysis {

long long Histogram::in_range() const {
  return std::accumulate(count.begin(), count.end(), 0LL);
}

double Histogram::density(int k) const {
  const long long n = in_range();
  if (n == 0 || !(width > 0.0)) return 0.0;
  return static_cast<double>(count[k]) / (static_cast<double>(n) * width);
}

Histogram make_histogram(Span<double> values, double lo, double hi, int bins) {
  if (!(hi > lo) || bins < 1)
    throw std::invalid_argument("make_histogram: a range [" + std::to_string(lo) + ", " + std::to_string(hi) +
                                "] in " + std::to_string(bins) + " bins; expected hi > lo and at least one bin");
  Histogram h;
  h.lo = lo;
  h.width = (hi - lo) / bins;
  h.count.assign(bins, 0);
  for (double v : values) {
    if (std::isnan(v)) continue;
    if (v < lo) {
      ++h.underflow;
    } else if (v > hi) {
      ++h.overflow;
    } else {
      const int k = std::min(bins - 1, static_cast<int>(std::floor((v - lo) / h.width)));
      ++h.count[std::max(0, k)];
    }
  }
  return h;
}

Histogram histogram_from_zero(Span<double> values, int bins) {
  double top = 0.0;
  for (double v : values)
    if (std::isfinite(v)) top = std::max(top, v);
  if (!(top > 0.0)) top = 1.0;
  return make_histogram(values, 0.0, top, bins);
}

Summary summarize(Span<double> values) {
  std::vector<double> v;
  v.reserve(values.size());
  for (double x : values)
    if (std::isfinite(x)) v.push_back(x);
  Summary s;
  s.count = static_cast<long long>(v.size());
  if (v.empty()) return s;
  double sum = 0.0;
  for (double x : v) sum += x;
  s.mean = sum / v.size();
  double sq = 0.0;
  for (double x : v) sq += (x - s.mean) * (x - s.mean);
  s.std_dev = std::sqrt(sq / v.size());
  std::sort(v.begin(), v.end());
  s.min = v.front();
  s.max = v.back();
  const std::size_t n = v.size();
  s.median = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  return s;
}

}  // namespace polygran::analysis
