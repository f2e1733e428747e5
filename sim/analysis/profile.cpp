#include "analysis/profile.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace polygran::analysis {

namespace {

// A bin is bare floor at heights up to the threshold, plus an allowance of
// 1e-9 bin widths for the rounding of edges that end on a bin boundary.
bool bare(double height, double threshold, double bin_width) {
  return height <= threshold + 1e-9 * bin_width;
}

bool too_fast(const GrainsView& g, int p, double max_speed) {
  if (!(max_speed > 0.0) || g.velocity.size() != static_cast<std::size_t>(g.size())) return false;
  return g.velocity[p].norm() > max_speed;
}

}  // namespace

std::vector<int> region_labels(const GrainsView& grains, const CraterGeometry& geometry,
                               double max_speed) {
  const CraterGeometry& g = geometry;
  const double cl = g.collect_left(), cr = g.collect_right();
  std::vector<int> labels(grains.size(), kRegionNone);
  for (int p = 0; p < grains.size(); ++p) {
    if (too_fast(grains, p, max_speed)) continue;
    const double x = grains.position[p].x(), y = grains.position[p].y();
    if (y >= g.y_floor) {
      if (x >= g.x_left && x < g.x_outlet_left)
        labels[p] = kRegionA;
      else if (x >= g.x_outlet_right && x <= g.x_right)
        labels[p] = kRegionB;
    } else if (y >= g.y_collect && x >= cl && x <= cr) {
      labels[p] = kRegionC;
    }
  }
  return labels;
}

std::vector<unsigned char> in_box_mask(const GrainsView& grains, const CraterGeometry& geometry,
                                       double max_speed) {
  std::vector<unsigned char> mask(grains.size(), 0);
  for (int p = 0; p < grains.size(); ++p) {
    const double x = grains.position[p].x(), y = grains.position[p].y();
    mask[p] = y >= geometry.y_floor && x >= geometry.x_left && x <= geometry.x_right &&
              !too_fast(grains, p, max_speed);
  }
  return mask;
}

std::vector<unsigned char> region_mask(Span<int> labels, int region) {
  std::vector<unsigned char> mask(labels.size(), 0);
  for (std::size_t p = 0; p < labels.size(); ++p) mask[p] = labels[p] == region;
  return mask;
}

double HeightProfile::height(int k) const {
  const double t = top[k];
  if (std::isnan(t)) return 0.0;
  return std::max(0.0, t - base);
}

HeightProfile height_profile(const GrainsView& grains, Span<unsigned char> include,
                             double x_begin, double x_end, double max_bin_width, double base) {
  if (!(x_end > x_begin) || !(max_bin_width > 0.0) || !std::isfinite(x_end - x_begin))
    throw std::invalid_argument("height_profile: need x_end > x_begin and a positive bin width");
  if (!include.empty() && include.size() != static_cast<std::size_t>(grains.size()))
    throw std::invalid_argument("height_profile: include must have one entry per particle");
  const double extent = x_end - x_begin;
  // The bins tile the range exactly; the small slack keeps an extent that is
  // a whole number of requested widths from gaining a bin by rounding.
  const int n = std::max(1, static_cast<int>(std::ceil(extent / max_bin_width - 1e-9)));
  HeightProfile prof;
  prof.x_begin = x_begin;
  prof.bin_width = extent / n;
  prof.base = base;
  prof.top.assign(n, kNaN);
  const double w = prof.bin_width;

  auto raise = [&](int k, double y) {
    double& t = prof.top[k];
    if (std::isnan(t) || y > t) t = y;
  };

  for (int p = 0; p < grains.size(); ++p) {
    if (!include.empty() && !include[p]) continue;
    const Vec2* c = grains.polygon(p);
    const int m = grains.polygon_size(p);
    for (int e = 0; e < m; ++e) {
      Vec2 a = c[e], b = c[(e + 1) % m];
      if (a.x() > b.x()) std::swap(a, b);
      if (!a.allFinite() || !b.allFinite()) continue;
      if (b.x() < x_begin || a.x() > x_end) continue;
      // Closed bins: an end exactly on a bin edge belongs to both bins.
      const int k_lo = std::max(0, static_cast<int>(std::ceil((a.x() - x_begin) / w)) - 1);
      const int k_hi = std::min(n - 1, static_cast<int>(std::floor((b.x() - x_begin) / w)));
      const double dx = b.x() - a.x();
      for (int k = k_lo; k <= k_hi; ++k) {
        const double lo = std::max(a.x(), prof.bin_lo(k));
        const double hi = std::min(b.x(), k == n - 1 ? x_end : prof.bin_hi(k));
        if (lo > hi) continue;
        if (dx <= 0.0) {
          raise(k, std::max(a.y(), b.y()));
        } else {
          const double slope = (b.y() - a.y()) / dx;
          raise(k, std::max(a.y() + (lo - a.x()) * slope, a.y() + (hi - a.x()) * slope));
        }
      }
    }
  }
  return prof;
}

bool fit_line(Span<double> x, Span<double> y, double& a, double& b) {
  if (x.size() != y.size())
    throw std::invalid_argument("fit_line: " + std::to_string(x.size()) + " x values and " +
                                std::to_string(y.size()) + " y values; expected one y per x");
  const std::size_t n = x.size();
  if (n < 2) return false;
  double mx = 0.0, my = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    mx += x[k];
    my += y[k];
  }
  mx /= n;
  my /= n;
  double sxx = 0.0, sxy = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    sxx += (x[k] - mx) * (x[k] - mx);
    sxy += (x[k] - mx) * (y[k] - my);
  }
  if (!(sxx > 0.0)) return false;
  b = sxy / sxx;
  a = my - b * mx;
  return true;
}

namespace {

// Least-squares slope of the bins whose centres lie in [x_lo, x_hi].
bool fit_bins(const HeightProfile& prof, int k_begin, int k_end, double x_lo, double x_hi,
              double& slope, int& points) {
  std::vector<double> xs, ys;
  for (int k = k_begin; k < k_end; ++k) {
    const double xc = prof.bin_centre(k);
    if (xc < x_lo || xc > x_hi) continue;
    xs.push_back(xc);
    ys.push_back(prof.height(k));
  }
  points = static_cast<int>(xs.size());
  double a = 0.0;
  return fit_line(xs, ys, a, slope);
}

}  // namespace

SlopeMeasurement measure_slope(const HeightProfile& profile, WallSide wall,
                               const SlopeOptions& options) {
  SlopeMeasurement s;
  const int n = profile.size();
  const double w = profile.bin_width;
  const bool left = wall == WallSide::left;
  auto bin = [&](int step) { return left ? step : n - 1 - step; };

  bool material = false;
  int end = n;  // steps from the wall under the slope
  for (int step = 0; step < n; ++step) {
    if (!bare(profile.height(bin(step)), options.floor_threshold, w)) {
      material = true;
    } else if (material) {
      end = step;
      break;
    }
  }
  s.x_wall = left ? profile.x_begin : profile.x_end();
  if (!material) return s;

  double sum = 0.0;
  for (int step = 0; step < end; ++step) sum += profile.height(bin(step));
  s.base = end * w;
  s.area = sum * w;
  s.x_toe = left ? profile.x_begin + s.base : profile.x_end() - s.base;
  s.first_bin = left ? 0 : n - end;
  s.last_bin = left ? end : n;
  s.tan_phi = 2.0 * s.area / (s.base * s.base);
  s.angle = std::atan(s.tan_phi);
  s.valid = s.base > 0.0 && s.area > 0.0;

  const double margin = options.fit_margin * s.base;
  const double x_lo = std::min(s.x_wall, s.x_toe) + margin;
  const double x_hi = std::max(s.x_wall, s.x_toe) - margin;
  double slope = 0.0;
  if (fit_bins(profile, s.first_bin, s.last_bin, x_lo, x_hi, slope, s.fit_points)) {
    s.fit_slope = slope;
    s.fit_angle = std::atan(left ? -slope : slope);
  }
  return s;
}

HeapMeasurement measure_heap(const HeightProfile& profile, const SlopeOptions& options) {
  HeapMeasurement h;
  const int n = profile.size();
  const double w = profile.bin_width;
  double hmax = 0.0;
  for (int k = 0; k < n; ++k) hmax = std::max(hmax, profile.height(k));
  if (!(hmax > 0.0) || bare(hmax, options.floor_threshold, w)) return h;
  // The peak: of several bins at the maximum, the middle one (a bin between
  // two equal maxima may be lower than both).
  std::vector<int> highest;
  for (int k = 0; k < n; ++k)
    if (profile.height(k) == hmax) highest.push_back(k);
  const int p = highest[(highest.size() - 1) / 2];
  h.peak_bin = p;
  h.x_peak = profile.bin_centre(p);
  h.height = profile.height(p);

  auto flank = [&](bool is_left) {
    FlankMeasurement f;
    const int dir = is_left ? -1 : 1;
    int foot = -1;  // the first bare bin, or -1
    double sum = 0.5 * h.height;
    for (int k = p + dir; k >= 0 && k < n; k += dir) {
      const double v = profile.height(k);
      if (bare(v, options.floor_threshold, w)) {
        foot = k;
        break;
      }
      sum += v;
    }
    if (is_left)
      f.x_foot = foot >= 0 ? profile.bin_hi(foot) : profile.x_begin;
    else
      f.x_foot = foot >= 0 ? profile.bin_lo(foot) : profile.x_end();
    f.base = std::abs(h.x_peak - f.x_foot);
    f.area = sum * w;
    if (f.base > 0.0) {
      f.tan_phi = 2.0 * f.area / (f.base * f.base);
      f.angle = std::atan(f.tan_phi);
      f.valid = f.area > 0.0;
    }
    const int k_begin = is_left ? (foot >= 0 ? foot + 1 : 0) : p + 1;
    const int k_end = is_left ? p : (foot >= 0 ? foot : n);
    const double margin = options.fit_margin * f.base;
    const double x_lo = std::min(f.x_foot, h.x_peak) + margin;
    const double x_hi = std::max(f.x_foot, h.x_peak) - margin;
    double slope = 0.0;
    if (fit_bins(profile, k_begin, k_end, x_lo, x_hi, slope, f.fit_points)) {
      f.fit_slope = slope;
      f.fit_angle = std::atan(is_left ? slope : -slope);
    }
    return f;
  };
  h.left = flank(true);
  h.right = flank(false);

  auto mean_valid = [](const FlankMeasurement& a, const FlankMeasurement& b, double FlankMeasurement::*f) {
    const bool va = a.valid && std::isfinite(a.*f), vb = b.valid && std::isfinite(b.*f);
    if (va && vb) return 0.5 * (a.*f + b.*f);
    if (va) return a.*f;
    if (vb) return b.*f;
    return kNaN;
  };
  h.angle = mean_valid(h.left, h.right, &FlankMeasurement::angle);
  h.fit_angle = mean_valid(h.left, h.right, &FlankMeasurement::fit_angle);
  h.valid = h.left.valid || h.right.valid;
  return h;
}

}  // namespace polygran::analysis
