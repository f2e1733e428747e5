#include "analysis/frame_reader.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkIdList.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkCommand.h>
#include <vtkNew.h>

#include <stdexcept>
#include <string>

#include "io/vtk_series.h"

namespace polygran {

namespace fs = std::filesystem;

namespace {

// Collects the errors a VTK reader reports (a truncated file parses as an
// empty data set and sets no error code: only its error events tell).
class ErrorCapture : public vtkCommand {
 public:
  static ErrorCapture* New() { return new ErrorCapture; }
  void Execute(vtkObject*, unsigned long, void* text) override {
    if (!messages.empty()) messages += "; ";
    messages += text != nullptr ? static_cast<const char*>(text) : "unknown error";
  }
  std::string messages;
};

}  // namespace

vtkSmartPointer<vtkPolyData> read_polydata_file(const fs::path& file) {
  if (!fs::exists(file)) throw std::runtime_error(file.string() + ": no such frame file");
  auto reader = vtkSmartPointer<vtkXMLPolyDataReader>::New();
  vtkNew<ErrorCapture> errors;
  reader->AddObserver(vtkCommand::ErrorEvent, errors);
  reader->SetFileName(file.string().c_str());
  reader->Update();
  vtkSmartPointer<vtkPolyData> data = reader->GetOutput();
  if (data == nullptr || reader->GetErrorCode() != 0 || !errors->messages.empty()) {
    std::string what = errors->messages;
    while (!what.empty() && (what.back() == '\n' || what.back() == ' ')) what.pop_back();
    throw std::runtime_error(file.string() + ": not a readable VTK XML PolyData file (truncated or corrupted" +
                             (what.empty() ? std::string() : ": " + what) + ")");
  }
  return data;
}

namespace {

vtkDataArray* cell_array(vtkPolyData* data, const char* name, int components, const fs::path& file) {
  vtkDataArray* a = data->GetCellData()->GetArray(name);
  if (a == nullptr || a->GetNumberOfComponents() != components ||
      a->GetNumberOfTuples() != data->GetNumberOfCells())
    throw std::runtime_error(file.string() + ": cell array '" + name + "' with " + std::to_string(components) +
                             " component(s) per cell is missing (docs/output-format.md)");
  return a;
}

}  // namespace

FrameSnapshot read_frame(const fs::path& run_dir, int frame) {
  FrameSnapshot s;
  const fs::path pfile = run_dir / VtkSeries::frame_file(0, frame);
  const fs::path cfile = run_dir / VtkSeries::frame_file(1, frame);
  vtkSmartPointer<vtkPolyData> p = read_polydata_file(pfile);
  if (vtkDataArray* t = p->GetFieldData()->GetArray("TimeValue")) s.time = t->GetTuple1(0);
  vtkDataArray* id = cell_array(p, "id", 1, pfile);
  vtkDataArray* center = cell_array(p, "center", 3, pfile);
  vtkDataArray* radius = cell_array(p, "radius", 1, pfile);
  vtkDataArray* velocity = cell_array(p, "velocity", 3, pfile);
  const vtkIdType n = p->GetNumberOfCells();
  // Cells are in particle order with id == index; map ids to be safe.
  std::vector<int> index_of_id;
  auto ids = vtkSmartPointer<vtkIdList>::New();
  for (vtkIdType c = 0; c < n; ++c) {
    const int pid = static_cast<int>(id->GetTuple1(c));
    if (pid < 0) throw std::runtime_error(pfile.string() + ": negative particle id");
    if (pid >= static_cast<int>(index_of_id.size())) index_of_id.resize(pid + 1, -1);
    index_of_id[pid] = static_cast<int>(c);
    p->GetCellPoints(c, ids);
    s.corner_begin.push_back(static_cast<int>(s.corners.size()));
    s.corner_count.push_back(static_cast<int>(ids->GetNumberOfIds()));
    for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k) {
      double x[3];
      p->GetPoint(ids->GetId(k), x);
      s.corners.emplace_back(x[0], x[1]);
    }
    const double* cc = center->GetTuple3(c);
    s.position.emplace_back(cc[0], cc[1]);
    const double* v = velocity->GetTuple3(c);
    s.velocity.emplace_back(v[0], v[1]);
    s.radius.push_back(radius->GetTuple1(c));
  }
  vtkSmartPointer<vtkPolyData> q = read_polydata_file(cfile);
  vtkDataArray* ci = cell_array(q, "i", 1, cfile);
  vtkDataArray* cj = cell_array(q, "j", 1, cfile);
  vtkDataArray* length = cell_array(q, "contact_length", 1, cfile);
  vtkDataArray* area = cell_array(q, "overlap_area", 1, cfile);
  auto index = [&](double pid) {
    const int k = static_cast<int>(pid);
    if (k < 0 || k >= static_cast<int>(index_of_id.size()) || index_of_id[k] < 0)
      throw std::runtime_error(cfile.string() + ": contact names particle id " + std::to_string(k) +
                               ", which is not in " + pfile.string());
    return index_of_id[k];
  };
  for (vtkIdType c = 0; c < q->GetNumberOfCells(); ++c) {
    analysis::ContactSample sample;
    sample.i = index(ci->GetTuple1(c));
    const int j = static_cast<int>(cj->GetTuple1(c));
    sample.j = j < 0 ? j : index(j);
    sample.contact_length = length->GetTuple1(c);
    sample.overlap_area = area->GetTuple1(c);
    s.contacts.push_back(sample);
  }
  return s;
}

}  // namespace polygran
