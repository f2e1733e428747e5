// The one palette of every polygran figure, chosen to be colour-blind safe:
//  * categorical colours (layers, regions, plot series): Okabe & Ito (2008),
//    "Color Universal Design";
//  * continuous colour maps (speed, energy, contacts): viridis, which is
//    perceptually uniform and readable in grey scale.
#pragma once

#include <string>
#include <vector>

#include <vtkSmartPointer.h>

class vtkLookupTable;

namespace polygran::vis {

struct Rgb {
  double r = 0, g = 0, b = 0;  // 0..1
  static Rgb hex(const char* code);  // "#RRGGBB"
  unsigned char r8() const;
  unsigned char g8() const;
  unsigned char b8() const;
  bool operator==(const Rgb& o) const { return r8() == o.r8() && g8() == o.g8() && b8() == o.b8(); }
};

namespace palette {
// Okabe-Ito
extern const Rgb black;           // #000000
extern const Rgb orange;          // #E69F00
extern const Rgb sky_blue;        // #56B4E9
extern const Rgb bluish_green;    // #009E73
extern const Rgb yellow;          // #F0E442
extern const Rgb blue;            // #0072B2
extern const Rgb vermillion;      // #D55E00
extern const Rgb reddish_purple;  // #CC79A7
// neutrals used for background, walls and context
extern const Rgb white;       // figure background
extern const Rgb wall;        // #4D4D4D walls, floor, stopper
extern const Rgb light_grey;  // #D0D0D0 particles drawn as context
extern const Rgb text;        // #1A1A1A text, axes, scale bar

// Plot series colours in order: blue, vermillion, bluish green, orange,
// reddish purple, sky blue, black, yellow (cycles).
Rgb series(int index);

// Default shades of the filling layers, alternating (paper Figs. 4, 5):
// sky blue and blue, which differ in lightness too (survive grey print).
std::vector<Rgb> layer_shades();

// Region colours of the crater figure: none, A, B, C.
Rgb region(int region_code);

// viridis at t in [0, 1] (clamped).
Rgb viridis(double t);

// A vtkLookupTable with n viridis colours over [lo, hi]; log10 scale if asked.
vtkSmartPointer<vtkLookupTable> viridis_table(double lo, double hi, int n = 256,
                                              bool log_scale = false);
}  // namespace palette

}  // namespace polygran::vis
