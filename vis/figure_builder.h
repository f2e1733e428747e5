// Internal to polygran_vis: the layout and annotation machinery shared by the
// scene figures and the plots. Not part of the documented API.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include <vtkSmartPointer.h>

#include "vis/figure.h"
#include "vis/offscreen_context.h"
#include "vis/palette.h"

class vtkActor;
class vtkActor2D;
class vtkLookupTable;
class vtkPolyData;
class vtkRenderer;
class vtkTextProperty;

namespace polygran::vis::detail {

// The font file of every figure: DejaVu Sans (Debian's fonts-dejavu-core,
// full Unicode) if installed, else "" = VTK's embedded Arial (ASCII is safe).
const std::string& font_file();
bool unicode_text();  // true when font_file() is DejaVu

void style_text(vtkTextProperty* p, int size_px, const Rgb& color, bool bold = false);

// Figure text is written as plain strings and typeset where it is drawn: the
// paper's symbol k_coh becomes k with the subscript "coh". Only the word
// k_coh is the symbol; a key that contains it (law.k_coh, k_coh_configured)
// is drawn as written, underscore and all.
struct TextPiece {
  std::string text;
  bool subscript = false;
};
std::vector<TextPiece> typeset(const std::string& s);
// A subscript's font size for text of size_px.
int subscript_size(int size_px);
// A typeset line laid out at size_px: each piece with its size and its offset
// (px) from the bottom-left corner of the line box. Pieces of one size share
// the baseline; a subscript's baseline lies 0.18 of size_px below it. (Every
// string of one size has the same line box in VTK's FreeType metrics, its
// bottom the font's descent below the baseline.) width, height: the line box.
struct LaidOutText {
  struct Piece {
    std::string text;
    int size_px;
    int dx, dy;
  };
  std::vector<Piece> pieces;
  int width = 0, height = 0;
};
LaidOutText lay_out(const std::string& s, int size_px, bool bold = false);
// Width and height in pixels of `s`, typeset, drawn at size_px.
std::array<int, 2> text_extent(const std::string& s, int size_px, bool bold = false);
// `s`, typeset, as 2D text of `renderer` at (x, y) px: hjust/vjust 0 =
// left/bottom, 1 = centre, 2 = right/top of its line box, turned by
// `orientation` degrees (counter-clockwise) about that point.
void add_text(vtkRenderer* renderer, const std::string& s, double x, double y, int size_px, const Rgb& color,
              int hjust, int vjust, bool bold = false, double orientation = 0);

// 3 significant digits (all the integer digits from 1,000 to 9,999: "5000");
// from 10,000 and below 0.01 powers of ten as "3.5·10⁵" (or "3.5e5" without Unicode).
std::string format_number(double v, int significant = 3);
// "10⁻³" (or "1e-3" without Unicode).
std::string power_of_ten(int exponent);
// "1.2 s", "12.3 ms", ... for times; "1.00 mm" etc. for lengths.
std::string format_time(double seconds);
std::string format_length(double metres);

// Round "nice" ticks (1, 2, 5 x 10^k) covering [lo, hi], about `target` of them.
std::vector<double> nice_ticks(double lo, double hi, int target = 5);

// Labels of evenly spaced ticks (nice_ticks), all in one style: the same
// number of decimals, enough for the step ("0.014", "0.010", "0.008"), or
// powers of ten for all of them when the largest is 1e5 or more or below
// 1e-3.
std::vector<std::string> linear_tick_labels(const std::vector<double>& ticks);
// Ticks of a log scale over [lo, hi] (0 < lo < hi): the powers of ten inside
// it, every decade or every 2nd, 3rd, 5th, 10th, 20th, ... (exponents that are
// multiples of the step, the smallest step that gives at most max_labels,
// which is taken as at least 2; the lowest and the highest decade if those
// multiples give fewer than two). Empty when no power of ten is inside.
std::vector<double> log_ticks(double lo, double hi, int max_labels);

// Polygons (or lines) in pixel coordinates of the overlay.
vtkSmartPointer<vtkActor2D> make_2d_actor(vtkPolyData* pixels, const Rgb& color,
                                          double opacity = 1.0, double line_width = 1.0);
// Rectangle as a polygon cell.
void append_rect(vtkPolyData* into, double x0, double y0, double x1, double y1);

// Polydata drawn flat (no lighting) in world coordinates, one colour per cell
// (rgb: 3 unsigned char per cell) or a single colour.
vtkSmartPointer<vtkActor> make_flat_actor(vtkPolyData* data, const std::vector<Rgb>* cell_colors,
                                          const Rgb& color, double opacity = 1.0);

// A figure of one or more scenes of the simulation plane side by side, with
// a bottom strip (scale bar, caption), an optional title above each scene and
// an optional colour bar on the right.
class SceneFigure {
public:
  struct Layout {
    std::vector<Rect> worlds;  // one per scene, left to right
    bool colorbar = false;
    bool titles = false;
    bool scale_bar = true;
    // The caption, its parts separated by "  |  "; wrapped at the separators
    // onto up to three lines when it does not fit on one.
    std::string caption;
  };
  SceneFigure(const FigureOptions& options, const Layout& layout);
  ~SceneFigure();

  int font() const { return font_; }
  int scenes() const { return static_cast<int>(views_.size()); }
  vtkRenderer* scene(int i) const;
  vtkRenderer* overlay() const;
  const SceneView& view(int i) const { return views_[static_cast<std::size_t>(i)]; }

  // Text in overlay pixels; hjust/vjust 0 = left/bottom, 1 = centre, 2 = right/top.
  void add_text(const std::string& s, double x, double y, int size_px, const Rgb& color,
                int hjust = 0, int vjust = 0, bool bold = false, double orientation = 0);
  // One title above each scene, all in the same (largest fitting) size.
  void add_titles(const std::vector<std::string>& titles);
  // A bar of a round number of diameters d under scene 0, labelled, above
  // the caption (which the constructor draws).
  void add_scale_bar(double d);
  // Colour bar right of the scenes. discrete: integer classes lo..hi.
  // open_below: values under lo are drawn in lo's colour; the lowest label
  // reads "<= lo" (a log scale cut at FigureOptions::log_decades).
  void add_colorbar(vtkLookupTable* lut, double lo, double hi, bool log_scale, bool discrete,
                    const std::string& title, bool open_below = false);

  Figure finish();

private:
  int font_ = 12;
  int margin_ = 8;
  int strip_ = 0;
  int bar_y_ = 0;  // bottom of the scale bar
  int caption_size_ = 0;
  std::vector<std::string> caption_lines_;
  void draw_caption();
  int colorbar_width_ = 0;
  std::vector<std::string> colorbar_labels_;
  int title_height_ = 0;
  std::unique_ptr<OffscreenCanvas> canvas_;
  vtkSmartPointer<vtkRenderer> background_;
  std::vector<vtkSmartPointer<vtkRenderer>> scene_renderers_;
  vtkSmartPointer<vtkRenderer> overlay_;
  std::vector<SceneView> views_;
};

// The caption line of a frame.
std::string frame_caption(const std::string& series, double k_coh, double time, int frame,
                          const std::string& extra);

}  // namespace polygran::vis::detail
