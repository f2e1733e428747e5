// Figures of the simulation plane (paper Figs. 1, 4, 5, 8 and more): each
// takes a FrameData (vis/frame.h) and FigureOptions (vis/figure.h), renders
// off screen and returns the Figure; the overloads with a path also write it
// as PNG. Every figure has walls drawn, a scale bar in particle diameters and
// a caption line (series, k_coh, time, frame) unless switched off.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "vis/figure.h"
#include "vis/frame.h"

namespace polygran::vis {

// The world rectangle a figure shows by default: active walls and particles,
// plus padding_d particle diameters.
Rect default_view(const FrameData& frame, double padding_d = 2);

// The outlet: the gap between two active walls side by side (the two halves
// of the box floor) with nothing in between; walls named "*stopper*" (field
// array wall_names) are ignored. xmin/xmax = gap, ymin = ymax = its height
// (the higher of the two inner corners: the top of a flat floor, the lower
// ends of slanted hopper walls). The narrowest such gap; nullopt if none.
std::optional<Rect> find_outlet(const FrameData& frame);
// A window around the outlet: width max(2.5 gap, gap + 2 margin_d diameters),
// 60 % of it above the floor and 25 % below. nullopt without an outlet.
std::optional<Rect> outlet_window(const FrameData& frame, double margin_d = 10);

// Particles shaded by their filling layer (cell array layer), alternating
// shades (FigureOptions::layer_colors), walls drawn. Paper Figs. 4 and 5.
Figure render_layers(const FrameData& frame, const FigureOptions& options = {});

// Particles coloured by a cell array with viridis and a colour bar. array:
// any cell array of the particles; vectors are shown by magnitude; "speed"
// is |velocity|. Integer arrays with a small range (contacts) get one colour
// per value. Throws std::invalid_argument if the array does not exist.
Figure render_field(const FrameData& frame, const std::string& array,
                    const FigureOptions& options = {});

// The contact network as force chains: a segment between the centres of the
// two particles in contact (to the contact point for a wall contact), its
// width proportional to the magnitude of the net normal force, normal_force -
// cohesive_force (FigureOptions::max_chain_width_d at force_reference), over
// the particles in light grey: dark where the contact presses, vermillion
// where cohesion outweighs the repulsion and it pulls. Throws
// std::invalid_argument if the contacts lack either array.
Figure render_force_chains(const FrameData& frame, const FigureOptions& options = {});

// The outlet with a clogged arch (left) and the same outlet after cohesion
// was switched off (right), side by side in one image (paper Fig. 8). Both
// show FigureOptions::view, by default outlet_window(clogged), else the
// default view. Titles give each frame's k_coh and time.
Figure render_clogging(const FrameData& clogged, const FrameData& released,
                       const FigureOptions& options = {});

// The outline histogram of one region (sim/analysis's HeightProfile): bar k
// spans x in [edges[k], edges[k+1]] and y from `base` (the floor) up to
// tops[k] (m; NaN: empty bin, not drawn). edges.size() == tops.size() + 1.
struct OutlineHistogram {
  std::vector<double> edges;
  std::vector<double> tops;
  double base = 0;
  std::string label;  // e.g. "B": named in the caption
};
struct Table;  // vis/plots.h
// The histograms of sim/analysis's profile.csv (columns region, x_lo[m],
// x_hi[m], top[m]; one row per bin), one per region value, labelled A, B, C
// for regions 1, 2, 3; base is the floor's y.
std::vector<OutlineHistogram> histograms_from_profile(const Table& profile, double base);
// A straight line over the crater, e.g. the slope of the angle of repose.
struct OverlayLine {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};
// A text label at a world position (e.g. region letters).
struct OverlayLabel {
  std::string text;
  double x = 0, y = 0;
};
struct CraterOverlay {
  std::vector<OutlineHistogram> histograms;
  std::vector<OverlayLine> slopes;
  std::vector<OverlayLabel> labels;
  // Label regions A, B, C (cell array region) above their particles, unless
  // labels are given.
  bool auto_labels = true;
};

// The draining crater (paper Fig. 1): particles coloured by region (none,
// A, B, C; cell array region, else by layer), region letters, outline
// histograms and slope lines drawn over it.
Figure render_crater(const FrameData& frame, const CraterOverlay& overlay,
                     const FigureOptions& options = {});

// The same, written as PNG.
void render_layers(const FrameData& frame, const FigureOptions& options,
                   const std::filesystem::path& png);
void render_field(const FrameData& frame, const std::string& array, const FigureOptions& options,
                  const std::filesystem::path& png);
void render_force_chains(const FrameData& frame, const FigureOptions& options,
                         const std::filesystem::path& png);
void render_clogging(const FrameData& clogged, const FrameData& released,
                     const FigureOptions& options, const std::filesystem::path& png);
void render_crater(const FrameData& frame, const CraterOverlay& overlay,
                   const FigureOptions& options, const std::filesystem::path& png);

// The particles' values of `array` as render_field colours them (magnitude of
// vectors, "speed" = |velocity|); empty if absent.
std::vector<double> particle_values(const FrameData& frame, const std::string& array);

}  // namespace polygran::vis
