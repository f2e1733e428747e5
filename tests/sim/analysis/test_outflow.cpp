// Outflow rate and clog detection on plain time series (Sec. 5, Fig. 8).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "analysis/crater.h"
#include "analysis/outflow.h"
#include "analysis_test_support.h"

namespace polygran::analysis {
namespace {


struct Series {
  std::vector<double> t, below, above;
};

// Samples every dt from 0 to t_max: no outflow until t_open, then `rate`
// particles/s (whole particles: floor) until t_stop, then a plateau.
// `above` is the count above the outlet: above_flow while flowing, above_stop after.
Series discharge(double rate, double t_open, double t_stop, double t_max, double above_flow,
                 double above_stop, double dt = 0.005) {
  Series s;
  const int n = static_cast<int>(std::round(t_max / dt));
  for (int k = 0; k <= n; ++k) {
    const double t = k * dt;
    const double tt = std::clamp(t, t_open, t_stop);
    s.t.push_back(t);
    s.below.push_back(std::floor(rate * (tt - t_open) + 1e-9));
    s.above.push_back(t < t_stop ? above_flow : above_stop);
  }
  return s;
}

class OutflowRateTest : public ::testing::TestWithParam<double> {};

TEST_P(OutflowRateTest, SteadyPartOfALinearDischargeGivesItsRate) {
  const double rate = GetParam();
  // Exact linear counts (not rounded): the fit must be exact.
  Series s;
  for (int k = 0; k <= 400; ++k) {
    const double t = k * 0.005;
    s.t.push_back(t);
    s.below.push_back(rate * (std::clamp(t, 0.2, 1.2) - 0.2));
  }
  const RateFit f = steady_outflow_rate(s.t, s.below);
  ASSERT_TRUE(f.valid);
  EXPECT_NEAR(f.rate, rate, 1e-9 * rate);
  EXPECT_NEAR(f.r_squared, 1.0, 1e-12);
  // The window: from 20 % to 80 % of the drained count, inside the ramp.
  EXPECT_NEAR(f.t_begin, 0.2 + 0.2 * 1.0, 0.005 + 1e-9);
  EXPECT_NEAR(f.t_end, 0.2 + 0.8 * 1.0, 0.005 + 1e-9);
  // Whole-particle counts: the rate to within one particle over the window.
  const Series q = discharge(rate, 0.2, 1.2, 2.0, 10, 10);
  const RateFit g = steady_outflow_rate(q.t, q.below);
  EXPECT_NEAR(g.rate, rate, 1.0 / (g.t_end - g.t_begin));
}

INSTANTIATE_TEST_SUITE_P(Crater, OutflowRateTest, ::testing::Values(50.0, 150.0, 400.0));

// A clog that breaks: 100 /s, a plateau of 0.3 s with material over the
// outlet, then 400 /s (cohesion switched off). The rate is the flow's before
// its first stop, fitted exactly (linear counts); a window of 20-80 % of the
// final count would straddle the plateau and fit neither flow.
TEST(OutflowRate, IsThatOfTheFlowBeforeItsFirstStop) {
  OutflowSeries series;
  for (int k = 0; k <= 300; ++k) {
    const double t = k * 0.005;
    const double first = 100.0 * (std::clamp(t, 0.1, 0.5) - 0.1);
    const double second = 400.0 * (std::clamp(t, 0.8, 1.2) - 0.8);
    series.t.push_back(t);
    series.below.push_back(first + second);
    series.above.push_back(t < 1.2 ? 20.0 : 0.0);
  }
  ClogCriteria c;
  c.hold_time = 0.2;
  const OutflowMeasurements o = measure_outflow(series, c);
  ASSERT_TRUE(o.stop.stopped);
  EXPECT_TRUE(o.stop.clogged);
  EXPECT_TRUE(o.stop.resumed);
  ASSERT_TRUE(o.rate.valid);
  EXPECT_NEAR(o.rate.rate, 100.0, 1e-9 * 100.0);
  EXPECT_LE(o.rate.t_end, o.stop.t_stop);
  // Without the stop the same fit spans the plateau.
  const RateFit across = steady_outflow_rate(series.t, series.below);
  EXPECT_GT(std::abs(across.rate - 100.0), 10.0);
}

// The law changed (k_coh set to 0) before the series' own stop: the fit ends
// there. A change before anything left the box leaves no rate to fit.
TEST(OutflowRate, EndsWhereTheLawChanged) {
  OutflowSeries series;
  for (int k = 0; k <= 200; ++k) {
    const double t = k * 0.005;
    series.t.push_back(t);
    // 100 /s until 0.4 s, then 300 /s (k_coh = 0 at 0.4 s) until 0.8 s.
    series.below.push_back(100.0 * (std::clamp(t, 0.1, 0.4) - 0.1) + 300.0 * (std::clamp(t, 0.4, 0.8) - 0.4));
    series.above.push_back(t < 0.8 ? 20.0 : 0.0);
  }
  const OutflowMeasurements o = measure_outflow(series, ClogCriteria(), 0.2, 0.8, 0.4);
  ASSERT_TRUE(o.rate.valid);
  EXPECT_NEAR(o.rate.rate, 100.0, 1e-9 * 100.0);
  EXPECT_LE(o.rate.t_end, 0.4);
  const OutflowMeasurements early = measure_outflow(series, ClogCriteria(), 0.2, 0.8, 0.05);
  EXPECT_FALSE(early.rate.valid);
}

// The paper's Fig. 8 protocol: nothing leaves through the clogged outlet
// (20 grains over it) until k_coh is set to 0 at 0.25 s, after which 200
// grains drain at 400 /s. The clog is the configured law's; the flow that
// k_coh = 0 started does not hide it (searched over the whole series, the
// first change of the count would come only after 0.25 s, and the flow then
// ends drained).
TEST(FlowStop, AClogAnsweredByKcohZeroIsFoundBeforeTheLawChanged) {
  OutflowSeries series;
  for (int k = 0; k <= 200; ++k) {
    const double t = k * 0.005;
    const double below = 400.0 * (std::clamp(t, 0.3, 0.8) - 0.3);
    series.t.push_back(t);
    series.below.push_back(below);
    series.above.push_back(t < 0.3 ? 20.0 : std::max(0.0, 20.0 - below));
  }
  const double law_changed = 0.25;
  const OutflowMeasurements o = measure_outflow(series, ClogCriteria(), 0.2, 0.8, law_changed);
  ASSERT_TRUE(o.stop.stopped);
  EXPECT_TRUE(o.stop.clogged);
  EXPECT_FALSE(o.stop.resumed);  // the flow after k_coh = 0 is unclogged_after_k_coh_zero's
  EXPECT_DOUBLE_EQ(o.stop.t_stop, 0.0);
  EXPECT_EQ(o.stop.above_at_stop, 20.0);
  EXPECT_FALSE(o.rate.valid);  // nothing left before the law changed
  // Over the whole series the same samples show a drained crater.
  const FlowStop whole = detect_flow_stop(series.t, series.below, series.above);
  ASSERT_TRUE(whole.stopped);
  EXPECT_FALSE(whole.clogged);
}

TEST(OutflowRate, ExplicitWindowAndNoOutflow) {
  const Series s = discharge(100.0, 0.0, 1.0, 1.5, 5, 5);
  const RateFit f = fit_rate(s.t, s.below, 0.0975, 0.9025);  // samples 0.1 .. 0.9
  EXPECT_NEAR(f.rate, 100.0, 1.0 / 0.8);
  EXPECT_EQ(f.samples, 161);
  const std::vector<double> t = {0, 1, 2}, flat = {3, 3, 3};
  EXPECT_FALSE(steady_outflow_rate(t, flat).valid);
  EXPECT_THROW(fit_rate(t, std::vector<double>{1, 2}, 0, 1), std::invalid_argument);
}

TEST(FlowStop, PlateauWithMaterialAboveTheOutletIsAClog) {
  const Series s = discharge(150.0, 0.1, 0.8, 2.0, 30, 25);
  ClogCriteria c;
  c.hold_time = 0.2;
  const FlowStop f = detect_flow_stop(s.t, s.below, s.above, c);
  EXPECT_TRUE(f.stopped);
  EXPECT_TRUE(f.clogged);
  EXPECT_FALSE(f.resumed);
  // The count reaches its final value floor(150 * 0.7) = 105 at t = 0.8,
  // within one sample (and one particle's worth of time, 1/150 s) before it.
  EXPECT_NEAR(f.t_stop, 0.8, 1.0 / 150 + 0.005);
  EXPECT_LE(f.t_stop, 0.8 + 1e-9);
  EXPECT_EQ(f.count_at_stop, 105);
  EXPECT_EQ(f.above_at_stop, 25);
}

TEST(FlowStop, PlateauWithNothingAboveTheOutletIsADrainedCrater) {
  const Series s = discharge(150.0, 0.1, 0.8, 2.0, 30, 0);
  const FlowStop f = detect_flow_stop(s.t, s.below, s.above);
  EXPECT_TRUE(f.stopped);
  EXPECT_FALSE(f.clogged);
  const FlowStop g = detect_flow_stop(s.t, s.below, {});
  EXPECT_TRUE(g.stopped);
  EXPECT_FALSE(g.clogged);
}

TEST(FlowStop, StallShorterThanTheHoldTimeIsNoStop) {
  // Flow, a 0.05 s stall, flow again until the end.
  Series s;
  double n = 0;
  for (int k = 0; k <= 200; ++k) {
    s.t.push_back(k * 0.005);
    if (k < 61 || k > 69) n += 1;  // no grain leaves in samples 61 .. 69 (0.305 .. 0.345 s)
    s.below.push_back(n);
    s.above.push_back(20);
  }
  ClogCriteria c;
  c.hold_time = 0.1;
  EXPECT_FALSE(detect_flow_stop(s.t, s.below, s.above, c).stopped);
  c.hold_time = 0.04;  // the same stall is a clog that breaks up again
  const FlowStop f = detect_flow_stop(s.t, s.below, s.above, c);
  EXPECT_TRUE(f.stopped);
  EXPECT_TRUE(f.clogged);
  EXPECT_TRUE(f.resumed);
  EXPECT_NEAR(f.t_stop, 0.3, 1e-9);
}

// A stop is a clog only if material stays over the outlet throughout the
// stop: the fewest grains above it during the plateau decide, not those at
// its start or end (a grain rolling in after the crater drained, or an arch
// that let its grains through and was refilled).
class ClogJudgedOverThePlateau : public ::testing::TestWithParam<std::vector<double>> {};

TEST_P(ClogJudgedOverThePlateau, ByTheFewestGrainsAboveTheOutlet) {
  const std::vector<double>& above_on_plateau = GetParam();
  OutflowSeries s;
  for (int k = 0; k < 10; ++k) {  // flow: 10 samples, one grain each
    s.t.push_back(0.01 * k);
    s.below.push_back(k);
    s.above.push_back(5);
  }
  for (std::size_t k = 0; k < above_on_plateau.size(); ++k) {  // the plateau: 0.25 s
    s.t.push_back(0.1 + 0.05 * static_cast<double>(k));
    s.below.push_back(10);
    s.above.push_back(above_on_plateau[k]);
  }
  ClogCriteria c;
  c.hold_time = 0.2;
  const FlowStop f = detect_flow_stop(s.t, s.below, s.above, c);
  ASSERT_TRUE(f.stopped);
  double fewest = above_on_plateau[0];
  for (double a : above_on_plateau) fewest = std::min(fewest, a);
  EXPECT_EQ(f.above_at_stop, fewest);
  EXPECT_EQ(f.clogged, fewest >= 1.0);
}

INSTANTIATE_TEST_SUITE_P(Plateaus, ClogJudgedOverThePlateau,
                         ::testing::Values(std::vector<double>{5, 5, 0, 0, 5, 5},  // emptied, refilled
                                           std::vector<double>{0, 0, 0, 0, 0, 1},  // drained, one rolls in
                                           std::vector<double>{5, 5, 5, 5, 5, 0},  // the arch let go at the end
                                           std::vector<double>{5, 4, 3, 3, 4, 5}));  // a clog throughout

// A grain rocking across y_floor in the outlet (glued to its edge) moves the
// count up and down: only a new largest count is flow, so the plateau at 50
// with +-1 jitter is a stop from the first 51 on (it was flow at every rise,
// and the clog went unseen); a tolerance of one grain starts it at the 50.
TEST(FlowStop, AGrainRockingAcrossTheFloorLineIsNoFlow) {
  Series s;
  for (int k = 0; k <= 100; ++k) {
    s.t.push_back(k * 0.01);
    s.below.push_back(k < 20 ? 2.5 * k : 50 + (k % 2));
    s.above.push_back(8);
  }
  ClogCriteria c;
  c.hold_time = 0.5;
  const FlowStop f = detect_flow_stop(s.t, s.below, s.above, c);
  EXPECT_TRUE(f.stopped);
  EXPECT_TRUE(f.clogged);
  EXPECT_FALSE(f.resumed);
  EXPECT_NEAR(f.t_stop, 0.21, 1e-9);
  EXPECT_EQ(f.count_at_stop, 51);
  c.tolerance = 1.0;
  const FlowStop g = detect_flow_stop(s.t, s.below, s.above, c);
  EXPECT_TRUE(g.stopped);
  EXPECT_NEAR(g.t_stop, 0.2, 1e-9);
  EXPECT_EQ(g.count_at_stop, 50);
}

TEST(OutflowCounts, BelowFloorAndAboveOutletWithTheProtocolsInset) {
  const CraterGeometry g = test::test_crater();  // floor at 0.1, outlet 0.09..0.11
  const std::vector<Vec2> centres{Vec2(0.1, 0.05),   Vec2(0.02, 0.01),  // below the floor
                                  Vec2(0.1, 0.1),                       // on it: above
                                  Vec2(0.1, 0.13),   Vec2(0.092, 0.5),  // in the column, any height
                                  Vec2(0.05, 0.105), Vec2(0.11, 0.105), Vec2(0.09, 0.2)};
  EXPECT_EQ(count_below_floor(centres, g), 2);
  EXPECT_EQ(count_above_outlet(centres, g, 0.0), 3);    // the outlet's edges are not inside
  EXPECT_EQ(count_above_outlet(centres, g, 0.005), 2);  // 0.092 is within the inset
  // Beside the outlet nothing counts, however close to the floor.
  EXPECT_EQ(count_above_outlet(std::vector<Vec2>{Vec2(0.0895, 0.1001), Vec2(0.1105, 0.1)}, g, 0.0), 0);
}

// The protocol's column is the outlet's middle half, at least a diameter in
// from each edge: a cluster stuck to an edge of an open outlet (centres a
// grain or two inside it) is not material over the outlet; grains over its
// middle are.
TEST(OutflowCounts, TheProtocolsColumnIsTheMiddleHalfOfTheOutletAndADiameterInAtLeast) {
  const CraterGeometry g = test::test_crater();  // outlet 0.09..0.11, 20 mm wide
  EXPECT_DOUBLE_EQ(outlet_column_inset(g, 1e-3), 0.005);  // wide against d: a quarter of it
  EXPECT_DOUBLE_EQ(outlet_column_inset(g, 8e-3), 8e-3);   // narrow against d: one diameter
  const double d = 1e-3;
  const std::vector<Vec2> stuck_to_the_edge{Vec2(0.0915, 0.1005), Vec2(0.0925, 0.1015), Vec2(0.1085, 0.1005)};
  EXPECT_EQ(count_above_outlet(stuck_to_the_edge, g, outlet_column_inset(g, d)), 0);
  EXPECT_EQ(count_above_outlet(stuck_to_the_edge, g, d), 3);  // all counted with the old inset of one diameter
  const std::vector<Vec2> over_the_middle{Vec2(0.1, 0.1005), Vec2(0.097, 0.102)};
  EXPECT_EQ(count_above_outlet(over_the_middle, g, outlet_column_inset(g, d)), 2);
}

}  // namespace
}  // namespace polygran::analysis
