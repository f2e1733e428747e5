#include "fixtures.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>
#include <vtkXMLPolyDataWriter.h>

#include "image_compare.h"

namespace fs = std::filesystem;

namespace polygran::vis::test {

double polygon_area(double r, int n) { return 0.5 * n * r * r * std::sin(2 * kPi / n); }

static vtkSmartPointer<vtkIntArray> int_array(const char* name) {
  auto a = vtkSmartPointer<vtkIntArray>::New();
  a->SetName(name);
  return a;
}
static vtkSmartPointer<vtkDoubleArray> double_array(const char* name, int comps = 1) {
  auto a = vtkSmartPointer<vtkDoubleArray>::New();
  a->SetName(name);
  a->SetNumberOfComponents(comps);
  return a;
}

vtkSmartPointer<vtkPolyData> make_particles(const std::vector<Particle>& particles, bool with_region) {
  auto out = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> pts;
  vtkNew<vtkCellArray> polys;
  auto id = int_array("id"), layer = int_array("layer"), corners = int_array("corners"),
       contacts = int_array("contacts"), region = int_array("region");
  auto radius = double_array("radius"), velocity = double_array("velocity", 3),
       omega = double_array("angular_velocity"), ke = double_array("kinetic_energy"),
       center = double_array("center", 3);
  int k = 0;
  for (const Particle& p : particles) {
    std::vector<vtkIdType> ids;
    for (int c = 0; c < p.corners; ++c) {
      const double a = 2 * kPi * c / p.corners;
      ids.push_back(pts->InsertNextPoint(p.x + p.r * std::cos(a), p.y + p.r * std::sin(a), 0));
    }
    polys->InsertNextCell(static_cast<vtkIdType>(ids.size()), ids.data());
    id->InsertNextValue(k++);
    layer->InsertNextValue(p.layer);
    corners->InsertNextValue(p.corners);
    contacts->InsertNextValue(p.contacts);
    region->InsertNextValue(p.region);
    radius->InsertNextValue(p.r);
    velocity->InsertNextTuple3(p.vx, p.vy, 0);
    omega->InsertNextValue(0);
    ke->InsertNextValue(p.kinetic_energy);
    center->InsertNextTuple3(p.x, p.y, 0);
  }
  out->SetPoints(pts);
  out->SetPolys(polys);
  for (vtkDataArray* a : {static_cast<vtkDataArray*>(id), static_cast<vtkDataArray*>(layer),
                          static_cast<vtkDataArray*>(corners), static_cast<vtkDataArray*>(radius),
                          static_cast<vtkDataArray*>(velocity), static_cast<vtkDataArray*>(omega),
                          static_cast<vtkDataArray*>(contacts), static_cast<vtkDataArray*>(ke),
                          static_cast<vtkDataArray*>(center)})
    out->GetCellData()->AddArray(a);
  if (with_region) out->GetCellData()->AddArray(region);
  return out;
}

vtkSmartPointer<vtkPolyData> make_walls(const std::vector<Wall>& walls) {
  auto out = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> pts;
  vtkNew<vtkCellArray> polys;
  auto index = int_array("wall"), active = int_array("active");
  vtkNew<vtkStringArray> names;
  names->SetName("wall_names");
  int k = 0;
  for (const Wall& w : walls) {
    const vtkIdType ids[4] = {pts->InsertNextPoint(w.x0, w.y0, 0), pts->InsertNextPoint(w.x1, w.y0, 0),
                              pts->InsertNextPoint(w.x1, w.y1, 0), pts->InsertNextPoint(w.x0, w.y1, 0)};
    polys->InsertNextCell(4, ids);
    index->InsertNextValue(k++);
    active->InsertNextValue(w.active ? 1 : 0);
    names->InsertNextValue(w.name);
  }
  out->SetPoints(pts);
  out->SetPolys(polys);
  out->GetCellData()->AddArray(index);
  out->GetCellData()->AddArray(active);
  out->GetFieldData()->AddArray(names);
  return out;
}

vtkSmartPointer<vtkPolyData> make_wall_quads(const std::vector<std::array<double, 8>>& quads) {
  auto out = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> pts;
  vtkNew<vtkCellArray> polys;
  auto index = int_array("wall"), active = int_array("active");
  int k = 0;
  for (const auto& q : quads) {
    vtkIdType ids[4];
    for (int c = 0; c < 4; ++c) ids[c] = pts->InsertNextPoint(q[2 * c], q[2 * c + 1], 0);
    polys->InsertNextCell(4, ids);
    index->InsertNextValue(k++);
    active->InsertNextValue(1);
  }
  out->SetPoints(pts);
  out->SetPolys(polys);
  out->GetCellData()->AddArray(index);
  out->GetCellData()->AddArray(active);
  return out;
}

vtkSmartPointer<vtkPolyData> make_contacts(const std::vector<Contact>& contacts) {
  auto out = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> pts;
  vtkNew<vtkCellArray> lines;
  auto ai = int_array("i"), aj = int_array("j");
  auto fn = double_array("normal_force"), fc = double_array("cohesive_force"),
       len = double_array("contact_length");
  for (const Contact& c : contacts) {
    const vtkIdType ids[2] = {pts->InsertNextPoint(c.s1x, c.s1y, 0), pts->InsertNextPoint(c.s2x, c.s2y, 0)};
    lines->InsertNextCell(2, ids);
    ai->InsertNextValue(c.i);
    aj->InsertNextValue(c.j);
    fn->InsertNextValue(c.normal_force);
    fc->InsertNextValue(c.cohesive_force);
    len->InsertNextValue(std::hypot(c.s2x - c.s1x, c.s2y - c.s1y));
  }
  out->SetPoints(pts);
  out->SetLines(lines);
  for (vtkDataArray* a : {static_cast<vtkDataArray*>(ai), static_cast<vtkDataArray*>(aj),
                          static_cast<vtkDataArray*>(fn), static_cast<vtkDataArray*>(fc),
                          static_cast<vtkDataArray*>(len)})
    out->GetCellData()->AddArray(a);
  return out;
}

std::vector<Wall> crater_box(double w, double h, double outlet, double t, double collect_y) {
  const double half = 0.5 * w, gap = 0.5 * outlet;
  return {{-half - t, -t, -gap, 0, "floor_left"},
          {gap, -t, half + t, 0, "floor_right"},
          {-half - t, 0, -half, h, "wall_left"},
          {half, 0, half + t, h, "wall_right"},
          {-gap - t, -2 * t, gap + t, -t, "stopper", false},
          {-1.6 * half, collect_y - t, 1.6 * half, collect_y, "collector"}};
}

std::vector<Particle> heap(int base_count, int rows, int rows_per_layer, double r, double spacing) {
  std::vector<Particle> out;
  for (int row = 0; row < rows; ++row) {
    const int n = base_count - 2 * row;
    for (int i = 0; i < n; ++i) {
      Particle p;
      p.r = r;
      p.x = (i - 0.5 * (n - 1)) * spacing * r;
      p.y = (row + 0.5) * spacing * r;
      p.layer = row / rows_per_layer;
      out.push_back(p);
    }
  }
  return out;
}

static void write_vtp(vtkPolyData* data, const fs::path& file) {
  vtkNew<vtkXMLPolyDataWriter> w;
  w->SetInputData(data);
  w->SetFileName(file.string().c_str());
  w->SetDataModeToAppended();
  w->Write();
}

static void add_field(vtkPolyData* data, const char* name, double v) {
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->InsertNextValue(v);
  data->GetFieldData()->AddArray(a);
}

fs::path write_run(const fs::path& dir, const std::vector<FrameData>& frames) {
  fs::create_directories(dir / "frames");
  std::ostringstream pvd;
  pvd << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
      << "  <Collection>\n";
  int n = 0;
  for (const FrameData& f : frames) {
    char num[16];
    std::snprintf(num, sizeof num, "%06d", n);
    const char* names[3] = {"particles", "contacts", "walls"};
    vtkPolyData* parts[3] = {f.particles, f.contacts, f.walls};
    for (int p = 0; p < 3; ++p) {
      if (parts[p] == nullptr) continue;
      auto copy = vtkSmartPointer<vtkPolyData>::New();
      copy->ShallowCopy(parts[p]);
      vtkNew<vtkFieldData> fd;
      fd->DeepCopy(parts[p]->GetFieldData());
      copy->SetFieldData(fd);
      add_field(copy, "TimeValue", f.time);
      add_field(copy, "k_coh", f.k_coh);
      add_field(copy, "frame", n);
      const std::string file = std::string("frames/") + names[p] + "_" + num + ".vtp";
      write_vtp(copy, dir / file);
      pvd << "    <DataSet timestep=\"" << f.time << "\" group=\"\" part=\"" << p << "\" file=\"" << file
          << "\"/>\n";
    }
    ++n;
  }
  pvd << "  </Collection>\n</VTKFile>\n";
  std::ofstream(dir / "series.pvd") << pvd.str();
  return dir;
}

fs::path scratch_dir(const std::string& name) {
  const fs::path d = fs::path(output_dir()) / "scratch" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

}  // namespace polygran::vis::test
