// The standard figures of a run folder and of a sweep folder, rendered with
// vis/ (off screen). The glue between the run's files and the renderers.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace polygran::app {

// Plots are drawn this wide (4:3), and the frames of an animation this wide
// (many frames, an mp4 of moderate size), unless a width is asked for.
inline constexpr int kPlotWidth = 1200;      // px
inline constexpr int kAnimationWidth = 960;  // px

struct FigureRequest {
  std::vector<std::string> what = {"all"};
  int frame = -1;       // series.pvd entry; negative counts from the end
  int width = 1600;     // px, of the scenes
  int plot_width = kPlotWidth;  // px, of the plots (outflow)
  int animation_width = kAnimationWidth;  // px, of the animation's frames
};

// Renders into run_dir/figures/ and returns the files written. Throws
// UsageError (exit_codes.h) for a frame that does not exist or a figure asked
// for by name that the run cannot have.
std::vector<std::filesystem::path> render_run_figures(const std::filesystem::path& run_dir,
                                                      const FigureRequest& request);

// The paper's plots from a sweep folder's sweep.csv (and each run's
// spectrum.csv and outflow.csv), into sweep_dir/figures/, `width` pixels wide
// (4:3); none (and no folder) if the table is not that of a crater sweep.
std::vector<std::filesystem::path> render_sweep_figures(const std::filesystem::path& sweep_dir,
                                                        int width = kPlotWidth);

// Figure kinds: layers, crater, speed, contacts, kinetic_energy,
// force_chains, clogging, outflow, animation ("all": every kind that
// applies; "animation" only when asked).
const std::vector<std::string>& figure_kinds();

}  // namespace polygran::app
