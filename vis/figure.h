// What every rendered figure shares: its options, the image it becomes, the
// mapping from world to pixels, and writing it as PNG.
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <vtkSmartPointer.h>

#include "vis/palette.h"

#include <vtkImageData.h>

namespace polygran::vis {

// An axis-aligned rectangle of the simulation plane, m.
struct Rect {
  double xmin = 0, xmax = 0, ymin = 0, ymax = 0;
  double width() const { return xmax - xmin; }
  double height() const { return ymax - ymin; }
  bool empty() const { return !(xmax > xmin) || !(ymax > ymin); }
};

// Where one scene of a figure landed in the image: a viewport of the image
// (pixels, origin at the bottom-left corner, as in vtkImageData) showing the
// world rectangle `world` at `pixels_per_metre`.
struct SceneView {
  int x0 = 0, y0 = 0, width = 0, height = 0;  // viewport, pixels
  Rect world;                                  // what the viewport shows, m
  double pixels_per_metre = 0;
  // Continuous pixel coordinates (i right, j up from the image bottom) of a
  // world point; pixel (i, j) covers [i, i+1) x [j, j+1).
  std::array<double, 2> to_pixel(double x, double y) const;
};

// A rendered figure: RGB unsigned char image (row 0 at the bottom) and, for
// scenes of the simulation plane, where each scene is (empty for plots).
struct Figure {
  vtkSmartPointer<vtkImageData> image;
  std::vector<SceneView> views;
  // The labels of the colour bar, bottom to top (empty without one).
  std::vector<std::string> colorbar_labels;
  // A scene's caption lines as drawn, top to bottom (empty without one).
  std::vector<std::string> caption_lines;
  // A plot's labelled axis ticks, left to right and bottom to top (empty for
  // scenes).
  std::vector<std::string> x_tick_labels, y_tick_labels;
  int width() const;
  int height() const;
  // RGB of pixel (i, j), j counted from the bottom.
  std::array<unsigned char, 3> pixel(int i, int j) const;
};

// Writes the figure as PNG (8-bit RGB), creating the parent folders.
// Throws std::runtime_error on failure.
void save_png(const Figure& figure, const std::filesystem::path& png);

enum class Edges { Auto, On, Off };

// The narrowest scene figure (px): room for a caption line and a scale bar.
inline constexpr int kMinFigureWidth = 64;

// Options of the scene figures (render_* in vis/scenes.h). Defaults give a
// print-ready figure; every size is in pixels unless named otherwise.
struct FigureOptions {
  // Image size. height = 0: from the aspect ratio of the view.
  int width = 1600;
  int height = 0;

  // Anti-aliasing: MSAA samples (0 = off; clamped to what GL offers: 4 with
  // llvmpipe), or FXAA on the scenes instead (fxaa = true turns MSAA off:
  // VTK 9.1's FXAA fails on a multisampled framebuffer).
  int multisamples = 8;
  bool fxaa = false;

  // Text is font_pt points tall when the image is printed print_width_cm
  // wide (never below 10 px). 8 pt at 12 cm: 38 px on a 1600 px image.
  double font_pt = 8;
  double print_width_cm = 12;

  // World rectangle to show; default: walls and particles, plus padding_d
  // particle diameters around them.
  std::optional<Rect> view;
  double padding_d = 2;

  // Annotations. The caption line reads
  //   "<series> | k_coh = ... N/m | t = ... s | frame N | <caption_text>";
  // series overrides FrameData::series when not empty.
  bool caption = true;
  std::string caption_text;
  std::string series;
  bool scale_bar = true;  // a bar of a round number of particle diameters

  // Particles. Edges::Auto draws outlines once particles are >= 12 px wide.
  Edges edges = Edges::Auto;
  // Colours of the filling layers, cycled (layer % size); empty: the
  // alternating shades of palette::layer_shades().
  std::vector<Rgb> layer_colors;

  // Walls: inactive ones (active == 0, e.g. the stopper after opening) are
  // left out unless asked for; then they are drawn as an outline.
  bool draw_inactive_walls = false;

  // Colour maps (render_field): fixed range (default: the data's), log10
  // scale, colour bar title (default: array name and unit).
  std::optional<std::pair<double, double>> range;
  bool log_scale = false;
  // A log scale without a fixed range spans at most this many decades,
  // down from the decade above the largest value: the grains at rest sit at
  // rounding noise (1e-28 J beside 1e-7 J) and would squeeze the moving ones
  // into one end of the bar. Lower values take the lowest colour, and the
  // bar's lowest label reads "<= ...".
  int log_decades = 10;
  std::string colorbar_title;
  bool colorbar = true;

  // Force chains: the line of a net normal force of magnitude
  // force_reference (default the largest in the frame) is max_chain_width_d
  // particle diameters wide; a force above 4 force_reference is drawn 4 times
  // as wide (a chosen reference far below the frame's forces would otherwise
  // cover the particles).
  double force_reference = 0;
  double max_chain_width_d = 0.4;
};

// Font size in pixels that FigureOptions' print rule gives for an image of
// `width` pixels.
int font_pixels(double font_pt, double print_width_cm, int width);

}  // namespace polygran::vis
