// Comparing rendered figures with the baseline PNGs in data/baselines/.
//
// A figure passes when vtkImageDifference, with Averaging on (each pixel may
// also match the 3x3 mean of the other image, so that single-pixel noise does
// not count) and AllowShift off, with a per-channel threshold of
// kChannelThreshold levels, gives a thresholded error <= kMaxError. The
// error sums over the pixels the excess of each channel's difference over
// the threshold, divided by 3 x 255.
//  * Rendering is deterministic (Mesa's llvmpipe, fixed-point rasterisation):
//    the same build gives 0, byte-identical PNGs.
//  * kChannelThreshold = 16: small shifts of anti-aliased edges or glyph
//    coverage between Mesa builds or CPUs (a few levels) are ignored.
//  * kMaxError = 1.5: measured on the 400 px layers figure, one particle in
//    the wrong layer shade gives 8.3, one changed caption digit 2.0 to 2.5,
//    anti-aliasing off 95, the two layer shades swapped 1290; all fail.
//    (vtkImageDifference's defaults, threshold 105 with shifts, would let the
//    first two pass, and even the two layer shades, 55..86 levels apart.)
//
// On failure the new image and the difference image are written into
// POLYGRAN_TEST_OUTPUT_DIR (the build tree, tests/vis/image-output/) as
// <name>.png and <name>.diff.png, and both paths are printed with the
// baseline's; a comparison that passes removes them (they would tell of a
// failure that no longer is). POLYGRAN_UPDATE_BASELINES=1 in the environment
// (re)writes the baselines instead of comparing.
#pragma once

#include <string>

#include "vis/figure.h"

namespace polygran::vis::test {

constexpr double kChannelThreshold = 16;
constexpr double kMaxError = 1.5;

struct Comparison {
  bool passed = false;
  double error = 0;       // thresholded error
  std::string message;    // what happened, with the paths
};

// Baseline <baseline_dir>/<name>.png; failures written into output_dir.
Comparison compare_with_baseline(const Figure& figure, const std::string& name,
                                 const std::string& baseline_dir, const std::string& output_dir);
// The same with POLYGRAN_BASELINE_DIR and POLYGRAN_TEST_OUTPUT_DIR.
Comparison compare_with_baseline(const Figure& figure, const std::string& name);

std::string output_dir();
std::string baseline_dir();

}  // namespace polygran::vis::test
