#include "analysis/raggedness.h"

#include <algorithm>
#include <cmath>
#include <complex>

#include <unsupported/Eigen/FFT>

namespace polygran::analysis {

double PowerSpectrum::roughness_mean_square() const {
  double sum = 0.0;
  for (int m = 1; m < size(); ++m) sum += power[m];
  return sum;
}

std::vector<double> slope_residual(const HeightProfile& profile, WallSide wall,
                                   const SlopeMeasurement& slope, SlopeReference reference) {
  std::vector<double> r;
  if (!slope.valid) return r;
  const int n = slope.last_bin - slope.first_bin;
  std::vector<double> s(n), h(n);
  // From the wall to the toe.
  for (int step = 0; step < n; ++step) {
    const int k = wall == WallSide::left ? slope.first_bin + step : slope.last_bin - 1 - step;
    s[step] = std::abs(slope.x_toe - profile.bin_centre(k));
    h[step] = profile.height(k);
  }
  // The equal-area line through the toe, or the fitted one (a single bin is
  // its own line).
  double a = 0.0, b = slope.tan_phi;
  if (reference == SlopeReference::least_squares && !fit_line(s, h, a, b)) {
    a = h[0];
    b = 0.0;
  }
  r.reserve(n);
  for (int k = 0; k < n; ++k) r.push_back(h[k] - (a + b * s[k]));
  return r;
}

PowerSpectrum power_spectrum(Span<double> samples, double bin_width, bool hann_window) {
  PowerSpectrum ps;
  const int n = static_cast<int>(samples.size());
  ps.samples = n;
  ps.bin_width = bin_width;
  ps.base_length = n * bin_width;
  if (n == 0) return ps;
  const double pi = std::acos(-1.0);
  std::vector<double> in(n);
  double g2 = 0.0;
  for (int k = 0; k < n; ++k) {
    double g = 1.0;
    if (hann_window) {
      const double s = std::sin(pi * k / n);
      g = s * s;
    }
    in[k] = g * samples[k];
    g2 += g * g;
  }
  g2 /= n;
  if (!(g2 > 0.0)) g2 = 1.0;  // n == 1 with a Hann window
  std::vector<std::complex<double>> out;
  Eigen::FFT<double> fft;
  fft.fwd(out, in);  // full spectrum, unscaled
  const double norm = 1.0 / (static_cast<double>(n) * n * g2);
  const int modes = n / 2 + 1;
  ps.power.resize(modes);
  for (int m = 0; m < modes; ++m) {
    const bool single = m == 0 || (n % 2 == 0 && m == n / 2);
    ps.power[m] = (single ? 1.0 : 2.0) * std::norm(out[m]) * norm;
  }
  return ps;
}

PowerSpectrum slope_spectrum(const HeightProfile& profile, WallSide wall,
                             const SlopeMeasurement& slope, bool hann_window, SlopeReference reference) {
  if (!slope.valid) return PowerSpectrum();
  const std::vector<double> r = slope_residual(profile, wall, slope, reference);
  PowerSpectrum ps = power_spectrum(r, profile.bin_width, hann_window);
  ps.base_length = slope.base;
  return ps;
}

PowerSpectrum average_spectra(const PowerSpectrum& a, const PowerSpectrum& b) {
  if (a.power.empty()) return b;
  if (b.power.empty()) return a;
  PowerSpectrum ps;
  ps.base_length = 0.5 * (a.base_length + b.base_length);
  ps.bin_width = 0.5 * (a.bin_width + b.bin_width);
  ps.samples = std::min(a.samples, b.samples);
  const int modes = std::min(a.size(), b.size());
  ps.power.resize(modes);
  for (int m = 0; m < modes; ++m) ps.power[m] = 0.5 * (a.power[m] + b.power[m]);
  return ps;
}

}  // namespace polygran::analysis
