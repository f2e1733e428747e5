#include "vis/frame.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <regex>
#include <stdexcept>

#include <vtkCell.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>

#include "analysis/frame_reader.h"
#include "io/vtk_series.h"

namespace fs = std::filesystem;

namespace polygran::vis {
namespace {

int frame_number_from(const fs::path& file) {
  static const std::regex digits("_([0-9]+)\\.vtp$");
  std::smatch m;
  const std::string name = file.filename().string();
  if (std::regex_search(name, m, digits)) return std::stoi(m[1].str());
  return -1;
}

vtkSmartPointer<vtkPolyData> read_vtp(const fs::path& file) {
  if (file.empty()) return nullptr;
  return read_polydata_file(file);
}

double field_value(vtkPolyData* data, const char* name) {
  if (data == nullptr || data->GetFieldData() == nullptr) return std::nan("");
  vtkDataArray* a = data->GetFieldData()->GetArray(name);
  if (a == nullptr || a->GetNumberOfTuples() < 1) return std::nan("");
  return a->GetComponent(0, 0);
}

}  // namespace

std::vector<SeriesEntry> read_series(const fs::path& run_dir) {
  const fs::path pvd = run_dir / "series.pvd";
  // Group the DataSet entries by timestep; part 0/1/2 = particles/contacts/walls
  // (docs/output-format.md).
  std::map<double, SeriesEntry> by_time;
  for (const PvdEntry& d : read_pvd(pvd)) {
    SeriesEntry& e = by_time[d.timestep];
    e.time = d.timestep;
    const fs::path file = fs::path(d.file).is_absolute() ? fs::path(d.file) : run_dir / d.file;
    switch (d.part) {
      case 0: e.particles = file; break;
      case 1: e.contacts = file; break;
      case 2: e.walls = file; break;
      default:
        throw std::runtime_error("'" + pvd.string() + "': DataSet '" + d.file + "' has part " +
                                 std::to_string(d.part) + ", expected 0 (particles), 1 (contacts) or 2 (walls)");
    }
  }
  std::vector<SeriesEntry> out;
  out.reserve(by_time.size());
  for (auto& [t, e] : by_time) {
    const fs::path& any = !e.particles.empty() ? e.particles : !e.contacts.empty() ? e.contacts : e.walls;
    e.frame = frame_number_from(any);
    if (e.frame < 0) e.frame = static_cast<int>(out.size());
    out.push_back(e);
  }
  return out;
}

FrameData load_frame(const SeriesEntry& entry, const std::string& series) {
  FrameData f;
  f.particles = read_vtp(entry.particles);
  f.contacts = read_vtp(entry.contacts);
  f.walls = read_vtp(entry.walls);
  f.frame = entry.frame;
  f.series = series;
  for (vtkPolyData* part : {f.particles.Get(), f.contacts.Get(), f.walls.Get()}) {
    if (std::isnan(f.time)) f.time = field_value(part, "TimeValue");
    if (std::isnan(f.k_coh)) f.k_coh = field_value(part, "k_coh");
  }
  if (std::isnan(f.time)) f.time = entry.time;
  return f;
}

FrameData load_frame(const fs::path& run_dir, int index) {
  const std::vector<SeriesEntry> entries = read_series(run_dir);
  if (entries.empty()) throw std::runtime_error(run_dir.string() + "/series.pvd lists no frame");
  const int n = static_cast<int>(entries.size());
  const int i = index < 0 ? n + index : index;
  if (i < 0 || i >= n)
    throw std::out_of_range("frame index " + std::to_string(index) + " outside 0.." +
                            std::to_string(n - 1));
  fs::path dir = run_dir;
  if (dir.filename().empty()) dir = dir.parent_path();  // "run/" -> "run"
  return load_frame(entries[static_cast<std::size_t>(i)],
                    fs::weakly_canonical(dir).filename().string());
}

ClogPanels clogging_panels(const std::vector<SeriesEntry>& series, double opening_time,
                           double clog_detected_time, double cohesion_off_time, double clog_time,
                           bool run_ended) {
  if (series.empty()) throw std::invalid_argument("clogging_panels: the series lists no frame");
  const int count = static_cast<int>(series.size());
  ClogPanels p;
  for (int k = 0; k < count; ++k)
    if (series[k].time >= opening_time && series[k].time < clog_detected_time) p.clogged = k;
  const double released_at = cohesion_off_time + 0.5 * clog_time;
  if (run_ended && series[count - 1].time >= cohesion_off_time) p.released = count - 1;
  for (int k = count - 1; k >= 0 && series[k].time >= released_at; --k) p.released = k;
  return p;
}

double mean_diameter(const FrameData& frame) {
  vtkPolyData* p = frame.particles;
  if (p == nullptr || p->GetNumberOfCells() == 0) return std::nan("");
  if (vtkDataArray* r = p->GetCellData()->GetArray("radius")) {
    double sum = 0;
    const vtkIdType n = r->GetNumberOfTuples();
    for (vtkIdType i = 0; i < n; ++i) sum += r->GetComponent(i, 0);
    if (n > 0 && sum > 0) return 2.0 * sum / static_cast<double>(n);
  }
  double sum = 0;
  for (vtkIdType c = 0; c < p->GetNumberOfCells(); ++c) {
    double b[6];
    p->GetCellBounds(c, b);
    sum += 0.5 * ((b[1] - b[0]) + (b[3] - b[2]));
  }
  return sum / static_cast<double>(p->GetNumberOfCells());
}

std::vector<std::array<double, 2>> particle_centers(const vtkPolyData& particles_in) {
  auto& particles = const_cast<vtkPolyData&>(particles_in);  // VTK's getters are not const
  const vtkIdType n = particles.GetNumberOfCells();
  std::vector<std::array<double, 2>> out(static_cast<std::size_t>(n));
  vtkDataArray* center = particles.GetCellData()->GetArray("center");
  if (center != nullptr && center->GetNumberOfComponents() >= 2 && center->GetNumberOfTuples() == n) {
    for (vtkIdType c = 0; c < n; ++c)
      out[static_cast<std::size_t>(c)] = {center->GetComponent(c, 0), center->GetComponent(c, 1)};
    return out;
  }
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < n; ++c) {
    particles.GetCellPoints(c, ids);
    double sx = 0, sy = 0;
    for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k) {
      double x[3];
      particles.GetPoint(ids->GetId(k), x);
      sx += x[0];
      sy += x[1];
    }
    const double m = std::max<vtkIdType>(ids->GetNumberOfIds(), 1);
    out[static_cast<std::size_t>(c)] = {sx / m, sy / m};
  }
  return out;
}

}  // namespace polygran::vis
