// Histograms and summary statistics of samples (the distributions of
// paper Figs. 3 and 9).
#pragma once

#include <limits>
#include <vector>

#include "analysis/inputs.h"

namespace polygran::analysis {

// Equal-width bins [lo + k w, lo + (k+1) w), k = 0 .. count.size()-1; a value
// equal to the upper end of the range goes into the last bin. Values outside
// the range are counted in underflow / overflow, NaN values are skipped.
struct Histogram {
  double lo = 0.0;
  double width = 0.0;
  std::vector<long long> count;
  long long underflow = 0;
  long long overflow = 0;

  int size() const { return static_cast<int>(count.size()); }
  double bin_lo(int k) const { return lo + k * width; }
  double bin_hi(int k) const { return lo + (k + 1) * width; }
  long long in_range() const;  // the sum of count
  // Probability density of bin k: count[k] / (in_range() * width), so that
  // the densities integrate to 1 over the range (0 for an empty histogram).
  double density(int k) const;
};

// `bins` bins over [lo, hi] (hi > lo, bins >= 1).
Histogram make_histogram(Span<double> values, double lo, double hi, int bins);
// `bins` bins over [0, max(values)] (over [0, 1] if there is no positive value):
// for non-negative quantities such as contact lengths.
Histogram histogram_from_zero(Span<double> values, int bins);

struct Summary {
  long long count = 0;  // finite samples
  double mean = std::numeric_limits<double>::quiet_NaN();
  double std_dev = std::numeric_limits<double>::quiet_NaN();  // population (1/n)
  double min = std::numeric_limits<double>::quiet_NaN();
  double max = std::numeric_limits<double>::quiet_NaN();
  double median = std::numeric_limits<double>::quiet_NaN();
};

// Statistics of the finite samples (NaN fields when there are none).
Summary summarize(Span<double> values);

}  // namespace polygran::analysis
