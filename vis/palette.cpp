#include "vis/palette.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include <vtkLookupTable.h>

namespace polygran::vis {

Rgb Rgb::hex(const char* code) {
  const std::string text = code == nullptr ? "(null)" : code;
  const bool hex_digits = text.size() == 7 && text[0] == '#' &&
                          text.find_first_not_of("0123456789abcdefABCDEF", 1) == std::string::npos;
  if (!hex_digits) throw std::invalid_argument("Rgb::hex: colour '" + text + "'; expected #RRGGBB (hexadecimal)");
  const long v = std::strtol(code + 1, nullptr, 16);
  return {((v >> 16) & 0xFF) / 255.0, ((v >> 8) & 0xFF) / 255.0, (v & 0xFF) / 255.0};
}

static unsigned char to8(double c) {
  return static_cast<unsigned char>(std::lround(std::clamp(c, 0.0, 1.0) * 255.0));
}
unsigned char Rgb::r8() const { return to8(r); }
unsigned char Rgb::g8() const { return to8(g); }
unsigned char Rgb::b8() const { return to8(b); }

namespace palette {
const Rgb black = Rgb::hex("#000000");
const Rgb orange = Rgb::hex("#E69F00");
const Rgb sky_blue = Rgb::hex("#56B4E9");
const Rgb bluish_green = Rgb::hex("#009E73");
const Rgb yellow = Rgb::hex("#F0E442");
const Rgb blue = Rgb::hex("#0072B2");
const Rgb vermillion = Rgb::hex("#D55E00");
const Rgb reddish_purple = Rgb::hex("#CC79A7");
const Rgb white = Rgb::hex("#FFFFFF");
const Rgb wall = Rgb::hex("#4D4D4D");
const Rgb light_grey = Rgb::hex("#D0D0D0");
const Rgb text = Rgb::hex("#1A1A1A");

Rgb series(int index) {
  static const Rgb order[] = {blue,           vermillion, bluish_green, orange,
                              reddish_purple, sky_blue,   black,        yellow};
  const int n = static_cast<int>(sizeof(order) / sizeof(order[0]));
  return order[((index % n) + n) % n];
}

std::vector<Rgb> layer_shades() { return {sky_blue, blue}; }

Rgb region(int region_code) {
  switch (region_code) {
    case 1: return orange;
    case 2: return bluish_green;
    case 3: return reddish_purple;
    default: return light_grey;
  }
}

Rgb viridis(double t) {
  // viridis sampled at 9 equidistant points (matplotlib's map); linear in
  // between, which stays within a couple of levels of the full table.
  static const char* stops[] = {"#440154", "#472D7B", "#3B528B", "#2C728E", "#21908C",
                                "#27AD81", "#5DC863", "#AADC32", "#FDE725"};
  constexpr int n = 9;
  if (!(t == t)) t = 0;  // NaN
  t = std::clamp(t, 0.0, 1.0) * (n - 1);
  const int i = std::min(static_cast<int>(t), n - 2);
  const double f = t - i;
  const Rgb a = Rgb::hex(stops[i]);
  const Rgb b = Rgb::hex(stops[i + 1]);
  return {a.r + f * (b.r - a.r), a.g + f * (b.g - a.g), a.b + f * (b.b - a.b)};
}

vtkSmartPointer<vtkLookupTable> viridis_table(double lo, double hi, int n, bool log_scale) {
  auto lut = vtkSmartPointer<vtkLookupTable>::New();
  n = std::max(n, 2);
  if (!(hi > lo)) hi = lo + 1;
  lut->SetNumberOfTableValues(n);
  lut->SetRange(lo, hi);
  if (log_scale) lut->SetScaleToLog10();
  for (int i = 0; i < n; ++i) {
    const Rgb c = viridis(static_cast<double>(i) / (n - 1));
    lut->SetTableValue(i, c.r, c.g, c.b, 1.0);
  }
  lut->SetBelowRangeColor(lut->GetTableValue(0));
  lut->SetAboveRangeColor(lut->GetTableValue(n - 1));
  lut->UseBelowRangeColorOn();
  lut->UseAboveRangeColorOn();
  lut->Build();
  return lut;
}

}  // namespace palette
}  // namespace polygran::vis
