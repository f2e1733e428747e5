// Regions, heap outline and angle of repose (paper Fig. 1, Eq. 0.2).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "analysis/crater.h"
#include "analysis/profile.h"
#include "analysis_test_support.h"

namespace polygran::analysis {
namespace {

using test::kPi;
using test::PolygonSoup;
using test::test_crater;

double deg2rad(double d) { return d * kPi / 180.0; }


// --- Region labels ------------------------------------------------------------

struct LabelCase {
  std::string name;
  Vec2 centre;
  int label;
};

class RegionLabelTest : public ::testing::TestWithParam<LabelCase> {};

TEST_P(RegionLabelTest, CentreOfMassGivesTheRegionOfFigure1) {
  PolygonSoup s;
  s.add(test::square(GetParam().centre, 0.001));
  s.position.back() = GetParam().centre;  // exactly, for the cases on an edge
  const std::vector<int> labels = region_labels(s.view(), test_crater());
  ASSERT_EQ(labels.size(), 1u);
  EXPECT_EQ(labels[0], GetParam().label);
}

INSTANTIATE_TEST_SUITE_P(
    Crater, RegionLabelTest,
    ::testing::Values(LabelCase{"LeftOfOutlet", {0.05, 0.15}, kRegionA},
                      LabelCase{"AtLeftWall", {0.0, 0.15}, kRegionA},
                      LabelCase{"OnFloorLevelLeft", {0.05, 0.1}, kRegionA},
                      LabelCase{"RightOfOutlet", {0.15, 0.15}, kRegionB},
                      LabelCase{"AtOutletRightEdge", {0.11, 0.15}, kRegionB},
                      LabelCase{"AtOutletLeftEdge", {0.09, 0.15}, kRegionNone},
                      LabelCase{"AboveOutlet", {0.1, 0.15}, kRegionNone},
                      LabelCase{"BelowOutlet", {0.1, 0.05}, kRegionC},
                      LabelCase{"OnCollectingFloorAside", {0.02, 0.0005}, kRegionC},
                      LabelCase{"BelowCollectingFloor", {0.1, -0.01}, kRegionNone},
                      LabelCase{"OutsideTheBox", {0.25, 0.15}, kRegionNone},
                      LabelCase{"BesideTheCollectingRange", {-0.01, 0.05}, kRegionNone}),
    [](const ::testing::TestParamInfo<LabelCase>& info) { return info.param.name; });

TEST(RegionLabels, MovingParticlesAreInNoRegionWhenAMaxSpeedIsGiven) {
  PolygonSoup s;
  s.add(test::square({0.05, 0.15}, 0.001), Vec2(0.0, -0.5));
  s.add(test::square({0.1, 0.05}, 0.001), Vec2(0.0, -0.01));
  EXPECT_EQ(region_labels(s.view(), test_crater()), (std::vector<int>{kRegionA, kRegionC}));
  EXPECT_EQ(region_labels(s.view(), test_crater(), 0.1),
            (std::vector<int>{kRegionNone, kRegionC}));
}

TEST(RegionLabels, TheCollectingRangeCanBeWiderThanTheBox) {
  CraterGeometry g = test_crater();
  g.x_collect_left = -0.1;
  g.x_collect_right = 0.3;
  PolygonSoup s;
  s.add(test::square({-0.05, 0.01}, 0.001));
  EXPECT_EQ(region_labels(s.view(), g), std::vector<int>{kRegionC});
}

TEST(CraterGeometry, ValidateRejectsAnOutletOutsideTheFloor) {
  CraterGeometry g = test_crater();
  EXPECT_NO_THROW(g.validate());
  g.x_outlet_left = -0.01;
  EXPECT_THROW(g.validate(), std::invalid_argument);
  g = test_crater();
  g.y_collect = 0.2;
  EXPECT_THROW(g.validate(), std::invalid_argument);
}

// --- Outline histogram -------------------------------------------------------

TEST(HeightProfile, BinsTileTheRangeAndAreNoWiderThanRequested) {
  PolygonSoup s;
  const HeightProfile p = height_profile(s.view(), {}, 0.0, 1.0, 0.3, 0.0);
  EXPECT_EQ(p.size(), 4);
  EXPECT_DOUBLE_EQ(p.bin_width, 0.25);
  EXPECT_DOUBLE_EQ(p.x_end(), 1.0);
  const HeightProfile q = height_profile(s.view(), {}, 0.0, 1.0, 0.25, 0.0);
  EXPECT_EQ(q.size(), 4);  // a whole number of widths gains no bin by rounding
  for (int k = 0; k < q.size(); ++k) {
    EXPECT_FALSE(q.filled(k));
    EXPECT_EQ(q.height(k), 0.0);
  }
}

TEST(HeightProfile, TopIsTheExactMaximumOfTheEdgesNotOfTheCentres) {
  // A diamond (square rotated by 45 degrees), corners at (0.5 +- a, y0) and
  // (0.5, y0 +- a), a = 0.17. Bins of 0.1: the top of the outline over a bin
  // is y0 + a - (the distance from x = 0.5 of the bin's point nearest to it).
  const double a = 0.17, y0 = 1.0;
  PolygonSoup s;
  s.add({{0.5, y0 - a}, {0.5 + a, y0}, {0.5, y0 + a}, {0.5 - a, y0}});
  const HeightProfile p = height_profile(s.view(), {}, 0.0, 1.0, 0.1, 0.0);
  ASSERT_EQ(p.size(), 10);
  for (int k = 0; k < p.size(); ++k) {
    const double lo = p.bin_lo(k), hi = p.bin_hi(k);
    if (hi < 0.5 - a || lo > 0.5 + a) {
      EXPECT_FALSE(p.filled(k)) << "bin " << k;
      continue;
    }
    const double nearest = std::clamp(0.5, lo, hi);
    EXPECT_NEAR(p.top[k], y0 + a - std::abs(nearest - 0.5), 1e-12) << "bin " << k;
  }
  // Bin [0.3, 0.4] holds the left corner (0.33, y0) and the outline rises to
  // y0 + 0.07 at x = 0.4: a histogram of the centres (all in bin 5) or of the
  // corners (0.33 and 0.67 at y0) would get bins 3, 4 and 6 wrong.
  EXPECT_NEAR(p.top[3], y0 + 0.07, 1e-12);
  EXPECT_NEAR(p.top[4], y0 + 0.17, 1e-12);
  EXPECT_NEAR(p.top[6], y0 + 0.07, 1e-12);
  EXPECT_NEAR(p.height(3), y0 + 0.07, 1e-12);
}

TEST(HeightProfile, IncludeMaskSelectsTheParticles) {
  PolygonSoup s;
  s.add(test::square({0.25, 0.5}, 0.1));
  s.add(test::square({0.75, 0.8}, 0.1));
  const std::vector<unsigned char> only_first = {1, 0};
  const HeightProfile p = height_profile(s.view(), only_first, 0.0, 1.0, 0.1, 0.0);
  EXPECT_NEAR(p.top[2], 0.55, 1e-12);
  EXPECT_FALSE(p.filled(7));
  EXPECT_THROW(height_profile(s.view(), std::vector<unsigned char>{1}, 0.0, 1.0, 0.1, 0.0),
               std::invalid_argument);
}

// --- Angle of repose of a side slope (regions A, B) ---------------------------

struct SlopeCase {
  double angle_deg;
  WallSide wall;
  int tiles;  // 1: one triangle, n: tiled by n^2 triangles
};

std::string slope_name(const ::testing::TestParamInfo<SlopeCase>& info) {
  return std::to_string(static_cast<int>(info.param.angle_deg)) + "deg_" +
         (info.param.wall == WallSide::left ? "A" : "B") + "_tiles" +
         std::to_string(info.param.tiles);
}

class SlopeAngleTest : public ::testing::TestWithParam<SlopeCase> {};

// A right triangle of base L and height H = L tan(phi) against the wall, the
// toe on a bin edge (L = N w). The bin maxima of a falling line are its values
// at the bins' wall-side edges, so the histogram area is
//   w * sum_{k=0}^{N-1} H (1 - k / N) = (N + 1) w H / 2 = (L + w) H / 2,
// and Eq. 0.2 gives tan(phi) (1 + w / L) exactly: the bin resolution. The
// least-squares line through the bin maxima is the outline shifted by w / 2,
// so its slope is exact.
TEST_P(SlopeAngleTest, TriangleGivesItsAngleToTheBinResolution) {
  const SlopeCase c = GetParam();
  const double phi = deg2rad(c.angle_deg);
  const double x0 = 0.0, x1 = 0.1, y_floor = 0.1, w = 0.002;
  const int n_slope = 30;
  const double L = n_slope * w, H = L * std::tan(phi);
  const bool left = c.wall == WallSide::left;
  const PolygonSoup s = left ? test::right_triangle(x0, y_floor, L, H, +1.0, c.tiles)
                             : test::right_triangle(x1, y_floor, L, H, -1.0, c.tiles);
  const HeightProfile prof = height_profile(s.view(), {}, x0, x1, w, y_floor);
  ASSERT_EQ(prof.size(), 50);
  const SlopeMeasurement m = measure_slope(prof, c.wall);
  ASSERT_TRUE(m.valid);
  EXPECT_NEAR(m.base, L, 1e-12);
  EXPECT_NEAR(m.x_toe, left ? x0 + L : x1 - L, 1e-12);
  EXPECT_NEAR(m.area, (L + w) * H / 2.0, 1e-12 * L * H);
  EXPECT_NEAR(m.tan_phi, std::tan(phi) * (1.0 + w / L), 1e-9 * std::tan(phi));
  // The resolution in angle: d(phi) = d(tan) cos^2(phi) <= (w / L) sin(phi) cos(phi).
  EXPECT_LE(std::abs(m.angle - phi), (w / L) * std::sin(phi) * std::cos(phi) + 1e-12);
  EXPECT_NEAR(m.fit_angle, phi, 1e-9);
  EXPECT_EQ(m.last_bin - m.first_bin, n_slope);
}

INSTANTIATE_TEST_SUITE_P(
    Crater, SlopeAngleTest,
    ::testing::Values(SlopeCase{15, WallSide::left, 1}, SlopeCase{23, WallSide::left, 1},
                      SlopeCase{35, WallSide::left, 1}, SlopeCase{50, WallSide::left, 1},
                      SlopeCase{70, WallSide::left, 1}, SlopeCase{15, WallSide::right, 1},
                      SlopeCase{35, WallSide::right, 1}, SlopeCase{70, WallSide::right, 1},
                      SlopeCase{23, WallSide::left, 12}, SlopeCase{40, WallSide::right, 12}),
    slope_name);

TEST(SlopeAngle, MaterialReachingTheOutletHasTheWholeFloorAsBase) {
  // A trapezoid: the slope meets the outlet edge at height h_edge > 0.
  const double w = 0.002, L = 0.1, H = 0.06, h_edge = 0.01, y_floor = 0.1;
  PolygonSoup s;
  s.add({{0.0, y_floor}, {L, y_floor}, {L, y_floor + h_edge}, {0.0, y_floor + H}});
  const HeightProfile prof = height_profile(s.view(), {}, 0.0, L, w, y_floor);
  const SlopeMeasurement m = measure_slope(prof, WallSide::left);
  ASSERT_TRUE(m.valid);
  EXPECT_NEAR(m.base, L, 1e-12);
  EXPECT_NEAR(m.x_toe, L, 1e-12);
  // Histogram area: the exact trapezoid plus the bin bias w (H - h_edge) / 2.
  EXPECT_NEAR(m.area, L * (H + h_edge) / 2.0 + w * (H - h_edge) / 2.0, 1e-12);
  EXPECT_NEAR(m.fit_angle, std::atan((H - h_edge) / L), 1e-9);
}

TEST(SlopeAngle, AGrainBeyondTheBareFloorDoesNotExtendTheBase) {
  const double w = 0.002, y_floor = 0.1, L = 0.04, H = 0.03;
  PolygonSoup s = test::right_triangle(0.0, y_floor, L, H, +1.0);
  s.add(test::square({0.08, y_floor + 0.0015}, 0.003));  // a lone grain near the outlet
  const HeightProfile prof = height_profile(s.view(), {}, 0.0, 0.1, w, y_floor);
  const SlopeMeasurement m = measure_slope(prof, WallSide::left);
  ASSERT_TRUE(m.valid);
  EXPECT_NEAR(m.base, L, 1e-12);
  // With a floor threshold above the grain's height, bins under 3.5 mm are
  // floor: the toe moves up the slope to where the outline is 3.5 mm high
  // (x = L (1 - 3.5 / 30)), rounded to the bin that contains it.
  SlopeOptions o;
  o.floor_threshold = 0.0035;
  const SlopeMeasurement t = measure_slope(prof, WallSide::left, o);
  const double x_cut = L * (1.0 - 0.0035 / H);
  EXPECT_LE(std::abs(t.x_toe - x_cut), w);
}

TEST(SlopeAngle, EmptyProfileIsNotValid) {
  PolygonSoup s;
  const HeightProfile prof = height_profile(s.view(), {}, 0.0, 0.1, 0.002, 0.0);
  const SlopeMeasurement m = measure_slope(prof, WallSide::left);
  EXPECT_FALSE(m.valid);
  EXPECT_TRUE(std::isnan(m.angle));
}

// --- Heap C ----------------------------------------------------------------------

struct HeapCase {
  double left_deg, right_deg;
};

class HeapAngleTest : public ::testing::TestWithParam<HeapCase> {};

// A heap of height H whose peak lies at the centre of a bin and whose feet lie
// on bin edges: each half-base is L = (n + 1/2) w. On a flank the bin maxima
// are H (j + 1) w / L (j = 0 .. n-1) and the peak bin, split in half, adds
// H w / 2, so the flank area is
//   H w^2 n (n + 1) / (2 L) + H w / 2 = H L / 2 + H w / 2 - H w^2 / (8 L),
// and Eq. 0.2 gives tan(phi) (1 + w / L - w^2 / (4 L^2)) per flank.
TEST_P(HeapAngleTest, TriangularHeapGivesEachFlankAngleToTheBinResolution) {
  const HeapCase c = GetParam();
  const double w = 0.002, y_collect = 0.0, H = 0.03;
  const double tl = std::tan(deg2rad(c.left_deg)), tr = std::tan(deg2rad(c.right_deg));
  // Whole bins + 1/2 for each half-base, as close to H / tan as the grid allows.
  const int nl = static_cast<int>(std::round(H / tl / w - 0.5));
  const int nr = static_cast<int>(std::round(H / tr / w - 0.5));
  const double Ll = (nl + 0.5) * w, Lr = (nr + 0.5) * w;
  const double x_begin = -0.02;
  const double x_peak = x_begin + (40 + nl + 0.5) * w;  // the feet 40 bins inside the range
  PolygonSoup s;
  s.add(test::heap_triangle(x_peak, y_collect, Ll, Lr, H));
  const HeightProfile prof =
      height_profile(s.view(), {}, x_begin, x_peak + Lr + 40 * w, w, y_collect);
  ASSERT_NEAR(prof.bin_width, w, 1e-15);
  const HeapMeasurement m = measure_heap(prof);
  ASSERT_TRUE(m.valid);
  EXPECT_NEAR(m.x_peak, x_peak, 1e-12);
  EXPECT_NEAR(m.height, H, 1e-12);
  EXPECT_NEAR(m.left.x_foot, x_peak - Ll, 1e-12);
  EXPECT_NEAR(m.right.x_foot, x_peak + Lr, 1e-12);
  const double el = std::atan(H / Ll * (1.0 + w / Ll - w * w / (4 * Ll * Ll)));
  const double er = std::atan(H / Lr * (1.0 + w / Lr - w * w / (4 * Lr * Lr)));
  EXPECT_NEAR(m.left.angle, el, 1e-9);
  EXPECT_NEAR(m.right.angle, er, 1e-9);
  EXPECT_NEAR(m.angle, 0.5 * (el + er), 1e-9);
  // Against the true angles: within the bin resolution w / L of tan.
  EXPECT_LE(std::abs(std::tan(m.left.angle) / (H / Ll) - 1.0), w / Ll);
  EXPECT_LE(std::abs(std::tan(m.right.angle) / (H / Lr) - 1.0), w / Lr);
  // The least-squares flanks are exact.
  EXPECT_NEAR(m.left.fit_angle, std::atan(H / Ll), 1e-9);
  EXPECT_NEAR(m.right.fit_angle, std::atan(H / Lr), 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Crater, HeapAngleTest,
                         ::testing::Values(HeapCase{20, 20}, HeapCase{30, 30}, HeapCase{45, 45},
                                           HeapCase{20, 35}, HeapCase{50, 25}));

// --- The whole crater ------------------------------------------------------------

// Of several bins at the maximum height the peak is the middle one, which is
// itself at the maximum (the bin half-way between two maxima may be a dip).
TEST(MeasureHeap, PeakOfSeveralEqualMaximaIsTheMiddleOneOfThem) {
  struct Case {
    std::vector<double> top;
    int peak;
  };
  for (const Case& c : {Case{{1, 2, 3, 1, 3, 2, 1}, 2}, Case{{3, 1, 3, 1, 3}, 2}, Case{{1, 3, 3, 3, 3, 1}, 2},
                        Case{{0, 1, 4, 2, 1}, 2}}) {
    HeightProfile prof;
    prof.x_begin = 0.0;
    prof.bin_width = 1.0;
    prof.base = 0.0;
    prof.top = c.top;
    const HeapMeasurement h = measure_heap(prof);
    EXPECT_EQ(h.peak_bin, c.peak) << ::testing::PrintToString(c.top);
    EXPECT_EQ(h.height, *std::max_element(c.top.begin(), c.top.end())) << ::testing::PrintToString(c.top);
  }
}

TEST(MeasureCrater, TriangularSlopesAndHeapGiveTheirAngles) {
  const CraterGeometry g = test_crater();
  const double d = 0.004, w = 0.5 * d;  // bins: 45 in A and in B, 100 in C
  const double phi_a = deg2rad(30), phi_b = deg2rad(40), phi_c = deg2rad(25);
  const double La = 30 * w, Lb = 40 * w;
  PolygonSoup s = test::right_triangle(g.x_left, g.y_floor, La, La * std::tan(phi_a), +1.0, 6);
  s.append(test::right_triangle(g.x_right, g.y_floor, Lb, Lb * std::tan(phi_b), -1.0, 6));
  const int nc = 20;
  const double Lc = (nc + 0.5) * w, Hc = Lc * std::tan(phi_c);
  s.add(test::heap_triangle(0.1 + 0.5 * w, g.y_collect, Lc, Lc, Hc));  // peak at a bin centre
  const int n_grains = s.size();
  std::vector<ContactSample> contacts = {{0, 1, 0.02 * d, 1e-4 * d * d},
                                         {n_grains - 1, -1, 0.05 * d, 2e-4 * d * d}};
  CraterAnalysisOptions o;
  o.diameter = d;
  const CraterMeasurements m = measure_crater(s.view(), contacts, g, o);
  EXPECT_EQ(m.profile_A.size(), 45);
  EXPECT_EQ(m.profile_B.size(), 45);
  EXPECT_EQ(m.profile_C.size(), 100);
  EXPECT_NEAR(m.slope_A.tan_phi, std::tan(phi_a) * (1 + w / La), 1e-9);
  EXPECT_NEAR(m.slope_B.tan_phi, std::tan(phi_b) * (1 + w / Lb), 1e-9);
  const double tc = std::tan(phi_c) * (1.0 + w / Lc - w * w / (4 * Lc * Lc));
  EXPECT_NEAR(std::tan(m.heap_C.angle), tc, 1e-9);
  EXPECT_NEAR(m.slope_A.fit_angle, phi_a, 1e-9);
  EXPECT_NEAR(m.slope_B.fit_angle, phi_b, 1e-9);
  EXPECT_NEAR(m.heap_C.fit_angle, phi_c, 1e-9);
  // Labels: 36 tiles in A, 36 in B, the heap in C.
  EXPECT_EQ(m.coordination.A.particles, 36);
  EXPECT_EQ(m.coordination.B.particles, 36);
  EXPECT_EQ(m.coordination.C.particles, 1);
  EXPECT_EQ(m.labels.back(), kRegionC);
  EXPECT_EQ(m.contacts.length.count, 1);  // the wall contact is left out of Fig. 3
  EXPECT_NEAR(m.contacts.length.mean, 0.02, 1e-12);
  EXPECT_THROW(measure_crater(PolygonSoup().view(), {}, g), std::invalid_argument);
}

// A grain falling through the outlet onto heap C touches nothing: with a
// run's contacts it is in flight, labelled C but not part of the heap, and
// the heap's height, peak and angle are those without it. Bare outlines
// (the option off) would put the peak at the falling grain.
TEST(MeasureCrater, AGrainInFlightRaisesNoOutlineBin) {
  const CraterGeometry g = test_crater();
  const double d = 0.004, w = 0.5 * d;
  const double Lc = 20.5 * w, Hc = Lc * std::tan(deg2rad(25));
  PolygonSoup heap;
  heap.add(test::heap_triangle(0.1 + 0.5 * w, g.y_collect, Lc, Lc, Hc));
  const std::vector<ContactSample> on_floor = {{0, -1, 0.05 * d, 2e-4 * d * d}};
  PolygonSoup falling = heap;
  const int grain = falling.add(test::square(Vec2(0.1 - 3 * w, g.y_collect + Hc + 4 * d), d));
  CraterAnalysisOptions o;
  o.diameter = d;
  o.contacts_complete = true;
  const CraterMeasurements alone = measure_crater(heap.view(), on_floor, g, o);
  const CraterMeasurements with = measure_crater(falling.view(), on_floor, g, o);
  EXPECT_EQ(with.labels[grain], kRegionC);
  EXPECT_EQ(with.coordination.C.particles, 2);
  EXPECT_EQ(with.coordination.C.rattler_fraction, 0.5);
  EXPECT_EQ(with.heap_C.height, alone.heap_C.height);
  EXPECT_EQ(with.heap_C.x_peak, alone.heap_C.x_peak);
  EXPECT_EQ(with.heap_C.angle, alone.heap_C.angle);
  EXPECT_NEAR(alone.heap_C.height, Hc, 1e-12);
  o.contacts_complete = false;
  const CraterMeasurements bare = measure_crater(falling.view(), on_floor, g, o);
  EXPECT_NEAR(bare.heap_C.height, Hc + 4.5 * d, 1e-12);
}

// Heap C rests on the collecting floor (paper Section 5: cohesion glues
// grains to the bottom of the outlet). A grain glued in the outlet slot or
// under the box floor, held there by its contact with the wall, is in no
// region and raises no bin of C; a grain resting on the heap is part of it;
// a clump falling through the outlet (touching no wall) stays C but, in
// flight, raises no bin.
TEST(MeasureCrater, GrainsGluedInTheOutletOrUnderTheFloorAreNotPartOfHeapC) {
  const CraterGeometry g = test_crater();
  const double d = 0.004, w = 0.5 * d;
  const double Lc = 20.5 * w, Hc = Lc * std::tan(deg2rad(25));
  const double x_peak = 0.1 + 0.5 * w;
  PolygonSoup heap;
  heap.add(test::heap_triangle(x_peak, g.y_collect, Lc, Lc, Hc));
  CraterAnalysisOptions o;
  o.diameter = d;
  o.contacts_complete = true;
  const CraterMeasurements alone = measure_crater(heap.view(), std::vector<ContactSample>{{0, -1, 0, 0}}, g, o);
  ASSERT_NEAR(alone.heap_C.height, Hc, 1e-12);

  PolygonSoup glued = heap;
  const int in_slot = glued.add(test::square(Vec2(g.x_outlet_left + 0.5 * d, g.y_floor - 0.5 * d), d));
  const int under_floor = glued.add(test::square(Vec2(0.085, g.y_floor - 2.5 * d), d));
  const int on_heap = glued.add(test::square(Vec2(x_peak, g.y_collect + Hc + 0.5 * d - 1e-5), d));
  // A clump of two grains falling through the outlet, touching each other only.
  const int falling = glued.add(test::square(Vec2(0.1, g.y_floor - 3.0 * d), d));
  const int falling_too = glued.add(test::square(Vec2(0.1, g.y_floor - 4.0 * d + 1e-5), d));
  const std::vector<ContactSample> contacts = {{0, -1, 0, 0},       {in_slot, -2, 0, 0}, {under_floor, -3, 0, 0},
                                               {0, on_heap, 0, 0}, {falling, falling_too, 0, 0}};
  for (const bool reversed : {false, true}) {  // the order of a pair's indices does not matter
    std::vector<ContactSample> c = contacts;
    if (reversed) std::swap(c.back().i, c.back().j);
    const CraterMeasurements m = measure_crater(glued.view(), c, g, o);
    EXPECT_EQ(m.labels[in_slot], kRegionNone);
    EXPECT_EQ(m.labels[under_floor], kRegionNone);
    EXPECT_EQ(m.labels[on_heap], kRegionC);
    EXPECT_EQ(m.labels[falling], kRegionC);  // in flight: C, but no bin
    EXPECT_EQ(m.labels[falling_too], kRegionC);
    EXPECT_EQ(m.coordination.C.particles, 4);
    EXPECT_NEAR(m.heap_C.height, Hc + d - 1e-5, 1e-9);
    EXPECT_EQ(m.heap_C.x_peak, alone.heap_C.x_peak);
  }
  // Bare positional regions (contacts not known to be complete): all C, and
  // the glued grain in the slot tops the profile.
  o.contacts_complete = false;
  const CraterMeasurements bare = measure_crater(glued.view(), contacts, g, o);
  EXPECT_EQ(bare.labels[in_slot], kRegionC);
  EXPECT_NEAR(bare.heap_C.height, g.y_floor - g.y_collect, 1e-12);
}

}  // namespace
}  // namespace polygran::analysis
