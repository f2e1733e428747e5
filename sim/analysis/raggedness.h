// Raggedness of the slopes: power spectrum of the outline minus the straight
// slope (paper Sec. 7, Fig. 10).
//
// Residual: for the N bins under a slope of region A or B (SlopeMeasurement
// bins [first_bin, last_bin), ordered from the wall to the toe), with x_k the
// bin centre and s_k = |x_toe - x_k| its distance from the toe, the height
// h_k less a straight slope (m):
//  * equal_area (the paper's, the default): r_k = h_k - tan(phi) * s_k, phi
//    the angle of Eq. 0.2 (paper: "we subtracted the straight slope (computed
//    from phi computed in Eq. 0.2) from the real slope"). When the base is a
//    whole number of bins (the toe on a bin edge, as measure_slope finds it),
//    sum_k w s_k = base^2 / 2, so the residual has zero mean exactly. The
//    line ends at height 0 at the toe: a straight slope that ends h_0 above
//    the floor (at the outlet's edge, where the material reaches it) leaves
//    a ramp from -h_0 to +h_0 (rms h_0 / sqrt 3) whose spectrum falls as 1 / m^2 over
//    every mode, roughness of no grain.
//  * least_squares: r_k = h_k - (a + b s_k), the line fitted to the N
//    points (s_k, h_k): any straight outline, wherever it ends, and the
//    bins' stair on it leave no residual.
//
// Spectrum: R_m = sum_{k=0}^{N-1} g_k r_k exp(-2 pi i k m / N) (Eigen::FFT,
// forward, unscaled), g_k = 1 (no window, the default) or the Hann window
// g_k = sin^2(pi k / N). One-sided power for the modes m = 0 .. floor(N/2):
//     P_0 = |R_0|^2 / (N^2 G),  P_m = 2 |R_m|^2 / (N^2 G) for 0 < m < N/2,
//     P_{N/2} = |R_{N/2}|^2 / (N^2 G) (even N),  G = mean(g_k^2),
// so that sum_m P_m = mean(r_k^2) (Parseval, exact without window): P_m is
// the mean square of the outline's roughness at mode m, in m^2 (written in
// particle diameters squared), independent of the bin width and of N. A
// sine of amplitude a with m whole periods over the base shows as P_m = a^2/2.
//
// Wavenumber: mode m has wavelength l / m, l the base length of the slope;
// its wavenumber in the paper's units of 1/l is q = m (a spatial frequency of
// m / l in 1/m; multiply by 2 pi for the angular wavenumber). Because the unit
// is each slope's own base, the spectra of A and B are averaged mode by mode
// (paper Fig. 10: "the data from region A and region B were averaged"), over
// the modes both have.
#pragma once

#include <vector>

#include "analysis/inputs.h"
#include "analysis/profile.h"

namespace polygran::analysis {

struct PowerSpectrum {
  double base_length = 0.0;    // l (m); for an average, the mean of the two
  double bin_width = 0.0;      // m (for an average, the mean of the two)
  int samples = 0;             // N (for an average, the smaller N)
  std::vector<double> power;   // P_m, m = 0 .. floor(N/2), m^2

  // Mode m has the wavenumber q_m = m in the paper's units of 1/l (Fig. 10).
  int size() const { return static_cast<int>(power.size()); }
  // sum_{m >= 1} P_m: the mean square residual about its mean (m^2).
  double roughness_mean_square() const;
};

// The straight slope the residual is taken about (see above).
enum class SlopeReference { equal_area, least_squares };

// The residual r_k of a slope (empty if the slope is not valid).
std::vector<double> slope_residual(const HeightProfile& profile, WallSide wall,
                                   const SlopeMeasurement& slope,
                                   SlopeReference reference = SlopeReference::equal_area);

// The one-sided power spectrum of samples spaced bin_width apart (see above).
PowerSpectrum power_spectrum(Span<double> samples, double bin_width, bool hann_window = false);

// slope_residual + power_spectrum; an empty spectrum for an invalid slope.
PowerSpectrum slope_spectrum(const HeightProfile& profile, WallSide wall,
                             const SlopeMeasurement& slope, bool hann_window = false,
                             SlopeReference reference = SlopeReference::equal_area);

// The mode-by-mode mean of two spectra over the modes both have; if one is
// empty, the other.
PowerSpectrum average_spectra(const PowerSpectrum& a, const PowerSpectrum& b);

}  // namespace polygran::analysis
