// Plots with VTK's Charts on the off-screen context, and the CSV tables.
#include <array>
#include <cmath>
#include <limits>
#include <optional>

#include <gtest/gtest.h>

#include "fixtures.h"
#include "image_compare.h"
#include "vis/figure_builder.h"
#include "vis/plots.h"

namespace polygran::vis {
namespace {

const char* kSweep =
    "# a sweep: one row per run\n"
    "k_coh_configured[N/m],angle_of_repose_A[deg],angle_of_repose_B[deg],angle_of_repose_C[deg],"
    "contact_length_mean[d],contacts_per_particle_ABC,"
    "contact_persistence_particles_C,series\n"
    "0,21,22,15,0.010,3.9,0.20,poly15\n"
    "5e4,23,24,17,0.020,4.0,0.30,poly15\n"
    "1e5,26,27,19,0.031,4.2,0.41,poly15\n"
    "2e5,31,30,21,0.050,4.5,0.55,poly15\n"
    "3.5e5,38,36,24,0.090,4.9,0.70,poly15\n"
    "0,20,21,14,0.011,3.95,0.22,mono15\n"
    "1e5,25,26,18,0.032,4.05,0.42,mono15\n"
    "3.5e5,37,37,nan,0.085,4.1,0.66,mono15\n";

std::vector<LabelledTable> spectra() {
  std::vector<LabelledTable> runs;
  for (double k : {0.0, 1e5, 3.5e5}) {
    std::string csv = "mode,wavenumber[1/l],power_A[d^2],power_B[d^2],power_AB[d^2]\n";
    for (int m = 0; m < 40; ++m) {
      const double p = (0.01 + k * 1e-6) * std::pow(m + 1.0, -1.5);
      csv += std::to_string(m) + "," + std::to_string(m) + ",1,1," + std::to_string(p) + "\n";
    }
    runs.push_back({k_coh_label(k), parse_csv(csv)});
  }
  return runs;
}

PlotOptions small() {
  PlotOptions o;
  o.width = 480;
  o.height = 360;
  return o;
}

void expect_baseline(const Figure& f, const std::string& name) {
  const test::Comparison c = test::compare_with_baseline(f, name);
  EXPECT_TRUE(c.passed) << c.message;
  if (c.passed) std::printf("%s\n", c.message.c_str());
}

int count_near(const Figure& f, const Rgb& c, int tol = 10) {
  int n = 0;
  for (int j = 0; j < f.height(); ++j)
    for (int i = 0; i < f.width(); ++i) {
      const auto p = f.pixel(i, j);
      if (std::abs(p[0] - c.r8()) <= tol && std::abs(p[1] - c.g8()) <= tol && std::abs(p[2] - c.b8()) <= tol) ++n;
    }
  return n;
}

TEST(Csv, ParsesHeaderUnitsCommentsAndQuotes) {
  const Table t = parse_csv("# comment\n\na[m], \"b, c\" ,name\n1, 2.5,\"x \"\"y\"\"\"\nnan,inf,z\n3,,w\n");
  ASSERT_EQ(t.columns.size(), 3u);
  EXPECT_EQ(t.columns[1], "b, c");
  EXPECT_EQ(t.find("a"), 0);
  EXPECT_EQ(t.find("a[m]"), 0);
  EXPECT_EQ(t.unit("a"), "m");
  EXPECT_EQ(t.unit("name"), "");
  const std::vector<double> a = t.numbers("a");
  ASSERT_EQ(a.size(), 3u);
  EXPECT_EQ(a[0], 1);
  EXPECT_TRUE(std::isnan(a[1]));
  const std::vector<double> b = t.numbers("b, c");
  EXPECT_TRUE(std::isinf(b[1]));
  EXPECT_TRUE(std::isnan(b[2]));  // empty cell
  EXPECT_EQ(t.strings("name")[0], "x \"y\"");
  EXPECT_THROW(t.numbers("missing"), std::invalid_argument);
}

TEST(Csv, ReadsFilesAndComplainsAboutMissingOnes) {
  EXPECT_THROW(read_csv("/nonexistent/sweep.csv"), std::runtime_error);
}

TEST(Csv, SeriesGroupedByAColumn) {
  const Table t = parse_csv(kSweep);
  const auto s = table_series(t, "k_coh_configured", {"angle_of_repose_C"}, {}, PlotSeries::Style::Points, "series");
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].label, "poly15");
  EXPECT_EQ(s[0].x.size(), 5u);
  EXPECT_EQ(s[1].x.size(), 2u);  // the nan row is skipped
  const auto two = table_series(t, "k_coh_configured", {"angle_of_repose_A", "angle_of_repose_B"}, {"A", "B"},
                                PlotSeries::Style::Points);
  ASSERT_EQ(two.size(), 2u);
  EXPECT_EQ(two[1].label, "B");
  EXPECT_EQ(two[1].y.size(), 8u);
}

// A caption's time has three decimals, or as many more (up to six) as it
// needs: frames 2e-5 s apart read apart. The clock's rounding (a sum of
// steps) does not show.
struct TimeCase {
  double seconds;
  const char* text;
};
class FormatTime : public ::testing::TestWithParam<TimeCase> {};
TEST_P(FormatTime, ThreeDecimalsOrAsManyMoreAsTheTimeNeeds) {
  EXPECT_EQ(detail::format_time(GetParam().seconds), GetParam().text);
}
INSTANTIATE_TEST_SUITE_P(Values, FormatTime,
                         ::testing::Values(TimeCase{0.0, "0.000 s"}, TimeCase{0.8, "0.800 s"},
                                           TimeCase{0.79999999999243, "0.800 s"}, TimeCase{0.00102, "0.00102 s"},
                                           TimeCase{0.00104, "0.00104 s"}, TimeCase{1.2345678, "1.234568 s"},
                                           TimeCase{12.5, "12.500 s"}, TimeCase{0.00099999999999999829, "0.001 s"}));

// A sweep's plots are against k_coh, or against the key the sweep varied
// (sweep.csv's key and value columns), and its runs' legends name the value.
TEST(SweepAxis, IsKcohOrTheVariedKeysValueWithItsUnit) {
  const Table k_coh = parse_csv(
      "key,run,value[N/m],status,k_coh_configured[N/m],angle_of_repose_A[deg]\n"
      "law.k_coh=0,law.k_coh=0,0,finished,0,30\n"
      "law.k_coh=2e4,law.k_coh=2e4,20000,finished,20000,40\n");
  const SweepAxis a = sweep_axis(k_coh);
  EXPECT_TRUE(a.over_k_coh);
  EXPECT_TRUE(a.numeric);
  EXPECT_EQ(a.columns.k_coh, "k_coh_configured");
  EXPECT_TRUE(a.options.x_label.empty());  // the plots' own k_coh label, in 10^5 N/m
  EXPECT_EQ(a.run_labels, (std::vector<std::string>{k_coh_label(0), k_coh_label(2e4)}));

  const Table dt = parse_csv(
      "key,run,value[s],status,k_coh_configured[N/m],angle_of_repose_A[deg]\n"
      "integration.dt=1e-6,integration.dt=1e-6,9.9999999999999995e-07,finished,5000,30\n"
      "integration.dt=2e-6,integration.dt=2e-6,1.9999999999999999e-06,finished,5000,31\n");
  const SweepAxis b = sweep_axis(dt);
  EXPECT_FALSE(b.over_k_coh);
  EXPECT_TRUE(b.numeric);
  EXPECT_EQ(b.varied, "integration.dt");
  EXPECT_EQ(b.columns.k_coh, "value");
  EXPECT_EQ(b.options.x_scale, 1.0);
  EXPECT_EQ(b.options.x_label, "integration.dt (s)");
  EXPECT_EQ(b.run_labels, (std::vector<std::string>{"integration.dt = 1e-6 s", "integration.dt = 2e-6 s"}));
  // The x values of its points are the key's values, not the runs' one k_coh.
  const auto series = table_series(dt, b.columns.k_coh, {"angle_of_repose_A"}, {}, PlotSeries::Style::Points);
  ASSERT_EQ(series.size(), 1u);
  EXPECT_EQ(series[0].x, (std::vector<double>{1e-6, 2e-6}));

  const Table text = parse_csv(
      "key,run,value,status,k_coh_configured[N/m],angle_of_repose_A[deg]\n"
      "law.force_point=crossing_midpoint,a,nan,finished,5000,30\n"
      "law.force_point=overlap_centroid,b,nan,finished,5000,25\n");
  const SweepAxis c = sweep_axis(text);
  EXPECT_FALSE(c.numeric);
  EXPECT_EQ(c.run_labels[1], "law.force_point = overlap_centroid");
}

// Captions and legends print k_coh and other values as the paper does:
// plain digits below 10,000, powers of ten above (and below 0.01).
struct NumberCase {
  double value;
  const char* unicode;  // with DejaVu Sans
  const char* ascii;    // with VTK's embedded font
};
class FormatNumber : public ::testing::TestWithParam<NumberCase> {};
TEST_P(FormatNumber, PlainDigitsBelowTenThousandPowersOfTenAbove) {
  const NumberCase& c = GetParam();
  EXPECT_EQ(detail::format_number(c.value), detail::unicode_text() ? c.unicode : c.ascii);
}
INSTANTIATE_TEST_SUITE_P(
    Values, FormatNumber,
    ::testing::Values(NumberCase{0.0, "0", "0"}, NumberCase{5000.0, "5000", "5000"},
                      NumberCase{1234.0, "1234", "1234"}, NumberCase{9999.0, "9999", "9999"},
                      NumberCase{-5000.0, "-5000", "-5000"}, NumberCase{100.0, "100", "100"},
                      NumberCase{0.6, "0.6", "0.6"}, NumberCase{0.0123, "0.0123", "0.0123"},
                      NumberCase{2e4, "2·10⁴", "2e4"}, NumberCase{3.5e5, "3.5·10⁵", "3.5e5"},
                      NumberCase{2e-6, "2·10⁻⁶", "2e-6"}),
    [](const ::testing::TestParamInfo<NumberCase>& i) {
      std::string name = i.param.ascii;  // "3.5e5" -> "value_3p5e5", "-5000" -> "value_minus5000"
      std::string out = "value_";
      for (char ch : name) out += ch == '.' ? "p" : ch == '-' ? "minus" : std::string(1, ch);
      return out;
    });

// Axes of data without spread (every run of a sweep gives the same value):
// a span the quantity can have, never ticks outside its bounds (Fig. 11 of
// all-zero fractions had -1 %..1 %).
constexpr double kInf = std::numeric_limits<double>::infinity();
struct FlatAxis {
  const char* name;
  double value;
  bool from_zero;
  std::pair<double, double> bounds;
  std::pair<double, double> span;  // must be on the axis
  bool ticks_at_ends;              // the ends of span are the first and last ticks
};
void PrintTo(const FlatAxis& c, std::ostream* os) { *os << c.name << ": all " << c.value; }
class DegenerateAxis : public ::testing::TestWithParam<FlatAxis> {};
TEST_P(DegenerateAxis, ShowsASpanTheQuantityCanHave) {
  const FlatAxis& c = GetParam();
  const auto [a, b] = axis_range(c.value, c.value, false, std::nullopt, c.from_zero, c.bounds);
  EXPECT_LT(a, c.value);
  EXPECT_GT(b, c.value);
  EXPECT_LE(a, c.span.first);
  EXPECT_GE(b, c.span.second);
  const double width = c.span.second - c.span.first;
  EXPECT_GE(a, c.span.first - 0.05 * width - 1e-12) << "more than the padding of data";
  EXPECT_LE(b, c.span.second + 0.05 * width + 1e-12) << "more than the padding of data";
  const std::vector<double> ticks = detail::nice_ticks(a, b, 5);
  ASSERT_GE(ticks.size(), 2u);
  EXPECT_LE(ticks.front(), c.value);
  EXPECT_GE(ticks.back(), c.value);
  if (c.ticks_at_ends) {
    EXPECT_NEAR(ticks.front(), c.span.first, 1e-9 * width);
    EXPECT_NEAR(ticks.back(), c.span.second, 1e-9 * width);
  }
  for (double t : ticks) {
    EXPECT_GE(t, c.bounds.first) << "a tick outside the values the quantity can take";
    EXPECT_LE(t, c.bounds.second) << "a tick outside the values the quantity can take";
  }
}
INSTANTIATE_TEST_SUITE_P(
    Values, DegenerateAxis,
    ::testing::Values(FlatAxis{"percent_all_zero", 0, false, {0, 100}, {0, 100}, true},
                      FlatAxis{"percent_all_hundred", 100, false, {0, 100}, {0, 100}, true},
                      FlatAxis{"percent_all_equal", 42, false, {0, 100}, {0, 100}, true},
                      FlatAxis{"angle_all_equal", 30, false, {0, 90}, {0, 90}, false},
                      FlatAxis{"count_all_zero", 0, false, {0, kInf}, {0, 1}, true},
                      FlatAxis{"length_all_equal", 0.05, false, {0, kInf}, {0.045, 0.055}, false},
                      FlatAxis{"k_coh_all_zero", 0, true, {-kInf, kInf}, {0, 1}, true},
                      FlatAxis{"unbounded_zero", 0, false, {-kInf, kInf}, {-1, 1}, true},
                      FlatAxis{"unbounded_negative", -20, false, {-kInf, kInf}, {-22, -18}, true}),
    [](const ::testing::TestParamInfo<FlatAxis>& i) { return std::string(i.param.name); });

TEST(DegenerateAxis, DataWithSpreadAndLogAxesAreAsBefore) {
  // Bounds change only an axis without spread: data keep their 5 % padding.
  const auto [a, b] = axis_range(0, 40, false, std::nullopt, false, {0, 100});
  EXPECT_DOUBLE_EQ(a, -2);
  EXPECT_DOUBLE_EQ(b, 42);
  const auto [x0, x1] = axis_range(0, 3.5, false, std::nullopt, true);
  EXPECT_DOUBLE_EQ(x0, -0.07);
  EXPECT_DOUBLE_EQ(x1, 3.675);
  const auto [l0, l1] = axis_range(-3, -3, true, std::nullopt, false, {0, 1});
  EXPECT_DOUBLE_EQ(l0, -3.5);
  EXPECT_DOUBLE_EQ(l1, -2.5);
  const auto [g0, g1] = axis_range(0, 0, false, std::make_pair(-10.0, 10.0), false, {0, 100});
  EXPECT_DOUBLE_EQ(g0, -10);
  EXPECT_DOUBLE_EQ(g1, 10);
}

// Fig. 11 of a sweep in which no neighbour stayed in contact: 0..100 %.
TEST(Plots, PersistenceAllZeroRendersItsMarkers) {
  const Table t = parse_csv("k_coh_configured[N/m],contact_persistence_particles_C\n0,0\n1e5,0\n2e5,0\n");
  const Figure f = plot_persistence(t, {}, small());
  save_png(f, test::scratch_dir("persistence_all_zero") / "fig11.png");
  EXPECT_GT(count_near(f, palette::series(0)), 30);
}

TEST(Plots, AngleOfReposeABMatchesBaseline) {
  const Figure f = plot_angle_of_repose_AB(parse_csv(kSweep), {}, small());
  EXPECT_EQ(f.width(), 480);
  EXPECT_EQ(f.height(), 360);
  EXPECT_GT(count_near(f, palette::series(0)), 50);  // region A markers
  EXPECT_GT(count_near(f, palette::series(1)), 50);  // region B markers
  expect_baseline(f, "plot_angle_ab");
}

// The steepest point at the smallest k_coh lies where Fig. 6's legend goes
// (top left): the legend moves to a corner free of data (top right here).
TEST(Plots, LegendMovesOffTheDataToAFreeCorner) {
  const char* sweep =
      "k_coh_configured[N/m],angle_of_repose_A[deg],angle_of_repose_B[deg]\n"
      "0,50,68\n"
      "1e5,40,42\n"
      "2e5,30,33\n"
      "3e5,20,21\n";
  const Figure f = plot_angle_of_repose_AB(parse_csv(sweep), {}, small());
  EXPECT_GT(count_near(f, palette::series(1)), 50);
  expect_baseline(f, "plot_legend_free_corner");
}

// Every value null (no heap C yet): the plot says so instead of showing an
// empty frame.
TEST(Plots, APlotWithoutDataSaysSo) {
  const char* sweep =
      "k_coh_configured[N/m],angle_of_repose_A[deg],angle_of_repose_B[deg],angle_of_repose_C[deg]\n"
      "0,30,31,nan\n"
      "1e5,40,42,nan\n";
  const Figure f = plot_angle_of_repose_C(parse_csv(sweep), {}, small());
  EXPECT_EQ(count_near(f, palette::series(0)), 0);
  expect_baseline(f, "plot_no_data");
}

TEST(Plots, ASmallerSizeThanTheSmallestIsAnError) {
  PlotSeries s;
  s.x = {0, 1};
  s.y = {0, 1};
  PlotOptions o = small();
  o.width = kMinPlotWidth - 1;
  EXPECT_THROW(plot_xy({s}, o), std::invalid_argument);
  o.width = kMinPlotWidth;
  o.height = kMinPlotHeight - 1;
  EXPECT_THROW(plot_xy({s}, o), std::invalid_argument);
  o.height = kMinPlotHeight;
  EXPECT_NO_THROW(plot_xy({s}, o));
}

TEST(Plots, AngleOfReposeCGroupedMatchesBaseline) {
  PlotOptions o = small();
  o.group_by = "series";
  expect_baseline(plot_angle_of_repose_C(parse_csv(kSweep), {}, o), "plot_angle_c");
}

TEST(Plots, SpectraLogLogMatchBaseline) {
  const Figure f = plot_spectra(spectra(), "wavenumber", "power_AB", small());
  for (int k = 0; k < 3; ++k) EXPECT_GT(count_near(f, palette::series(k), 30), 100) << "line " << k;
  expect_baseline(f, "plot_spectra");
}

TEST(Plots, TheContactAndPersistencePlotsDrawEverySeries) {
  const Table t = parse_csv(kSweep);
  PlotOptions o = small();
  o.group_by = "series";
  for (const Figure& f : {plot_contact_length(t, {}, o), plot_contacts_per_particle(t, {}, o),
                          plot_persistence(t, {}, o)}) {
    EXPECT_EQ(f.width(), 480);
    EXPECT_GT(count_near(f, palette::series(0)), 30);
    EXPECT_GT(count_near(f, palette::series(1)), 30);
  }
}

// Data whose values differ by a tiny fraction of their size (two runs of a
// sweep with nearly the same contact number) are drawn: VTK's own
// shift-and-scale of narrow coordinate spans far from zero lost them (both
// points of 3.1818 and 3.1727 vanished), so the chart is given coordinates
// relative to the axis ranges.
struct NarrowSpan {
  const char* name;
  double y0, y1;
};
void PrintTo(const NarrowSpan& s, std::ostream* os) { *os << s.name << " (" << s.y0 << ", " << s.y1 << ")"; }
class PlotsOfANarrowSpan : public ::testing::TestWithParam<NarrowSpan> {};
TEST_P(PlotsOfANarrowSpan, DrawEveryPoint) {
  PlotSeries s;
  s.label = "runs";
  s.style = PlotSeries::Style::Points;
  s.x = {0.0, 5000.0};
  s.y = {GetParam().y0, GetParam().y1};
  const Figure f = plot_xy({s}, small());
  // Two markers of at least 7 px across, in the series colour.
  EXPECT_GT(count_near(f, palette::series(0)), 40) << GetParam().y0 << ", " << GetParam().y1;
}
INSTANTIATE_TEST_SUITE_P(Spans, PlotsOfANarrowSpan,
                         ::testing::Values(NarrowSpan{"ContactNumbers", 3.1818, 3.1727},
                                           NarrowSpan{"TenTimesLarger", 31.818, 31.727},
                                           NarrowSpan{"OnePerMille", 1000.0, 1001.0},
                                           NarrowSpan{"Wide", 3.18, 1.5}),
                         [](const ::testing::TestParamInfo<NarrowSpan>& i) { return std::string(i.param.name); });

// A log axis within about a decade (the wavenumbers 1-5 of a raggedness
// spectrum) names every tick; over more decades only 2 and 5 between the
// powers of ten, or the powers alone.
struct LogAxis {
  const char* name;
  double x0, x1;
  std::vector<std::string> labels;
};
void PrintTo(const LogAxis& a, std::ostream* os) { *os << a.name; }
class LogAxisLabels : public ::testing::TestWithParam<LogAxis> {};
TEST_P(LogAxisLabels, NameEveryTickWithinADecade) {
  PlotSeries s;
  s.x = {GetParam().x0, GetParam().x1};
  s.y = {1.0, 0.01};
  PlotOptions o = small();
  o.log_x = o.log_y = true;
  EXPECT_EQ(plot_xy({s}, o).x_tick_labels, GetParam().labels);
}
INSTANTIATE_TEST_SUITE_P(
    Spans, LogAxisLabels,
    ::testing::Values(LogAxis{"OneToFive", 1.0, 5.0, {"1", "2", "3", "4", "5"}},
                      LogAxis{"OneToHundred", 1.0, 100.0, {"1", "2", "5", "10", "20", "50", "100"}}),
    [](const ::testing::TestParamInfo<LogAxis>& i) { return std::string(i.param.name); });

TEST(Plots, ColumnNamesAreParameters) {
  const Table t = parse_csv("kc,phiA,phiB\n0,20,21\n1e5,25,26\n");
  SweepColumns c;
  c.k_coh = "kc";
  c.angle_A = "phiA";
  c.angle_B = "phiB";
  EXPECT_NO_THROW(plot_angle_of_repose_AB(t, c, small()));
  EXPECT_THROW(plot_angle_of_repose_AB(t, {}, small()), std::invalid_argument);
}

TEST(Plots, OutflowMatchesBaseline) {
  std::string csv = "t[s],below,above\n";
  for (int i = 0; i < 60; ++i)
    csv += std::to_string(0.05 * i) + "," + std::to_string(std::min(400.0, 12.0 * i)) + "," +
           std::to_string(std::max(0.0, 300 - 6.0 * i)) + "\n";
  expect_baseline(plot_outflow({{"poly15", parse_csv(csv)}}, "t", {"below", "above"}, small()), "plot_outflow");
}

// The paper's symbol k_coh is drawn as k with the subscript "coh"; a key
// that contains it (law.k_coh, k_coh_configured) is drawn as written.
struct TypesetCase {
  const char* name;
  std::string text;
  std::vector<detail::TextPiece> pieces;
};

class Typeset : public ::testing::TestWithParam<TypesetCase> {};

TEST_P(Typeset, TheWordKcohIsKWithTheSubscriptCoh) {
  const std::vector<detail::TextPiece> got = detail::typeset(GetParam().text);
  const std::vector<detail::TextPiece>& want = GetParam().pieces;
  ASSERT_EQ(got.size(), want.size()) << GetParam().text;
  for (std::size_t k = 0; k < want.size(); ++k) {
    EXPECT_EQ(got[k].text, want[k].text) << GetParam().text << ", piece " << k;
    EXPECT_EQ(got[k].subscript, want[k].subscript) << GetParam().text << ", piece " << k;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, Typeset,
    ::testing::Values(
        TypesetCase{"Caption", "poly15  |  k_coh = 5000 N/m", {{"poly15  |  k", false}, {"coh", true}, {" = 5000 N/m", false}}},
        TypesetCase{"Alone", "k_coh", {{"k", false}, {"coh", true}}},
        TypesetCase{"InBrackets", "(k_coh)", {{"(k", false}, {"coh", true}, {")", false}}},
        TypesetCase{"Twice", "k_coh, k_coh", {{"k", false}, {"coh", true}, {", k", false}, {"coh", true}}},
        TypesetCase{"AKey", "law.k_coh = 0", {{"law.k_coh = 0", false}}},
        TypesetCase{"AColumn", "k_coh_configured", {{"k_coh_configured", false}}},
        TypesetCase{"ALongerWord", "kk_coh2", {{"kk_coh2", false}}},
        TypesetCase{"Empty", "", {{"", false}}}),
    [](const ::testing::TestParamInfo<TypesetCase>& i) { return std::string(i.param.name); });

// A typeset line: the subscript smaller and lower than the rest, the pieces
// end to end (each where the one before it ends, to the pixel FreeType rounds
// each string to), narrower than the name written out and as high as a line
// of plain text of its size.
TEST(Typeset, TheSubscriptIsSmallerAndLowerAndThePiecesAbut) {
  for (int size : {12, 20, 40}) {
    const detail::LaidOutText line = detail::lay_out("k_coh = 5 N/m", size);
    ASSERT_EQ(line.pieces.size(), 3u) << size << " px";
    const auto& k = line.pieces[0];
    const auto& coh = line.pieces[1];
    const auto& rest = line.pieces[2];
    EXPECT_EQ(k.size_px, size);
    EXPECT_EQ(rest.size_px, size);
    EXPECT_EQ(coh.size_px, detail::subscript_size(size));
    EXPECT_LT(coh.size_px, size);
    EXPECT_EQ(k.dy, 0);
    EXPECT_EQ(rest.dy, 0);
    EXPECT_LT(coh.dy, 0) << size << " px: the subscript below the line";
    EXPECT_EQ(k.dx, 0);
    EXPECT_NEAR(coh.dx, detail::text_extent("k", size)[0], 1) << size << " px";
    EXPECT_NEAR(rest.dx - coh.dx, detail::text_extent("coh", coh.size_px)[0], 1) << size << " px";
    EXPECT_NEAR(line.width - rest.dx, detail::text_extent(" = 5 N/m", size)[0], 1) << size << " px";
    EXPECT_LT(line.width, detail::text_extent("kxcoh = 5 N/m", size)[0]) << size << " px";
    EXPECT_EQ(line.height, detail::text_extent("k = 5 N/m", size)[1]) << size << " px";
  }
}

// k_coh typeset in each place a plot draws text: the title, both axis titles
// (the y axis's turned by 90 degrees) and the legend.
TEST(Plots, KcohIsTypesetInTheTitleTheAxesAndTheLegend) {
  std::vector<PlotSeries> series;
  for (double k : {5e4, 2e5}) {
    PlotSeries s;
    s.label = k_coh_label(k);
    s.style = PlotSeries::Style::Lines;
    for (int i = 0; i <= 10; ++i) {
      s.x.push_back(0.03 * i);
      s.y.push_back(k * 0.03 * i * 1e-3);  // k_coh l for l in d = 1 mm
    }
    series.push_back(s);
  }
  PlotOptions o = small();
  o.title = "Cohesion k_coh l of a contact";
  o.x_label = "contact length l (d)";
  o.y_label = "k_coh l (N)";
  const Figure f = plot_xy(series, o);
  EXPECT_GT(count_near(f, palette::series(0)), 50);
  EXPECT_GT(count_near(f, palette::series(1)), 50);
  expect_baseline(f, "plot_typeset_k_coh");
}

TEST(Plots, EmptySeriesStillGiveAnImage) {
  const Figure f = plot_xy({}, small());
  EXPECT_EQ(f.width(), 480);
}

}  // namespace
}  // namespace polygran::vis
