#include "analysis/outflow.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace polygran::analysis {

int count_below_floor(Span<Vec2> centres, const CraterGeometry& geometry) {
  int n = 0;
  for (const Vec2& c : centres) n += c.y() < geometry.y_floor;
  return n;
}

int count_above_outlet(Span<Vec2> centres, const CraterGeometry& geometry, double inset) {
  const double x0 = geometry.x_outlet_left + inset, x1 = geometry.x_outlet_right - inset;
  int n = 0;
  for (const Vec2& c : centres) n += c.y() >= geometry.y_floor && c.x() > x0 && c.x() < x1;
  return n;
}

double outlet_column_inset(const CraterGeometry& geometry, double diameter) {
  return std::max(diameter, 0.25 * (geometry.x_outlet_right - geometry.x_outlet_left));
}

namespace {

void check_series(Span<double> t, Span<double> n, const char* what) {
  if (t.size() != n.size())
    throw std::invalid_argument(std::string(what) + ": the series must have one value per time");
}

}  // namespace

RateFit fit_rate(Span<double> t, Span<double> n, double t_begin, double t_end) {
  check_series(t, n, "fit_rate");
  RateFit f;
  f.t_begin = t_begin;
  f.t_end = t_end;
  std::vector<double> xs, ys;
  for (std::size_t k = 0; k < t.size(); ++k)
    if (t[k] >= t_begin && t[k] <= t_end && std::isfinite(n[k])) {
      xs.push_back(t[k]);
      ys.push_back(n[k]);
    }
  f.samples = static_cast<int>(xs.size());
  double a = 0.0, b = 0.0;
  if (!fit_line(xs, ys, a, b)) return f;
  f.valid = true;
  f.rate = b;
  f.intercept = a;
  double my = 0.0;
  for (double y : ys) my += y;
  my /= ys.size();
  double ss_tot = 0.0, ss_res = 0.0;
  for (std::size_t k = 0; k < xs.size(); ++k) {
    ss_tot += (ys[k] - my) * (ys[k] - my);
    const double e = ys[k] - (a + b * xs[k]);
    ss_res += e * e;
  }
  f.r_squared = ss_tot > 0.0 ? 1.0 - ss_res / ss_tot : 1.0;
  return f;
}

RateFit steady_outflow_rate(Span<double> t, Span<double> n, double lo_fraction,
                            double hi_fraction) {
  check_series(t, n, "steady_outflow_rate");
  if (!(lo_fraction < hi_fraction))
    throw std::invalid_argument("steady_outflow_rate: lo_fraction " + std::to_string(lo_fraction) +
                                ", hi_fraction " + std::to_string(hi_fraction) + "; expected lo_fraction < hi_fraction");
  RateFit none;
  if (t.empty()) return none;
  const double n0 = n[0];
  double nmax = n0;
  for (double v : n)
    if (std::isfinite(v)) nmax = std::max(nmax, v);
  if (!(nmax > n0)) return none;  // no outflow at all
  const double lo = n0 + lo_fraction * (nmax - n0), hi = n0 + hi_fraction * (nmax - n0);
  double t_begin = kNaN, t_end = kNaN;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (std::isnan(t_begin) && n[k] >= lo) t_begin = t[k];
    if (n[k] >= hi) {
      t_end = t[k];
      break;
    }
  }
  return fit_rate(t, n, t_begin, t_end);
}

FlowStop detect_flow_stop(Span<double> t, Span<double> n_below, Span<double> n_above,
                          const ClogCriteria& criteria) {
  check_series(t, n_below, "detect_flow_stop");
  if (!n_above.empty() && n_above.size() != t.size())
    throw std::invalid_argument("detect_flow_stop: n_above must be empty or one value per time");
  FlowStop s;
  const std::size_t size = t.size();
  // Flow is a new largest count below the floor, as the protocol counts it: a
  // grain rocking across the floor line in the outlet moves n_below up and
  // down and is no flow. `passed`: the largest count up to each sample.
  std::vector<double> passed(n_below.begin(), n_below.end());
  for (std::size_t k = 1; k < size; ++k) passed[k] = std::max(passed[k], passed[k - 1]);
  // Stops are looked for once the flow has started (the first sample above
  // the band about n_below(t_0)); if it never starts, from t_0.
  std::size_t first = 0;
  for (std::size_t k = 1; k < size; ++k)
    if (passed[k] - passed[0] > criteria.tolerance) {
      first = k;
      break;
    }
  for (std::size_t k = first; k < size; ++k) {
    // The samples k .. j that stay within the band above passed[k].
    std::size_t j = k;
    while (j + 1 < size && passed[j + 1] - passed[k] <= criteria.tolerance) ++j;
    if (t[j] - t[k] < criteria.hold_time) continue;
    s.stopped = true;
    s.t_stop = t[k];
    s.count_at_stop = passed[k];
    if (!n_above.empty()) {
      double lowest = n_above[k];
      for (std::size_t q = k; q <= j; ++q) lowest = std::min(lowest, n_above[q]);
      s.above_at_stop = lowest;
      s.clogged = lowest >= criteria.min_above;
    }
    s.resumed = j + 1 < size;
    return s;
  }
  return s;
}

}  // namespace polygran::analysis
