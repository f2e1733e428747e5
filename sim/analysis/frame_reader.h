// Reading a frame of a run's VTK series back for analysis: the particles'
// outlines, centres, radii, velocities and the contacts (docs/output-format.md),
// so that the measurements of sim/analysis run on a finished run's files.
#pragma once

#include <vtkSmartPointer.h>

#include <filesystem>
#include <vector>

#include "analysis/inputs.h"

class vtkPolyData;

namespace polygran {

struct FrameSnapshot {
  double time = 0.0;  // s (field TimeValue)
  std::vector<Vec2> corners;
  std::vector<int> corner_begin, corner_count;
  std::vector<Vec2> position, velocity;
  std::vector<double> radius;
  std::vector<analysis::ContactSample> contacts;  // j = -1 - wall for wall contacts

  analysis::GrainsView grains() const {
    analysis::GrainsView g;
    g.corners = corners;
    g.corner_begin = corner_begin;
    g.corner_count = corner_count;
    g.position = position;
    g.radius = radius;
    g.velocity = velocity;
    return g;
  }
};

// Reads one VTK XML PolyData file (.vtp). Throws std::runtime_error naming the
// file when it is missing, or truncated or otherwise unreadable (with VTK's
// message), never an empty data set for a damaged file.
vtkSmartPointer<vtkPolyData> read_polydata_file(const std::filesystem::path& file);

// Reads frames/particles_NNNNNN.vtp and frames/contacts_NNNNNN.vtp of frame
// `frame` in run_dir. Throws std::runtime_error naming the file and the array
// when a file or an array of the format is missing.
FrameSnapshot read_frame(const std::filesystem::path& run_dir, int frame);

}  // namespace polygran
