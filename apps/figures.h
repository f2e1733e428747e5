// The standard figures of a run folder and of a sweep folder, rendered with
// vis/ (off screen). The glue between the run's files and the renderers.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace polygran::app {

// Figure kinds: layers, crater, speed, contacts, kinetic_energy,
// force_chains, clogging, outflow, animation ("all": every kind that
// applies; "animation" only when asked).
struct FigureRequest {
  std::vector<std::string> what = {"all"};
  int frame = -1;       // series.pvd entry; negative counts from the end
  int width = 1600;     // px
};

// Renders into run_dir/figures/ and returns the files written. Throws
// UsageError (exit_codes.h) for a frame that does not exist or a figure asked
// for by name that the run cannot have.
std::vector<std::filesystem::path> render_run_figures(const std::filesystem::path& run_dir,
                                                      const FigureRequest& request);

// The paper's plots from a sweep folder's sweep.csv (and each run's
// spectrum.csv and outflow.csv), into sweep_dir/figures/; none (and no
// folder) if the table is not that of a crater sweep over k_coh.
std::vector<std::filesystem::path> render_sweep_figures(const std::filesystem::path& sweep_dir);

const std::vector<std::string>& figure_kinds();

}  // namespace polygran::app
