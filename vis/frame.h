// One frame of a run, as the renderers take it, and reading it from a run
// folder (docs/output-format.md: series.pvd + frames/*.vtp).
#pragma once

#include <array>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <vtkSmartPointer.h>

#include <vtkPolyData.h>

namespace polygran::vis {

// The three parts of a frame. Any may be null or empty. Renderers read only
// the arrays of docs/output-format.md: particles (polygon cells; id, layer,
// radius, velocity, contacts, kinetic_energy, region, center), contacts (line
// cells S1->S2; i, j, normal_force, ...), walls (polygon cells; active).
struct FrameData {
  vtkSmartPointer<vtkPolyData> particles;
  vtkSmartPointer<vtkPolyData> contacts;
  vtkSmartPointer<vtkPolyData> walls;
  double time = std::numeric_limits<double>::quiet_NaN();   // s (field TimeValue)
  double k_coh = std::numeric_limits<double>::quiet_NaN();  // N/m (field k_coh)
  int frame = -1;                                           // frame number
  std::string series;                                       // caption label (run folder name)
};

// One frame as listed in series.pvd.
struct SeriesEntry {
  double time = 0;  // s
  int frame = 0;    // frame number, from the file name (particles_NNNNNN.vtp)
  std::filesystem::path particles, contacts, walls;  // absolute; empty if not listed
};

// The frames that RUN/series.pvd lists, in time order. Throws
// std::runtime_error if the file is missing or not a VTK collection.
std::vector<SeriesEntry> read_series(const std::filesystem::path& run_dir);

// Reads the index-th frame that series.pvd lists (0 = first; negative counts
// from the end, -1 = last). Fills time and k_coh from the field data (time
// falls back to the .pvd timestep), series from the run folder's name.
FrameData load_frame(const std::filesystem::path& run_dir, int index);
FrameData load_frame(const SeriesEntry& entry, const std::string& series = {});

// The two panels of the clogging figure (paper Fig. 8), as indices into
// `series`: `clogged`, the last frame written after the stopper was removed
// at `opening_time` and before the clog was detected at `clog_detected_time`
// (s; the frame of a step is written after the protocol acted on it, so the
// frame of the opening step shows the outlet open and that of the detecting
// step the unclogging test begun); `released`, the first frame at least half
// a `clog_time` (s, the protocol's) after k_coh reached 0 at
// `cohesion_off_time` (the end of the unclogging test's ramp), when the arch
// has had time to give way, or, if the run ended sooner (`run_ended`), its
// last frame when k_coh was 0 there. Either is -1 when no frame qualifies
// (frames too far apart, a run that ended while k_coh was still on its ramp,
// or a run interrupted before then). Throws std::invalid_argument for an
// empty series.
struct ClogPanels {
  int clogged = -1;
  int released = -1;
};
ClogPanels clogging_panels(const std::vector<SeriesEntry>& series, double opening_time,
                           double clog_detected_time, double cohesion_off_time, double clog_time,
                           bool run_ended);

// Mean particle diameter, 2 x mean circumradius (cell array radius); from the
// cells' bounding boxes if that array is absent; NaN without particles.
double mean_diameter(const FrameData& frame);

// World-space centre of each particle cell: cell array "center" if present,
// else the mean of its corners. Size = number of cells, (x, y) pairs.
std::vector<std::array<double, 2>> particle_centers(const vtkPolyData& particles);

}  // namespace polygran::vis
