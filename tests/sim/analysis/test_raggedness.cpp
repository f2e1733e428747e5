// Raggedness: power spectrum of the outline minus the straight slope (Fig. 10).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "analysis/profile.h"
#include "analysis/raggedness.h"
#include "analysis_test_support.h"

namespace polygran::analysis {
namespace {

using test::kPi;
using test::PolygonSoup;

TEST(PowerSpectrum, SampledSineHasPowerHalfItsSquaredAmplitudeAtItsMode) {
  const int n = 128, m0 = 9;
  const double a = 0.003;
  std::vector<double> r(n);
  for (int k = 0; k < n; ++k) r[k] = a * std::sin(2 * kPi * m0 * k / n + 0.4);
  const PowerSpectrum ps = power_spectrum(r, 0.001);
  ASSERT_EQ(ps.size(), n / 2 + 1);
  EXPECT_NEAR(ps.base_length, 0.128, 1e-15);
  for (int m = 0; m < ps.size(); ++m)
    EXPECT_NEAR(ps.power[m], m == m0 ? a * a / 2 : 0.0, 1e-12 * a * a) << "mode " << m;
}

TEST(PowerSpectrum, ParsevalTheModesSumToTheMeanSquare) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (int n : {64, 101}) {  // even (Nyquist mode counted once) and odd
    std::vector<double> r(n);
    double ms = 0.0;
    for (double& v : r) {
      v = noise(rng);
      ms += v * v;
    }
    ms /= n;
    const PowerSpectrum ps = power_spectrum(r, 1.0);
    double sum = 0.0;
    for (double p : ps.power) sum += p;
    EXPECT_NEAR(sum, ms, 1e-12 * ms) << "n = " << n;
  }
}

TEST(PowerSpectrum, AveragingIsModeByModeOverTheCommonModes) {
  PowerSpectrum a, b;
  a.power = {0.0, 1.0, 2.0, 3.0};
  b.power = {0.0, 3.0, 4.0};
  a.base_length = 1.0;
  b.base_length = 2.0;
  const PowerSpectrum c = average_spectra(a, b);
  EXPECT_EQ(c.power, (std::vector<double>{0.0, 2.0, 3.0}));
  EXPECT_DOUBLE_EQ(c.base_length, 1.5);
  EXPECT_EQ(average_spectra(a, PowerSpectrum()).power, a.power);
}

TEST(SlopeResidual, ExactTriangleLeavesAZeroMeanResidual) {
  const double w = 0.002, L = 0.06, H = 0.04;
  const PolygonSoup s = test::right_triangle(0.0, 0.0, L, H, +1.0);
  const HeightProfile prof = height_profile(s.view(), {}, 0.0, 0.1, w, 0.0);
  const SlopeMeasurement m = measure_slope(prof, WallSide::left);
  const std::vector<double> r = slope_residual(prof, WallSide::left, m);
  ASSERT_EQ(r.size(), 30u);
  double mean = 0.0;
  for (double v : r) mean += v;
  EXPECT_NEAR(mean / r.size(), 0.0, 1e-15);
  // The bin maxima lie on the line shifted by half a bin, the straight slope
  // of Eq. 0.2 is steeper by the factor (1 + w / L): the residual is a ramp
  // of at most tan(phi) w in magnitude.
  for (double v : r) EXPECT_LE(std::abs(v), H / L * w);
  // That ramp is the resolution floor of docs/metrics.md: N values in steps
  // of R / N, R = tan(phi) w, whose rms about their mean is
  // R sqrt((1 - 1 / N^2) / 12).
  double square = 0.0;
  for (double v : r) square += (v - mean / r.size()) * (v - mean / r.size());
  const double N = static_cast<double>(r.size()), R = H / L * w;
  EXPECT_NEAR(std::sqrt(square / N), R * std::sqrt((1.0 - 1.0 / (N * N)) / 12.0), 1e-9 * R);
}

// An outline h(s) over s = 0 .. L from a wall at x_wall (s growing towards
// +x for sx = +1, -x for sx = -1), built from `strips` thin vertical strips
// (convex quadrilaterals) whose tops follow h.
template <class Height>
PolygonSoup strips_under(const Height& h, double x_wall, double sx, double L, int strips) {
  PolygonSoup soup;
  for (int k = 0; k < strips; ++k) {
    const double s0 = L * k / strips, s1 = L * (k + 1) / strips;
    std::vector<Vec2> q = {{x_wall + sx * s0, 0.0},
                           {x_wall + sx * s1, 0.0},
                           {x_wall + sx * s1, h(s1)},
                           {x_wall + sx * s0, h(s0)}};
    if (sx < 0) std::reverse(q.begin(), q.end());
    soup.add(q);
  }
  return soup;
}

// A straight slope that ends h0 above the floor at the end of its range (the
// outlet's edge, where the material reaches it): h(s) = H - (H - h0) s / L.
// The line of Eq. 0.2 ends at 0 at the toe, so its residual is the ramp
// -h0 + 2 h0 s / L (same area: tan(phi) = (H + h0) / L), of rms h0 / sqrt(3),
// roughness that no grain has; the least-squares line takes the outline
// exactly (the bin tops, at the bins' wall-side edges, lie on a line too).
class StraightSlopeAboveTheFloor : public ::testing::TestWithParam<WallSide> {};

TEST_P(StraightSlopeAboveTheFloor, LeavesTheEqualAreaLineARampAndTheFittedLineNothing) {
  const WallSide wall = GetParam();
  const double w = 0.0005, L = 0.05, H = 0.03, h0 = 0.002;
  const double x_wall = wall == WallSide::left ? 0.0 : L;
  const double sx = wall == WallSide::left ? 1.0 : -1.0;
  auto h = [&](double s) { return H - (H - h0) * s / L; };
  const PolygonSoup soup = strips_under(h, x_wall, sx, L, 200);
  const HeightProfile prof = height_profile(soup.view(), {}, 0.0, L, w, 0.0);
  const SlopeMeasurement m = measure_slope(prof, wall);
  ASSERT_TRUE(m.valid);
  ASSERT_NEAR(m.base, L, 1e-12);  // the material reaches the end of the range
  auto rms = [](const std::vector<double>& r) {
    double mean = 0.0, square = 0.0;
    for (double v : r) mean += v;
    mean /= r.size();
    for (double v : r) square += (v - mean) * (v - mean);
    return std::sqrt(square / r.size());
  };
  const std::vector<double> paper = slope_residual(prof, wall, m, SlopeReference::equal_area);
  const std::vector<double> fitted = slope_residual(prof, wall, m, SlopeReference::least_squares);
  ASSERT_EQ(paper.size(), 100u);
  ASSERT_EQ(fitted.size(), 100u);
  // The ramp, give or take the bins' own ramp of rise tan(phi) w.
  EXPECT_NEAR(rms(paper), h0 / std::sqrt(3.0), (H - h0) / L * w);
  EXPECT_LT(rms(fitted), 1e-12 * H);
  for (double v : fitted) EXPECT_NEAR(v, 0.0, 1e-12 * H);
  // Through the spectrum: the fitted reference leaves no mode.
  const PowerSpectrum ps = slope_spectrum(prof, wall, m, false, SlopeReference::least_squares);
  EXPECT_LT(std::sqrt(ps.roughness_mean_square()), 1e-12 * H);
  EXPECT_NEAR(std::sqrt(slope_spectrum(prof, wall, m).roughness_mean_square()), rms(paper), 1e-12 * H);
}

INSTANTIATE_TEST_SUITE_P(Crater, StraightSlopeAboveTheFloor, ::testing::Values(WallSide::left, WallSide::right),
                         [](const ::testing::TestParamInfo<WallSide>& i) {
                           return i.param == WallSide::left ? std::string("A") : std::string("B");
                         });

struct RoughCase {
  int mode;
  bool hann;
  WallSide wall;
};

class RoughSlopeTest : public ::testing::TestWithParam<RoughCase> {};

// A slope h(s) = tan(phi) (L - s) + a sin(2 pi m0 s / L), s the distance from
// the wall, built from thin vertical strips (convex quadrilaterals) whose tops
// follow h. With m0 whole periods over the base the sine adds no area, and
// a 2 pi m0 / L = 0.3 tan(phi) keeps h falling, so the toe stays at L and
// every bin's maximum is h at the bin's wall-side edge s_k = k w: the
// residual is the sine sampled exactly at N = L / w points plus the ramp of
// the bin bias, which rises by R = tan(phi) w over the base (the straight
// slope of Eq. 0.2 is steeper by 1 + w / L, the samples sit half a bin
// wall-side of the centres). A ramp of rise R has the one-sided power
// R^2 / (2 N^2 sin^2(pi m / N)) at mode m, the sampled sine a^2 / 2 at m0
// only. So the spectrum must peak at q = m0 (in 1/l), carry a^2 / 2 there up
// to the ramp's cross term, and nothing but the ramp elsewhere. A Hann window
// spreads the sine over m0 - 1 .. m0 + 1 (1/6, 2/3, 1/6 of a^2 / 2).
TEST_P(RoughSlopeTest, SineRoughnessPeaksAtItsWavenumber) {
  const RoughCase c = GetParam();
  const int m0 = c.mode;
  const double w = 0.0005, L = 0.1, tanphi = std::tan(30 * kPi / 180);
  const int n = 200;  // bins under the slope
  const double a = 0.3 * tanphi * L / (2 * kPi * m0);
  const double x_wall = c.wall == WallSide::left ? 0.0 : 0.12;
  const double sx = c.wall == WallSide::left ? 1.0 : -1.0;
  auto h = [&](double s) {
    return s >= L ? 0.0 : tanphi * (L - s) + a * std::sin(2 * kPi * m0 * s / L);
  };
  const PolygonSoup soup = strips_under(h, x_wall, sx, L, 2 * n);
  const double x0 = c.wall == WallSide::left ? 0.0 : -0.02;
  const double x1 = x0 + 0.14;
  const HeightProfile prof = height_profile(soup.view(), {}, x0, x1, w, 0.0);
  const SlopeMeasurement m = measure_slope(prof, c.wall);
  ASSERT_TRUE(m.valid);
  ASSERT_NEAR(m.base, L, 1e-12);
  const PowerSpectrum ps = slope_spectrum(prof, c.wall, m, c.hann);
  ASSERT_EQ(ps.samples, n);
  EXPECT_NEAR(ps.base_length, L, 1e-12);
  int peak = 1;
  for (int k = 1; k < ps.size(); ++k)
    if (ps.power[k] > ps.power[peak]) peak = k;
  EXPECT_EQ(peak, m0);
  const double expected = a * a / 2;
  const double R = tanphi * w;
  auto ramp_power = [&](int k) {
    const double s = std::sin(kPi * k / n);
    return R * R / (2.0 * n * n * s * s);
  };
  if (!c.hann) {
    // |S + Q|^2 with |S| = a N / 2 (sine) and |Q| = R / (2 sin(pi m0 / N)) (ramp).
    const double S = a * n / 2, Q = R / (2 * std::sin(kPi * m0 / n));
    const double tol = 2.0 * (2 * S * Q + Q * Q) / (double(n) * n) + 1e-12 * expected;
    EXPECT_NEAR(ps.power[m0], expected, tol);
    for (int k = 1; k < ps.size(); ++k) {
      if (k == m0) continue;
      EXPECT_LE(ps.power[k], ramp_power(k) * (1 + 1e-6) + 1e-12 * expected) << "mode " << k;
    }
  } else {
    const double band = ps.power[m0 - 1] + ps.power[m0] + ps.power[m0 + 1];
    EXPECT_NEAR(band, expected, 0.05 * expected);
    EXPECT_NEAR(ps.power[m0], expected * 2.0 / 3.0, 0.05 * expected);
  }
}

INSTANTIATE_TEST_SUITE_P(Crater, RoughSlopeTest,
                         ::testing::Values(RoughCase{3, false, WallSide::left},
                                           RoughCase{7, false, WallSide::left},
                                           RoughCase{16, false, WallSide::right},
                                           RoughCase{7, true, WallSide::left},
                                           RoughCase{16, true, WallSide::right}));

TEST(SlopeSpectrum, InvalidSlopeGivesAnEmptySpectrum) {
  const HeightProfile prof = height_profile(PolygonSoup().view(), {}, 0.0, 0.1, 0.002, 0.0);
  const SlopeMeasurement m = measure_slope(prof, WallSide::left);
  EXPECT_TRUE(slope_spectrum(prof, WallSide::left, m).power.empty());
}

}  // namespace
}  // namespace polygran::analysis
