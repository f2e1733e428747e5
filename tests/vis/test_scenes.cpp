// Figures of the simulation plane: fixed small scenes compared with the
// baselines, and checked against the data they show.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <optional>
#include <string>

#include <gtest/gtest.h>

#include <vtkCellData.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>
#include <vtkPolyData.h>

#include "fixtures.h"
#include "image_compare.h"
#include "vis/figure_builder.h"
#include "vis/plots.h"
#include "vis/scenes.h"

namespace polygran::vis {
namespace {

using test::Contact;
using test::Particle;
using test::Wall;

constexpr double kR = 0.5e-3;  // circumradius: d = 1 mm

bool close(const std::array<unsigned char, 3>& p, const Rgb& c, int tol = 2) {
  return std::abs(p[0] - c.r8()) <= tol && std::abs(p[1] - c.g8()) <= tol &&
         std::abs(p[2] - c.b8()) <= tol;
}

int count_colour(const Figure& f, const Rgb& c, int tol = 2) {
  int n = 0;
  for (int j = 0; j < f.height(); ++j)
    for (int i = 0; i < f.width(); ++i)
      if (close(f.pixel(i, j), c, tol)) ++n;
  return n;
}

std::array<unsigned char, 3> at_world(const Figure& f, int view, double x, double y) {
  const auto p = f.views.at(static_cast<std::size_t>(view)).to_pixel(x, y);
  return f.pixel(static_cast<int>(p[0]), static_cast<int>(p[1]));
}

bool dark(const std::array<unsigned char, 3>& p) { return p[0] < 80 && p[1] < 80 && p[2] < 80; }

FrameData heap_frame(int rows = 12, int rows_per_layer = 3) {
  FrameData f;
  f.particles = test::make_particles(test::heap(24, rows, rows_per_layer, kR));
  f.walls = test::make_walls(test::crater_box(30e-3, 16e-3, 6e-3, 1e-3, -12e-3));
  f.time = 1.25;
  f.k_coh = 3.5e5;
  f.frame = 12;
  f.series = "poly15";
  return f;
}

FigureOptions small(int width = 400) {
  FigureOptions o;
  o.width = width;
  return o;
}

void expect_baseline(const Figure& f, const std::string& name) {
  const test::Comparison c = test::compare_with_baseline(f, name);
  EXPECT_TRUE(c.passed) << c.message;
  if (c.passed) std::printf("%s\n", c.message.c_str());
}

// ------------------------------------------------------------- layers

TEST(Layers, MatchesBaseline) { expect_baseline(render_layers(heap_frame(), small()), "layers"); }

// The pixels of each layer colour cover what that layer's particles cover:
// area * (pixels per metre)^2, as a fraction of the image (no anti-aliasing,
// no outlines, so that every particle pixel has its layer's exact colour).
void check_layer_areas(const std::vector<Rgb>& colours) {
  FrameData f = heap_frame(12, 3);
  FigureOptions o = small(480);
  o.multisamples = 0;
  o.edges = Edges::Off;
  o.layer_colors = colours;
  const Figure fig = render_layers(f, o);
  const double ppm = fig.views.at(0).pixels_per_metre;
  const double image = static_cast<double>(fig.width()) * fig.height();
  std::map<int, double> expected;  // colour class -> area fraction of the image
  for (const Particle& p : test::heap(24, 12, 3, kR))
    expected[p.layer % static_cast<int>(colours.size())] += test::polygon_area(p.r, p.corners) * ppm * ppm / image;
  ASSERT_EQ(expected.size(), colours.size());
  for (const auto& [cls, fraction] : expected) {
    const double measured = count_colour(fig, colours[static_cast<std::size_t>(cls)]) / image;
    EXPECT_NEAR(measured / fraction, 1.0, 0.02)
        << "colour class " << cls << ": " << measured << " of the image, expected " << fraction;
  }
}

TEST(Layers, AlternatingShadesCoverTheirLayersArea) { check_layer_areas(palette::layer_shades()); }

TEST(Layers, EachLayerColourCoversItsLayersArea) {
  check_layer_areas({palette::orange, palette::bluish_green, palette::reddish_purple, palette::yellow});
}

TEST(Layers, WallsDrawnAndInactiveStopperLeftOut) {
  FrameData f = heap_frame();
  FigureOptions o = small();
  o.multisamples = 0;
  const Figure fig = render_layers(f, o);
  EXPECT_TRUE(close(at_world(fig, 0, -15.5e-3, 8e-3), palette::wall));  // left wall
  EXPECT_TRUE(close(at_world(fig, 0, 10e-3, -0.5e-3), palette::wall));  // right floor
  EXPECT_TRUE(close(at_world(fig, 0, 0, -1.5e-3), palette::white));     // stopper, inactive
  o.draw_inactive_walls = true;
  const Figure with = render_layers(f, o);
  int outline = 0;  // the stopper's outline: wall-coloured pixels around y = -1.5 mm
  for (double x = -3.9e-3; x <= 3.9e-3; x += 0.05e-3)
    for (double y : {-1.02e-3, -1.98e-3})
      if (!close(at_world(with, 0, x, y), palette::white, 30)) ++outline;
  EXPECT_GT(outline, 20);
}

// --------------------------------------------------- scale bar, caption

// Runs of text-coloured pixels along row j.
std::vector<std::pair<int, int>> runs(const Figure& f, int j) {
  std::vector<std::pair<int, int>> out;
  int start = -1;
  for (int i = 0; i <= f.width(); ++i) {
    const bool on = i < f.width() && close(f.pixel(i, j), palette::text, 8);
    if (on && start < 0) start = i;
    if (!on && start >= 0) {
      out.emplace_back(start, i - start);
      start = -1;
    }
  }
  return out;
}

TEST(Annotations, ScaleBarIsARoundNumberOfDiameters) {
  const FigureOptions o = small(600);
  const Figure fig = render_layers(heap_frame(), o);
  const SceneView& v = fig.views.at(0);
  // The longest run of text-coloured pixels below the scene is the bar.
  std::pair<int, int> bar{0, 0};
  for (int j = 0; j < v.y0; ++j)
    for (const auto& r : runs(fig, j))
      if (r.second > bar.second) bar = r;
  ASSERT_GT(bar.second, 0);
  EXPECT_NEAR(bar.first, v.x0, 1);
  const double px_per_d = 2 * kR * v.pixels_per_metre;
  const double diameters = bar.second / px_per_d;
  bool round = false;
  for (int n : {1, 2, 5, 10, 20, 50, 100})
    if (std::fabs(diameters - n) * px_per_d <= 1.5) round = true;
  EXPECT_TRUE(round) << "bar of " << bar.second << " px = " << diameters << " d";
  EXPECT_LE(bar.second, 0.25 * v.width + 1);
}

TEST(Annotations, CaptionLineIsDrawnAndCanBeSwitchedOff) {
  FigureOptions o = small();
  auto ink = [](const Figure& f, int rows) {
    int n = 0;
    for (int j = 0; j < rows; ++j)
      for (int i = 0; i < f.width(); ++i)
        if (dark(f.pixel(i, j))) ++n;
    return n;
  };
  const int font = font_pixels(o.font_pt, o.print_width_cm, o.width);
  const int rows = static_cast<int>(1.5 * font);  // the caption's row, under the bar
  o.scale_bar = false;
  const Figure with = render_layers(heap_frame(), o);
  o.caption = false;
  const Figure without = render_layers(heap_frame(), o);
  EXPECT_GT(ink(with, rows), 100);
  EXPECT_EQ(ink(without, rows), 0);
}

TEST(Annotations, CaptionNamesSeriesKcohTimeAndFrame) {
  // The caption text itself (what is drawn is checked by the baselines).
  EXPECT_NO_THROW(render_layers(heap_frame(), small()));
  FigureOptions o = small();
  o.series = "override";
  o.caption_text = "extra";
  expect_baseline(render_layers(heap_frame(6, 2), o), "layers_caption");
}

TEST(Annotations, TheCaptionNamesEachPartFrameZeroIncluded) {
  // (10 to the 5, with a superscript five.)
  EXPECT_EQ(detail::frame_caption("run", 1e5, 0.0, 0, ""), "run  |  k_coh = 10\xE2\x81\xB5 N/m  |  t = 0.000 s  |  frame 0");
  EXPECT_EQ(detail::frame_caption("", std::nan(""), 0.25, -1, "extra"), "t = 0.250 s  |  extra");
}

// --------------------------------------------------------------- fields

FrameData moving_heap() {
  FrameData f = heap_frame(8, 2);
  std::vector<Particle> ps = test::heap(24, 8, 2, kR);
  for (std::size_t k = 0; k < ps.size(); ++k) {
    ps[k].vx = 0.01 * (ps[k].x / kR + 30);  // grows to the right
    ps[k].contacts = static_cast<int>(k % 6);
    ps[k].kinetic_energy = 1e-9 * std::pow(10.0, 3.0 * (ps[k].y / 8e-3));
  }
  f.particles = test::make_particles(ps);
  return f;
}

// A heap coloured by a field: its colours, colour bar and caption as the
// committed image has them.
struct FieldCase {
  const char* array;
  bool log_scale;
  const char* baseline;
};

class FieldImage : public ::testing::TestWithParam<FieldCase> {};

TEST_P(FieldImage, MatchesBaseline) {
  const FieldCase& c = GetParam();
  FigureOptions o = small();
  o.log_scale = c.log_scale;
  expect_baseline(render_field(moving_heap(), c.array, o), c.baseline);
}

INSTANTIATE_TEST_SUITE_P(Fields, FieldImage,
                         ::testing::Values(FieldCase{"speed", false, "field_speed"},
                                           FieldCase{"contacts", false, "field_contacts"},
                                           FieldCase{"kinetic_energy", true, "field_kinetic_energy_log"}),
                         [](const ::testing::TestParamInfo<FieldCase>& i) { return std::string(i.param.baseline); });

TEST(Field, SlowestAndFastestParticlesGetTheEndsOfViridis) {
  const FrameData f = moving_heap();
  FigureOptions o = small();
  o.multisamples = 0;
  o.edges = Edges::Off;
  const Figure fig = render_field(f, "speed", o);
  const std::vector<Particle> ps = test::heap(24, 8, 2, kR);
  const auto [slow, fast] = std::minmax_element(ps.begin(), ps.end(), [](auto& a, auto& b) { return a.x < b.x; });
  EXPECT_TRUE(close(at_world(fig, 0, slow->x, slow->y), palette::viridis(0), 3));
  EXPECT_TRUE(close(at_world(fig, 0, fast->x, fast->y), palette::viridis(1), 3));
}

TEST(Field, IntegerArrayGetsOneColourPerValue) {
  const FrameData f = moving_heap();
  FigureOptions o = small();
  o.multisamples = 0;
  o.edges = Edges::Off;
  const Figure fig = render_field(f, "contacts", o);
  const std::vector<Particle> ps = test::heap(24, 8, 2, kR);
  // The fixture's contact numbers run 0..5; the scale of contacts runs from
  // 0 to at least 6, so that frames compare: class k is viridis(k / 6).
  for (std::size_t k = 0; k < 6; ++k)
    EXPECT_TRUE(close(at_world(fig, 0, ps[k].x, ps[k].y), palette::viridis(static_cast<double>(k % 6) / 6.0), 3))
        << "contacts = " << k % 6;
}

TEST(Field, UnknownArrayThrowsNamingTheArrays) {
  try {
    render_field(moving_heap(), "pressure", small());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("kinetic_energy"), std::string::npos) << e.what();
  }
}

TEST(Field, AnArrayOfAnotherLengthThanTheParticlesIsAnError) {
  FrameData f = moving_heap();
  vtkDataArray* speed = f.particles->GetCellData()->GetArray("kinetic_energy");
  ASSERT_NE(speed, nullptr);
  speed->SetNumberOfTuples(speed->GetNumberOfTuples() - 1);
  try {
    render_field(f, "kinetic_energy", small());
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("one per particle"), std::string::npos) << e.what();
  }
}

TEST(Figure, ANarrowerWidthThanTheSmallestIsAnError) {
  FigureOptions o = small();
  o.width = kMinFigureWidth - 1;
  EXPECT_THROW(render_layers(moving_heap(), o), std::invalid_argument);
  o.width = kMinFigureWidth;
  EXPECT_NO_THROW(render_layers(moving_heap(), o));
}

TEST(Palette, AColourThatIsNotSixHexDigitsIsAnErrorNamingIt) {
  for (const char* bad : {"#12345G", "123456", "#1234567", "#12345"}) {
    try {
      Rgb::hex(bad);
      FAIL() << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
  const Rgb c = Rgb::hex("#FF8000");
  EXPECT_DOUBLE_EQ(c.r, 1.0);
  EXPECT_DOUBLE_EQ(c.g, 128 / 255.0);
  EXPECT_DOUBLE_EQ(c.b, 0.0);
}

TEST(Field, SpeedIsTheMagnitudeOfVelocity) {
  FrameData f;
  Particle p;
  p.vx = 3;
  p.vy = 4;
  f.particles = test::make_particles({p});
  const std::vector<double> v = particle_values(f, "speed");
  ASSERT_EQ(v.size(), 1u);
  EXPECT_DOUBLE_EQ(v[0], 5.0);
}

// Log-scale colour bars: a few decades labelled, not one label per decade.
struct LogSpan {
  const char* name;
  double lo, hi;
  int max_labels;
};

class LogTicks : public ::testing::TestWithParam<LogSpan> {};

TEST_P(LogTicks, AtMostMaxPowersOfTenEvenlySpacedInsideTheRange) {
  const LogSpan& c = GetParam();
  const std::vector<double> ticks = detail::log_ticks(c.lo, c.hi, c.max_labels);
  const int e0 = static_cast<int>(std::ceil(std::log10(c.lo) - 1e-9));
  const int e1 = static_cast<int>(std::floor(std::log10(c.hi) + 1e-9));
  ASSERT_GE(ticks.size(), 2u) << "the range holds the decades " << e0 << ".." << e1;
  EXPECT_LE(ticks.size(), static_cast<std::size_t>(c.max_labels));
  std::vector<int> exponents;
  for (double t : ticks) {
    const double e = std::log10(t);
    EXPECT_NEAR(e, std::round(e), 1e-12) << t << " is not a power of ten";
    EXPECT_GE(t, c.lo * (1 - 1e-12)) << t;
    EXPECT_LE(t, c.hi * (1 + 1e-12)) << t;
    exponents.push_back(static_cast<int>(std::lround(e)));
  }
  const int step = exponents[1] - exponents[0];
  EXPECT_GT(step, 0);
  for (std::size_t k = 1; k < exponents.size(); ++k)
    EXPECT_EQ(exponents[k] - exponents[k - 1], step) << "uneven at tick " << k;
  // Not sparser than the step: no decade a whole step beyond either end tick.
  EXPECT_LT(exponents.front() - e0, step) << "room for a lower tick";
  EXPECT_LT(e1 - exponents.back(), step) << "room for a higher tick";
  // The step is the smallest of 1, 2, 3, 5, 10, 20, ... that fits: the one
  // below it would give more labels than max_labels.
  int smaller = 0;
  for (int scale = 1; scale < step; scale *= 10)
    for (int m : {1, 2, 3, 5})
      if (m * scale < step) smaller = m * scale;
  if (smaller > 0) {
    const double multiples = std::floor(e1 / static_cast<double>(smaller)) - std::ceil(e0 / static_cast<double>(smaller)) + 1;
    EXPECT_GT(multiples, c.max_labels) << "every " << smaller << " decades would fit too";
  }
}

INSTANTIATE_TEST_SUITE_P(
    Spans, LogTicks,
    ::testing::Values(LogSpan{"one_decade", 1e-3, 1e-2, 7}, LogSpan{"five_decades", 1e-7, 1e-2, 7},
                      LogSpan{"kinetic_energy_23_decades", 1e-20, 1e3, 7}, LogSpan{"forty_decades", 1e-30, 1e10, 7},
                      LogSpan{"off_decade_ends", 3.7e-21, 4.2e2, 7}, LogSpan{"two_labels_only", 1e-20, 1e3, 2},
                      LogSpan{"positive_exponents", 1e2, 1e25, 6}, LogSpan{"three_labels_over_two_decades", 1, 100, 3},
                      LogSpan{"lowest_and_highest_decade", 1e1, 1e3, 2}),
    [](const ::testing::TestParamInfo<LogSpan>& i) { return std::string(i.param.name); });

TEST(LogTicks, TwentyThreeDecadesAreLabelledEveryFifth) {
  const std::vector<double> ticks = detail::log_ticks(1e-20, 1e3, 7);
  ASSERT_EQ(ticks.size(), 5u);
  for (std::size_t k = 0; k < ticks.size(); ++k)
    EXPECT_NEAR(std::log10(ticks[k]), -20.0 + 5.0 * k, 1e-12) << k;
}

TEST(LogTicks, NoPowerOfTenInsideGivesNone) {
  EXPECT_TRUE(detail::log_ticks(2e-3, 8e-3, 7).empty());
  EXPECT_EQ(detail::log_ticks(2e-3, 2e-2, 7).size(), 1u);
  EXPECT_TRUE(detail::log_ticks(0, 1, 7).empty());
  EXPECT_TRUE(detail::log_ticks(1, 1, 7).empty());
}

// Kinetic energy over 1e-20..1e3 J on a log scale: the bar gets a few whole
// decades (was 24 overlapping labels), at both figure widths.
// Contact numbers are coloured on one scale from 0 to at least 6, so that two
// frames (or runs) compare: a heap whose grains have 2 to 4 contacts still
// shows 0 at the bottom of the bar, 6 at its top.
TEST(Field, ContactNumbersAreColouredFromZeroToAtLeastSix) {
  FrameData f = heap_frame(8, 2);
  std::vector<Particle> ps = test::heap(24, 8, 2, kR);
  for (std::size_t k = 0; k < ps.size(); ++k) ps[k].contacts = static_cast<int>(k % 3) + 2;
  f.particles = test::make_particles(ps);
  const Figure fig = render_field(f, "contacts", small());
  ASSERT_GE(fig.colorbar_labels.size(), 2u);
  EXPECT_EQ(fig.colorbar_labels.front(), "0");
  EXPECT_EQ(fig.colorbar_labels.back(), "6");
}

TEST(Field, KineticEnergyOverManyDecadesGetsAFewDecadeLabels) {
  FrameData f = heap_frame(8, 2);
  std::vector<Particle> ps = test::heap(24, 8, 2, kR);
  for (std::size_t k = 0; k < ps.size(); ++k)
    ps[k].kinetic_energy = std::pow(10.0, -20.0 + 23.0 * static_cast<double>(k) / (ps.size() - 1));
  f.particles = test::make_particles(ps);
  std::map<std::string, int> decade;  // label -> exponent
  for (int e = -40; e <= 40; ++e) decade[detail::format_number(std::pow(10.0, e), 2)] = e;
  for (int width : {400, 1600}) {
    FigureOptions o = small(width);
    o.log_scale = true;
    o.log_decades = 40;  // the whole 23 decades (the cut is tested below)
    const Figure fig = render_field(f, "kinetic_energy", o);
    save_png(fig, test::scratch_dir("log_colorbar_" + std::to_string(width)) / "kinetic_energy.png");
    const std::vector<std::string>& labels = fig.colorbar_labels;
    ASSERT_GE(labels.size(), 2u) << width;
    EXPECT_LE(labels.size(), 7u) << width;
    std::vector<int> exponents;
    for (const std::string& l : labels) {
      ASSERT_TRUE(decade.count(l)) << "not a whole decade: " << l;
      exponents.push_back(decade.at(l));
    }
    for (std::size_t k = 0; k < exponents.size(); ++k) {
      EXPECT_GE(exponents[k], -20) << labels[k];
      EXPECT_LE(exponents[k], 3) << labels[k];
      if (k > 1) {
        EXPECT_EQ(exponents[k] - exponents[k - 1], exponents[1] - exponents[0]) << "uneven: " << labels[k];
      }
    }
    EXPECT_GT(exponents[1], exponents[0]) << "bottom to top";
  }
}

// A log scale spans at most log_decades decades down from the decade above
// the largest value; the grains below (at rest, at rounding noise) take the
// lowest colour and the lowest label says it is a bound. Without values
// below it, the scale is the data's and no label is marked.
class LogDecades : public ::testing::TestWithParam<int> {};
TEST_P(LogDecades, CutTheScaleBelowTheTopAndMarkTheBound) {
  const int decades = GetParam();
  FrameData f = heap_frame(8, 2);
  std::vector<Particle> ps = test::heap(24, 8, 2, kR);
  for (std::size_t k = 0; k < ps.size(); ++k)
    ps[k].kinetic_energy = std::pow(10.0, -28.0 + 20.5 * static_cast<double>(k) / (ps.size() - 1));  // to 3e-8 J
  f.particles = test::make_particles(ps);
  FigureOptions o = small(1600);
  o.log_scale = true;
  o.log_decades = decades;
  const std::string mark = detail::unicode_text() ? "≤" : "<=";
  const std::string bound = mark + " " + detail::format_number(std::pow(10.0, -7 - decades), 2);
  const Figure cut = render_field(f, "kinetic_energy", o);
  ASSERT_GE(cut.colorbar_labels.size(), 2u);
  EXPECT_EQ(cut.colorbar_labels.front(), bound);
  for (std::size_t k = 1; k < cut.colorbar_labels.size(); ++k)
    EXPECT_EQ(cut.colorbar_labels[k].find(mark), std::string::npos) << cut.colorbar_labels[k];
  // Every value above the cut: the data's own scale, unmarked.
  for (Particle& p : ps) p.kinetic_energy = std::max(p.kinetic_energy, std::pow(10.0, -7.0 - decades + 0.5));
  f.particles = test::make_particles(ps);
  const Figure whole = render_field(f, "kinetic_energy", o);
  for (const std::string& l : whole.colorbar_labels) EXPECT_EQ(l.find(mark), std::string::npos) << l;
}
INSTANTIATE_TEST_SUITE_P(Decades, LogDecades, ::testing::Values(5, 10));

// Every grain at rest (kinetic energy 0, a filling's first frame): nothing
// to place on a log scale, so the bar spans log_decades below 1 J with every
// grain at its marked low end, in its colour (the bar had no labels and was
// drawn in one dark red).
TEST(Field, ALogScaleOfOnlyZerosIsLabelledAndMarked) {
  FrameData f = heap_frame(8, 2);
  std::vector<Particle> ps = test::heap(24, 8, 2, kR);
  for (Particle& p : ps) p.kinetic_energy = 0.0;
  f.particles = test::make_particles(ps);
  FigureOptions o = small(1600);
  o.log_scale = true;
  const Figure fig = render_field(f, "kinetic_energy", o);
  const std::string mark = detail::unicode_text() ? "≤" : "<=";
  ASSERT_GE(fig.colorbar_labels.size(), 2u);
  EXPECT_EQ(fig.colorbar_labels.front(), mark + " " + detail::format_number(1e-10, 2));
  EXPECT_EQ(fig.colorbar_labels.back(), "1");
  for (const std::size_t k : {std::size_t(0), ps.size() / 2, ps.size() - 1})
    EXPECT_TRUE(close(at_world(fig, 0, ps[k].x, ps[k].y), palette::viridis(0))) << "grain " << k;
}

TEST(Field, ALogScaleOfNoDecadeIsAnError) {
  FigureOptions o = small();
  o.log_scale = true;
  o.log_decades = 0;
  try {
    render_field(heap_frame(8, 2), "kinetic_energy", o);
    FAIL() << "a log scale of 0 decades was drawn";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("log_decades = 0; expected at least 1"), std::string::npos) << e.what();
  }
}

// --------------------------------------------------------- force chains

// Two chains side by side, one with twice the force of the other.
FrameData two_chains(double f1, double f2) {
  FrameData f;
  std::vector<Particle> ps;
  for (double y : {0.0, 6e-3})
    for (double x : {-3e-3, 3e-3}) {
      Particle p;
      p.x = x;
      p.y = y;
      ps.push_back(p);
    }
  f.particles = test::make_particles(ps);
  f.contacts = test::make_contacts({{0, 1, 0, -0.1e-3, 0, 0.1e-3, f1}, {2, 3, 0, 5.9e-3, 0, 6.1e-3, f2}});
  f.walls = test::make_walls({{-6e-3, -2e-3, 6e-3, -1.5e-3, "floor"}});
  f.k_coh = 0;
  f.time = 0.5;
  return f;
}

TEST(ForceChains, WidthIsProportionalToNormalForce) {
  const FrameData f = two_chains(1.0, 2.0);
  FigureOptions o = small(600);
  o.multisamples = 0;
  const Figure fig = render_force_chains(f, o);
  const SceneView& v = fig.views.at(0);
  auto thickness = [&](double y) {
    // Dark pixels in the column at x = 0, between the two particles.
    const auto p = v.to_pixel(0, y);
    int n = 0;
    for (int j = static_cast<int>(p[1]) - 40; j <= static_cast<int>(p[1]) + 40; ++j)
      if (dark(fig.pixel(static_cast<int>(p[0]), j))) ++n;
    return n;
  };
  const double w1 = thickness(0), w2 = thickness(6e-3);
  const double expected2 = o.max_chain_width_d * 2 * kR * v.pixels_per_metre;  // widest = largest force
  EXPECT_NEAR(w2, expected2, 1.5);
  EXPECT_NEAR(w1, expected2 / 2, 1.5);
  EXPECT_NEAR(w2 / w1, 2.0, 0.25);
}

// Pixels of colour c in the column at x = 0 around height y (between the
// two particles of a chain of two_chains).
int chain_thickness(const Figure& fig, double y, const Rgb& c) {
  const SceneView& v = fig.views.at(0);
  const auto p = v.to_pixel(0, y);
  int n = 0;
  for (int j = static_cast<int>(p[1]) - 40; j <= static_cast<int>(p[1]) + 40; ++j)
    if (close(fig.pixel(static_cast<int>(p[0]), j), c, 30)) ++n;
  return n;
}

// The frame of two_chains with the two given contacts (the lower one between
// particles 0 and 1, the upper between 2 and 3), drawn without
// multisampling so that chain_thickness counts whole pixels.
Figure draw_chains(const test::Contact& lower, const test::Contact& upper, double k_coh = 0) {
  FrameData f = two_chains(0, 0);
  f.contacts = test::make_contacts({lower, upper});
  f.k_coh = k_coh;
  FigureOptions o = small(600);
  o.multisamples = 0;
  return render_force_chains(f, o);
}

// The width (px) of a chain at the reference force: FigureOptions'
// max_chain_width_d diameters.
double widest_chain(const Figure& fig) {
  return FigureOptions().max_chain_width_d * 2 * kR * fig.views.at(0).pixels_per_metre;
}

// Under cohesion the normal force is the repulsion minus the pull k_coh l:
// the lower chain presses with 3 - 2 = 1 N, the upper pulls with 1 - 3 = -2 N.
// The pull is drawn in vermillion at the width of 2 N (the largest
// magnitude), the press dark at half of it, whichever particle is i.
class ForceChainsOrder : public ::testing::TestWithParam<bool> {};

TEST_P(ForceChainsOrder, TensionIsDrawnInVermillionAtTheWidthOfItsPull) {
  const bool swapped = GetParam();
  test::Contact press{0, 1, 0, -0.1e-3, 0, 0.1e-3, 3.0, 2.0};
  test::Contact pull{2, 3, 0, 5.9e-3, 0, 6.1e-3, 1.0, 3.0};
  if (swapped) {
    std::swap(press.i, press.j);
    std::swap(pull.i, pull.j);
  }
  const Figure fig = draw_chains(press, pull, 1e5);
  const double widest = widest_chain(fig);
  EXPECT_NEAR(chain_thickness(fig, 6e-3, palette::vermillion), widest, 1.5);
  EXPECT_EQ(chain_thickness(fig, 6e-3, palette::text), 0) << "the pulling contact drawn as pressed";
  EXPECT_NEAR(chain_thickness(fig, 0, palette::text), widest / 2, 1.5);
  EXPECT_EQ(chain_thickness(fig, 0, palette::vermillion), 0) << "the pressed contact drawn as pulling";
}

INSTANTIATE_TEST_SUITE_P(BothOrders, ForceChainsOrder, ::testing::Bool(),
                         [](const auto& info) { return info.param ? "j_i" : "i_j"; });

// A contact whose repulsion balances its cohesion exactly carries no net
// normal force and draws no chain; the other chain beside it still shows.
TEST(ForceChains, BalancedContactsDrawNothing) {
  const Figure fig = draw_chains({0, 1, 0, -0.1e-3, 0, 0.1e-3, 2.0, 2.0}, {2, 3, 0, 5.9e-3, 0, 6.1e-3, 1.0, 0.0});
  EXPECT_EQ(chain_thickness(fig, 0, palette::text) + chain_thickness(fig, 0, palette::vermillion), 0);
  EXPECT_GT(chain_thickness(fig, 6e-3, palette::text), 0);
}

// Without any net normal force there is no width scale to state: the caption
// says so instead of "0.4 d = 0 N".
TEST(ForceChains, NoForceStatesNoScale) {
  const Figure fig = draw_chains({0, 1, 0, -0.1e-3, 0, 0.1e-3, 2.0, 2.0}, {2, 3, 0, 5.9e-3, 0, 6.1e-3, 0.0, 0.0});
  std::string caption;
  for (const std::string& line : fig.caption_lines) caption += line + " ";
  EXPECT_NE(caption.find("no contact carries a net normal force"), std::string::npos) << caption;
  EXPECT_EQ(caption.find(" N, at least"), std::string::npos) << caption;
}

// A pull a thousand times weaker than the strongest contact would be a
// fraction of a pixel wide: it is drawn 1.5 px wide, in its colour, and the
// strong chain keeps its width.
TEST(ForceChains, AWeakPullIsDrawnAtLeastOneAndAHalfPixelsWide) {
  const Figure fig = draw_chains({0, 1, 0, -0.1e-3, 0, 0.1e-3, 3.0, 1.0}, {2, 3, 0, 5.9e-3, 0, 6.1e-3, 1.0, 1.002});
  EXPECT_NEAR(chain_thickness(fig, 0, palette::text), widest_chain(fig), 1.5);
  EXPECT_GE(chain_thickness(fig, 6e-3, palette::vermillion), 1) << "the weak pull vanished";
  EXPECT_LE(chain_thickness(fig, 6e-3, palette::vermillion), 3);
}

class ForceChainsArrays : public ::testing::TestWithParam<const char*> {};

TEST_P(ForceChainsArrays, ContactsWithoutTheirForcesAreRefusedNamingTheArray) {
  FrameData f = two_chains(1.0, 2.0);
  f.frame = 7;
  f.contacts->GetCellData()->RemoveArray(GetParam());
  try {
    render_force_chains(f, small());
    FAIL() << "contacts without " << GetParam() << " were drawn";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(std::string("frame 7 have no cell array '") + GetParam() + "'"),
              std::string::npos)
        << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(Forces, ForceChainsArrays, ::testing::Values("normal_force", "cohesive_force"));

TEST(ForceChains, FixedReferenceForceScalesWidths) {
  FigureOptions o = small(600);
  o.multisamples = 0;
  o.force_reference = 4.0;  // the 2 N chain is half the widest width
  const Figure fig = render_force_chains(two_chains(1.0, 2.0), o);
  const SceneView& v = fig.views.at(0);
  const auto p = v.to_pixel(0, 6e-3);
  int n = 0;
  for (int j = static_cast<int>(p[1]) - 40; j <= static_cast<int>(p[1]) + 40; ++j)
    if (dark(fig.pixel(static_cast<int>(p[0]), j))) ++n;
  EXPECT_NEAR(n, 0.5 * o.max_chain_width_d * 2 * kR * v.pixels_per_metre, 1.5);
}

TEST(ForceChains, MatchesBaseline) {
  // A small triangular packing on a floor: contacts between touching
  // neighbours, repulsion growing with depth, and to the floor; under
  // cohesion, so that the contacts near the top pull.
  std::vector<Particle> ps;
  const double h = std::sqrt(3.0) * kR;
  for (int row = 0; row < 7; ++row)
    for (int i = 0; i < 14 - row; ++i) {
      Particle p;
      p.x = (i - 0.5 * (13 - row)) * 2 * kR;
      p.y = kR + row * h;
      p.layer = row / 2;
      ps.push_back(p);
    }
  std::vector<Contact> cs;
  for (std::size_t a = 0; a < ps.size(); ++a) {
    for (std::size_t b = a + 1; b < ps.size(); ++b) {
      if (std::hypot(ps[b].x - ps[a].x, ps[b].y - ps[a].y) > 2.01 * kR) continue;
      const double mx = 0.5 * (ps[a].x + ps[b].x), my = 0.5 * (ps[a].y + ps[b].y);
      const double depth = 7 * h - std::min(ps[a].y, ps[b].y);
      const double force = depth / h * (1.0 + 0.5 * std::sin(3.0 * static_cast<double>(a + 2 * b)));
      // A cohesive pull of 1.5 N on every contact: the upper ones pull.
      cs.push_back({static_cast<int>(a), static_cast<int>(b), mx - 0.05e-3, my, mx + 0.05e-3, my, force, 1.5});
    }
    if (ps[a].y < 1.01 * kR) cs.push_back({static_cast<int>(a), -1, ps[a].x - 0.1e-3, 0, ps[a].x + 0.1e-3, 0, 8.0});
  }
  FrameData f;
  f.particles = test::make_particles(ps);
  f.contacts = test::make_contacts(cs);
  f.walls = test::make_walls({{-8e-3, -1e-3, 8e-3, 0, "floor"}});
  f.k_coh = 1e5;
  f.time = 0.75;
  f.series = "hex";
  expect_baseline(render_force_chains(f, small()), "force_chains");
}

// ------------------------------------------------------ outlet, clogging

TEST(Outlet, FoundBetweenTheFloorHalves) {
  FrameData f = heap_frame();
  const std::optional<Rect> gap = find_outlet(f);
  ASSERT_TRUE(gap.has_value());
  EXPECT_NEAR(gap->xmin, -3e-3, 1e-9);  // points are float
  EXPECT_NEAR(gap->xmax, 3e-3, 1e-9);
  EXPECT_NEAR(gap->ymax, 0, 1e-9);
  // An active stopper named so does not close it.
  std::vector<Wall> walls = test::crater_box(30e-3, 16e-3, 6e-3, 1e-3, -12e-3);
  for (Wall& w : walls)
    if (w.name == "stopper") w.active = true;
  f.walls = test::make_walls(walls);
  EXPECT_TRUE(find_outlet(f).has_value());
  // No walls, no outlet.
  f.walls = nullptr;
  EXPECT_FALSE(find_outlet(f).has_value());
  EXPECT_FALSE(outlet_window(f).has_value());
}

TEST(Outlet, BetweenTheLowerEndsOfSlantedHopperWalls) {
  // A V of two walls 1 mm thick at 60 degrees, their lower inner corners at
  // (-3 mm, 5 mm) and (3 mm, 5 mm), a floor far below.
  const double c = std::cos(test::kPi / 3), s = std::sin(test::kPi / 3), L = 20e-3, t = 1e-3;
  FrameData f;
  f.walls = test::make_wall_quads({
      // left: inner lower corner, below it the outer one, then up the slope
      {-3e-3, 5e-3, -3e-3 - t * s, 5e-3 - t * c, -3e-3 - t * s - L * c, 5e-3 - t * c + L * s,
       -3e-3 - L * c, 5e-3 + L * s},
      {3e-3, 5e-3, 3e-3 + L * c, 5e-3 + L * s, 3e-3 + t * s + L * c, 5e-3 - t * c + L * s,
       3e-3 + t * s, 5e-3 - t * c},
      {-30e-3, -20e-3, 30e-3, -20e-3, 30e-3, -19e-3, -30e-3, -19e-3}});
  const std::optional<Rect> gap = find_outlet(f);
  ASSERT_TRUE(gap.has_value());
  EXPECT_NEAR(gap->xmin, -3e-3, 1e-9);
  EXPECT_NEAR(gap->xmax, 3e-3, 1e-9);
  EXPECT_NEAR(gap->ymax, 5e-3, 1e-9);  // the lower ends, not the tops
  const std::optional<Rect> w = outlet_window(f, 10);
  ASSERT_TRUE(w.has_value());
  EXPECT_LT(w->ymin, 5e-3);
  EXPECT_GT(w->ymax, 5e-3 + 10e-3);
}

// A clogged arch: a row of particles spanning the 6 mm gap at the floor,
// a heap on it; after cohesion is off the same particles have fallen.
std::pair<FrameData, FrameData> clog_frames() {
  std::vector<Particle> ps = test::heap(24, 6, 2, kR);
  for (Particle& p : ps) p.y += 0.6e-3;
  for (int k = 0; k < 6; ++k) {
    Particle p;
    p.x = (k - 2.5) * 1.05e-3;
    p.y = -0.45e-3;
    p.layer = 3;
    ps.push_back(p);
  }
  FrameData clogged;
  clogged.particles = test::make_particles(ps);
  clogged.walls = test::make_walls(test::crater_box(30e-3, 16e-3, 6e-3, 1e-3, -12e-3));
  clogged.k_coh = 3.5e5;
  clogged.time = 2.0;
  clogged.series = "poly15";
  FrameData released = clogged;
  for (Particle& p : ps)
    if (std::fabs(p.x) < 3e-3) p.y -= 20e-3;  // fallen through the outlet
  released.particles = test::make_particles(ps);
  released.k_coh = 0;
  released.time = 2.5;
  return {clogged, released};
}

double gap_fill(const Figure& fig, int view) {
  // Fraction of the outlet gap (between the floor halves, -1 mm < y < 0)
  // covered by particles (not white, not wall).
  int n = 0, filled = 0;
  for (double x = -2.9e-3; x <= 2.9e-3; x += 0.05e-3)
    for (double y = -0.95e-3; y <= -0.05e-3; y += 0.05e-3) {
      const auto p = at_world(fig, view, x, y);
      ++n;
      if (!close(p, palette::white, 20) && !close(p, palette::wall, 20)) ++filled;
    }
  return static_cast<double>(filled) / n;
}

TEST(Clogging, ArchShowsInTheOutletAndIsGoneAfterRelease) {
  const auto [clogged, released] = clog_frames();
  FigureOptions o = small(600);
  o.multisamples = 0;
  const Figure fig = render_clogging(clogged, released, o);
  ASSERT_EQ(fig.views.size(), 2u);
  EXPECT_EQ(fig.views[0].world.width(), fig.views[1].world.width());
  EXPECT_LT(fig.views[0].x0 + fig.views[0].width, fig.views[1].x0);  // side by side
  // The view is the outlet window: the gap is in it.
  EXPECT_LT(fig.views[0].world.xmin, -3e-3);
  EXPECT_GT(fig.views[0].world.xmax, 3e-3);
  EXPECT_GT(gap_fill(fig, 0), 0.4);
  EXPECT_LT(gap_fill(fig, 1), 0.02);
}

TEST(Clogging, MatchesBaseline) {
  const auto [clogged, released] = clog_frames();
  expect_baseline(render_clogging(clogged, released, small(560)), "clogging");
}

// ---------------------------------------------------------------- crater

FrameData crater_frame() {
  std::vector<Particle> ps;
  // Region A: a slope on the left of the outlet, B on the right, C a heap
  // on the collector below.
  for (int row = 0; row < 8; ++row)
    for (int i = 0; i < 12 - row; ++i) {
      Particle a, b;
      a.x = -14.4e-3 + (i + 0.5) * 1.05e-3;
      b.x = -a.x;
      a.y = b.y = (row + 0.5) * 1.05e-3;
      a.region = 1;
      b.region = 2;
      a.contacts = b.contacts = 4;  // resting in the heaps (a grain touching nothing is in flight)
      a.layer = b.layer = row / 2;
      ps.push_back(a);
      ps.push_back(b);
    }
  for (int row = 0; row < 4; ++row)
    for (int i = 0; i < 10 - 2 * row; ++i) {
      Particle c;
      c.x = (i - 0.5 * (9 - 2 * row)) * 1.05e-3;
      c.y = -12e-3 + (row + 0.5) * 1.05e-3;
      c.region = 3;
      c.contacts = 4;
      ps.push_back(c);
    }
  FrameData f;
  f.particles = test::make_particles(ps, true);
  f.walls = test::make_walls(test::crater_box(30e-3, 16e-3, 6e-3, 1e-3, -12e-3));
  f.k_coh = 1e5;
  f.time = 4.0;
  f.series = "poly15";
  return f;
}

CraterOverlay crater_overlay() {
  CraterOverlay o;
  OutlineHistogram h;
  h.label = "B";
  h.base = 0;
  for (int k = 0; k <= 12; ++k) h.edges.push_back(3e-3 + k * 1.0e-3);
  for (int k = 0; k < 12; ++k) h.tops.push_back(std::max(0.0, (k + 1) * 0.7e-3));
  o.histograms.push_back(h);
  o.slopes.push_back({3e-3, 0, 15e-3, 6e-3});
  return o;
}

TEST(Crater, RegionsColouredAndHistogramDrawn) {
  FigureOptions o = small(600);
  o.multisamples = 0;
  o.edges = Edges::Off;
  const FrameData f = crater_frame();
  const CraterOverlay ov = crater_overlay();
  const Figure fig = render_crater(f, ov, o);
  EXPECT_TRUE(close(at_world(fig, 0, -13.875e-3, 0.525e-3), palette::region(1)));  // A
  EXPECT_TRUE(close(at_world(fig, 0, 13.875e-3, 1.575e-3), palette::region(2)));   // B
  EXPECT_TRUE(close(at_world(fig, 0, 0.525e-3, -11.475e-3), palette::region(3)));  // C
  // The top of every bar: a black pixel within 2 px of its height.
  const OutlineHistogram& h = ov.histograms.front();
  const SceneView& v = fig.views.at(0);
  for (std::size_t k = 0; k < h.tops.size(); ++k) {
    const auto p = v.to_pixel(0.5 * (h.edges[k] + h.edges[k + 1]), h.tops[k]);
    bool found = false;
    for (int dj = -2; dj <= 2; ++dj)
      if (close(fig.pixel(static_cast<int>(p[0]), static_cast<int>(p[1]) + dj), palette::black, 30)) found = true;
    EXPECT_TRUE(found) << "bar " << k;
  }
}

// The caption names the outline histograms drawn: region C's, all of whose
// tops are NaN before a grain has fallen, is none of them.
TEST(Crater, CaptionNamesOnlyTheHistogramsDrawn) {
  CraterOverlay ov = crater_overlay();
  ov.histograms.front().label = "A";
  OutlineHistogram empty_c = ov.histograms.front();
  empty_c.label = "C";
  std::fill(empty_c.tops.begin(), empty_c.tops.end(), std::nan(""));
  ov.histograms.push_back(empty_c);
  auto caption = [](const Figure& fig) {
    std::string text;
    for (const std::string& line : fig.caption_lines) text += line + " ";
    return text;
  };
  const std::string with_a = caption(render_crater(crater_frame(), ov, small(480)));
  EXPECT_NE(with_a.find("outline histogram of A;"), std::string::npos) << with_a;
  ov.histograms.erase(ov.histograms.begin());
  const std::string without = caption(render_crater(crater_frame(), ov, small(480)));
  EXPECT_EQ(without.find("outline histogram"), std::string::npos) << without;
}

TEST(Crater, MatchesBaseline) {
  expect_baseline(render_crater(crater_frame(), crater_overlay(), small(480)), "crater");
}

TEST(Crater, HistogramsFromTheProfileTable) {
  const Table t = parse_csv(
      "region,bin,x_lo[m],x_hi[m],x_centre[m],top[m],height[d]\n"
      "2,1,0.004,0.005,0.0045,0.002,2\n"
      "2,0,0.003,0.004,0.0035,0.001,1\n"
      "1,0,-0.005,-0.004,-0.0045,nan,nan\n");
  const std::vector<OutlineHistogram> h = histograms_from_profile(t, -0.5e-3);
  ASSERT_EQ(h.size(), 2u);
  EXPECT_EQ(h[0].label, "A");
  EXPECT_EQ(h[1].label, "B");
  ASSERT_EQ(h[1].edges.size(), 3u);
  EXPECT_DOUBLE_EQ(h[1].edges[0], 0.003);
  EXPECT_DOUBLE_EQ(h[1].edges[2], 0.005);
  EXPECT_DOUBLE_EQ(h[1].tops[1], 0.002);
  EXPECT_TRUE(std::isnan(h[0].tops[0]));
  EXPECT_DOUBLE_EQ(h[1].base, -0.5e-3);
}

TEST(Crater, WithoutRegionArrayFallsBackToLayers) {
  FrameData f = crater_frame();
  f.particles->GetCellData()->RemoveArray("region");
  FigureOptions o = small();
  o.multisamples = 0;
  o.edges = Edges::Off;
  const Figure fig = render_crater(f, crater_overlay(), o);
  EXPECT_TRUE(close(at_world(fig, 0, -13.875e-3, 0.525e-3), palette::layer_shades()[0]));
}

// ------------------------------------------------------ image comparison

// POLYGRAN_UPDATE_BASELINES set to `value` (nullptr: unset) for a scope,
// and as it was after it, so that a run updating the baselines goes on
// updating them after this test.
class UpdateBaselines {
 public:
  explicit UpdateBaselines(const char* value) {
    if (const char* was = std::getenv(kName)) was_ = was;
    set(value);
  }
  ~UpdateBaselines() { set(was_ ? was_->c_str() : nullptr); }
  UpdateBaselines(const UpdateBaselines&) = delete;
  UpdateBaselines& operator=(const UpdateBaselines&) = delete;

 private:
  static constexpr const char* kName = "POLYGRAN_UPDATE_BASELINES";
  static void set(const char* value) {
    if (value) setenv(kName, value, 1);
    else unsetenv(kName);
  }
  std::optional<std::string> was_;
};

TEST(ImageCompare, FailureWritesNewAndDiffImagesAndUpdateRewritesBaseline) {
  const UpdateBaselines comparing(nullptr);
  const auto dir = test::scratch_dir("compare");
  const std::string baselines = (dir / "baselines").string(), outputs = (dir / "out").string();
  FigureOptions o = small(200);
  const Figure a = render_layers(heap_frame(), o);
  // No baseline yet: fails, writes the new image.
  test::Comparison c = test::compare_with_baseline(a, "x", baselines, outputs);
  EXPECT_FALSE(c.passed);
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "x.png"));
  // POLYGRAN_UPDATE_BASELINES=1 writes the baseline; then it matches.
  {
    const UpdateBaselines updating("1");
    c = test::compare_with_baseline(a, "x", baselines, outputs);
  }
  EXPECT_TRUE(c.passed);
  ASSERT_TRUE(std::filesystem::exists(dir / "baselines" / "x.png"));
  c = test::compare_with_baseline(a, "x", baselines, outputs);
  EXPECT_TRUE(c.passed) << c.message;
  EXPECT_EQ(c.error, 0);
  // A different figure fails and leaves the new image and the difference,
  // named in the message with the baseline.
  std::filesystem::remove(dir / "out" / "x.png");
  o.layer_colors = {palette::orange, palette::vermillion};
  c = test::compare_with_baseline(render_layers(heap_frame(), o), "x", baselines, outputs);
  EXPECT_FALSE(c.passed);
  EXPECT_GT(c.error, test::kMaxError);
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "x.png"));
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "x.diff.png"));
  EXPECT_NE(c.message.find((dir / "baselines" / "x.png").string()), std::string::npos) << c.message;
  EXPECT_NE(c.message.find((dir / "out" / "x.diff.png").string()), std::string::npos) << c.message;
  // A different size fails too.
  o.width = 210;
  EXPECT_FALSE(test::compare_with_baseline(render_layers(heap_frame(), o), "x", baselines, outputs).passed);
  // Passing again removes the failure's images.
  c = test::compare_with_baseline(a, "x", baselines, outputs);
  EXPECT_TRUE(c.passed) << c.message;
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "x.png"));
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "x.diff.png"));
}

// ----------------------------------------------------------------- views

TEST(Views, DefaultViewHoldsWallsAndParticlesWithPadding) {
  const FrameData f = heap_frame();
  const Rect r = default_view(f, 2);
  EXPECT_NEAR(r.xmin, -24e-3 - 2e-3, 1e-9);  // the collector is the widest
  EXPECT_NEAR(r.xmax, 24e-3 + 2e-3, 1e-9);
  EXPECT_NEAR(r.ymin, -13e-3 - 2e-3, 1e-9);  // collector bottom
  EXPECT_NEAR(r.ymax, 16e-3 + 2e-3, 1e-9);
}

TEST(Views, ExplicitViewAndSizeAreHonoured) {
  FigureOptions o = small(500);
  o.height = 300;
  o.view = Rect{-5e-3, 5e-3, 0, 6e-3};
  const Figure fig = render_layers(heap_frame(), o);
  EXPECT_EQ(fig.width(), 500);
  EXPECT_EQ(fig.height(), 300);
  const SceneView& v = fig.views.at(0);
  EXPECT_NEAR(v.world.xmin, -5e-3, 2 / v.pixels_per_metre);
  EXPECT_NEAR(v.world.xmax, 5e-3, 2 / v.pixels_per_metre);
}

// The PNG is the figure: its folder is made, and reading the file back gives
// the rendered image, pixel for pixel (PNG rows run top down, the image's
// bottom up).
TEST(SavePng, WritesTheFiguresPixelsIntoANewFolder) {
  const auto dir = test::scratch_dir("png");
  const std::filesystem::path png = dir / "sub" / "layers.png";
  render_layers(heap_frame(), small(), png);
  const Figure f = render_layers(heap_frame(), small());
  vtkNew<vtkPNGReader> reader;
  reader->SetFileName(png.string().c_str());
  reader->Update();
  vtkImageData* read = reader->GetOutput();
  ASSERT_EQ(read->GetDimensions()[0], f.width());
  ASSERT_EQ(read->GetDimensions()[1], f.height());
  ASSERT_GE(read->GetNumberOfScalarComponents(), 3);
  int differing = 0;
  for (int j = 0; j < f.height(); ++j)
    for (int i = 0; i < f.width(); ++i) {
      const auto* v = static_cast<const unsigned char*>(read->GetScalarPointer(i, j, 0));
      const std::array<unsigned char, 3> p = f.pixel(i, j);
      differing += v[0] != p[0] || v[1] != p[1] || v[2] != p[2];
    }
  EXPECT_EQ(differing, 0);
}

}  // namespace
}  // namespace polygran::vis
