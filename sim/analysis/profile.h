// Regions, heap outline and angle of repose of the draining crater
// (paper Sec. 3-4, Figs. 1, 6, 7, Eq. 0.2).
//
// Regions (paper Fig. 1), by a particle's centre of mass (x, y):
//   A (1): y >= y_floor and x_left <= x < x_outlet_left      (left of the outlet)
//   B (2): y >= y_floor and x_outlet_right <= x <= x_right   (right of the outlet)
//   C (3): y_collect <= y < y_floor and collect_left <= x <= collect_right
//          (the heap on the collecting floor; a particle in the outlet slot
//          below y_floor counts as C as well)
//   0    : anything else: above the outlet (x_outlet_left <= x < x_outlet_right,
//          y >= y_floor), outside the box, below the collecting floor, or
//          moving faster than max_speed (when velocities are given and
//          max_speed > 0).
// The labels are geometric: they are meant for the static configuration at
// the end of a run. While material still falls, the stream below the outlet
// is labelled C unless max_speed leaves it out.
//
// Heap outline (paper Fig. 1, "the histogram to measure the area under the
// slope ... the width of the bars was smaller than the particle size"): the
// x range of a region is tiled by n equal bins of width w <= the requested
// width (n = ceil(extent / requested)). top[k] is the largest y of the
// particle outlines over the closed x interval of bin k, computed exactly from
// the polygon edges: every edge is clipped to the bin and, since y is linear
// along an edge, its largest y in the bin is at one end of the clipped
// segment. A bin no outline meets is empty (top = NaN, height 0). Heights are
// measured from the floor the region rests on: y_floor for A and B,
// y_collect for C.
//
// Angle of repose, Eq. 0.2: tan(phi) = 2 area / base^2, i.e. phi is the angle
// of the right triangle with the same base and area as the material, its
// vertical leg at the wall.
//   A and B ("slopes", measure_slope): the base starts at the side wall and
//     ends at the toe: walking from the wall towards the outlet, the toe is the
//     near (wall-side) edge of the first bin whose height is <= floor_threshold
//     (bare floor), counted only after the first bin with material; if the
//     material reaches the outlet, the toe is the outlet edge. base = |x_toe -
//     x_wall| (m), area = w * sum of the heights of the bins between wall and
//     toe (m^2). Material beyond the first bare bin (a detached grain near the
//     outlet) does not count.
//   C ("heap", measure_heap): the peak is the bin of largest height (the
//     middle one of several equal maxima), x_peak its centre. Each flank is
//     treated as a right triangle with its vertical leg at x_peak: the foot is
//     the near (peak-side) edge of the first bare bin walking outwards from
//     the peak, or the end of the collecting range; base = |x_peak - x_foot|,
//     area = w * (sum of the flank's bin heights + half the peak bin's height).
//     tan(phi_flank) = 2 area / base^2 and phi_C = the mean of the two flank
//     angles (the one valid flank if the other has no base).
//   Least-squares comparison (paper: "for non cohesive materials ... the
//     tangent of the slope"): a straight line y = a + b x fitted to the
//     (bin centre, height) points of the slope, leaving out the fraction
//     fit_margin of the base at each end (the wall / peak and the toe / foot,
//     where the outline bends), fit_angle = atan(|b|) with the sign chosen so
//     that a slope falling from the wall (peak) to the toe (foot) is positive.
//
// Resolution: for an exact straight slope the bin maxima overestimate the
// area by at most w * H (H the height at the wall): each bin of a monotone
// outline is counted at its highest point. With the toe on a bin edge the
// histogram area is exactly (L + w) H / 2, so tan(phi) is overestimated by
// the factor 1 + w / L; the least-squares slope of a straight outline is
// exact, since the bin maxima lie on the line shifted by w / 2.
#pragma once

#include <cmath>
#include <limits>
#include <vector>

#include "analysis/inputs.h"

namespace polygran::analysis {

enum Region : int { kRegionNone = 0, kRegionA = 1, kRegionB = 2, kRegionC = 3 };

// One label per particle (see the table above). max_speed in m/s; ignored if
// <= 0 or if grains.velocity is empty.
std::vector<int> region_labels(const GrainsView& grains, const CraterGeometry& geometry,
                               double max_speed = 0.0);

// The material in the box: centre of mass with y >= y_floor and
// x_left <= x <= x_right (regions A, B and the particles above the outlet),
// not moving faster than max_speed. 1 for the particles that feed the
// outline of A and B.
std::vector<unsigned char> in_box_mask(const GrainsView& grains, const CraterGeometry& geometry,
                                       double max_speed = 0.0);

// 1 where labels[p] == region.
std::vector<unsigned char> region_mask(Span<int> labels, int region);

struct HeightProfile {
  double x_begin = 0.0;    // m, left edge of bin 0
  double bin_width = 0.0;  // m
  double base = 0.0;       // m, the floor's y, heights are measured from it
  std::vector<double> top; // m, largest y of the outlines in each bin; NaN: empty

  int size() const { return static_cast<int>(top.size()); }
  double x_end() const { return x_begin + size() * bin_width; }
  double bin_lo(int k) const { return x_begin + k * bin_width; }
  double bin_hi(int k) const { return x_begin + (k + 1) * bin_width; }
  double bin_centre(int k) const { return x_begin + (k + 0.5) * bin_width; }
  bool filled(int k) const { return !std::isnan(top[k]); }
  // max(0, top - base); 0 for an empty bin (m).
  double height(int k) const;
};

// The outline of the particles with include[p] != 0 (all particles if
// include is empty) over [x_begin, x_end], bins of width <= max_bin_width
// tiling the range exactly. Throws std::invalid_argument for an empty range
// or a non-positive width.
HeightProfile height_profile(const GrainsView& grains, Span<unsigned char> include,
                             double x_begin, double x_end, double max_bin_width, double base);

// Which end of a slope's profile the side wall is at: region A's profile has
// its wall at x_begin (left), region B's at x_end (right).
enum class WallSide { left, right };

struct SlopeOptions {
  // m: a bin with height <= floor_threshold (+ 1e-9 bin widths for rounding)
  // is bare floor.
  double floor_threshold = 0.0;
  double fit_margin = 0.1;       // fraction of the base left out at each end of the fit
};

// A side slope (region A or B).
struct SlopeMeasurement {
  bool valid = false;       // a base of positive length with material on it
  double x_wall = kNaN;     // m
  double x_toe = kNaN;      // m
  double base = kNaN;       // m, |x_toe - x_wall|
  double area = kNaN;       // m^2, under the outline, above the floor
  double tan_phi = kNaN;    // Eq. 0.2
  double angle = kNaN;      // rad, atan(tan_phi)
  int first_bin = 0;        // bins [first_bin, last_bin) lie under the slope
  int last_bin = 0;
  double fit_slope = kNaN;  // dy/dx of the least-squares line (signed)
  double fit_angle = kNaN;  // rad, positive for a slope falling towards the toe
  int fit_points = 0;
};

SlopeMeasurement measure_slope(const HeightProfile& profile, WallSide wall,
                               const SlopeOptions& options = SlopeOptions());

// One flank of heap C, a right triangle with its vertical leg at the peak.
struct FlankMeasurement {
  bool valid = false;
  double x_foot = kNaN;     // m
  double base = kNaN;       // m, |x_peak - x_foot|
  double area = kNaN;       // m^2
  double tan_phi = kNaN;
  double angle = kNaN;      // rad
  double fit_slope = kNaN;  // dy/dx (signed)
  double fit_angle = kNaN;  // rad, positive for a flank falling away from the peak
  int fit_points = 0;
};

struct HeapMeasurement {
  bool valid = false;       // at least one valid flank
  int peak_bin = -1;
  double x_peak = kNaN;     // m
  double height = kNaN;     // m, of the peak bin above the floor
  FlankMeasurement left, right;
  double angle = kNaN;      // rad, mean of the valid flanks' angles
  double fit_angle = kNaN;  // rad, mean of the valid flanks' fitted angles
};

HeapMeasurement measure_heap(const HeightProfile& profile,
                             const SlopeOptions& options = SlopeOptions());

// The least-squares line y = a + b x through the points; returns false (a, b
// untouched) for fewer than 2 points or coincident x.
bool fit_line(Span<double> x, Span<double> y, double& a, double& b);

}  // namespace polygran::analysis
