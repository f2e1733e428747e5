#include "vis/scenes.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <unordered_map>
#include <utility>
#include <vector>

#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkIdList.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkStringArray.h>
#include <vtkTriangleFilter.h>

#include "vis/figure_builder.h"
#include "vis/plots.h"

namespace fs = std::filesystem;

namespace polygran::vis {
namespace {

using detail::SceneFigure;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

vtkDataArray* cell_array(vtkPolyData* data, const char* name) {
  return data ? data->GetCellData()->GetArray(name) : nullptr;
}

int cell_int(vtkDataArray* a, vtkIdType c, int fallback) {
  return a && c < a->GetNumberOfTuples() ? static_cast<int>(std::lround(a->GetComponent(c, 0)))
                                         : fallback;
}

bool has_cells(vtkPolyData* p) { return p != nullptr && p->GetNumberOfCells() > 0; }

// Which walls to draw as solid: active != 0 (all if the array is absent).
std::vector<bool> active_walls(vtkPolyData* walls) {
  std::vector<bool> out(walls ? static_cast<std::size_t>(walls->GetNumberOfCells()) : 0, true);
  if (vtkDataArray* a = cell_array(walls, "active"))
    for (std::size_t c = 0; c < out.size(); ++c) out[c] = cell_int(a, static_cast<vtkIdType>(c), 1) != 0;
  return out;
}

vtkSmartPointer<vtkPolyData> subset_cells(vtkPolyData* data, const std::vector<bool>& keep) {
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->SetPoints(data->GetPoints());
  vtkNew<vtkCellArray> polys;
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < data->GetNumberOfCells(); ++c) {
    if (!keep[static_cast<std::size_t>(c)]) continue;
    data->GetCellPoints(c, ids);
    polys->InsertNextCell(ids);
  }
  out->SetPolys(polys);
  return out;
}

void grow(Rect& r, bool& any, const double b[6]) {
  if (!(b[1] >= b[0])) return;
  if (!any) {
    r = {b[0], b[1], b[2], b[3]};
    any = true;
    return;
  }
  r.xmin = std::min(r.xmin, b[0]);
  r.xmax = std::max(r.xmax, b[1]);
  r.ymin = std::min(r.ymin, b[2]);
  r.ymax = std::max(r.ymax, b[3]);
}

// Whether the frame has particles, hence a diameter d for the scale bar.
bool has_diameter(const FrameData& frame) {
  const double d = mean_diameter(frame);
  return std::isfinite(d) && d > 0;
}

// The particle diameter the outlines are drawn to scale with; without
// particles (walls alone) a hundredth of the view, which only sizes lines:
// the scale bar is then left out, as there is no d to show.
double diameter_for(const FrameData& frame, const Rect& view) {
  return has_diameter(frame) ? mean_diameter(frame) : 0.01 * std::max(view.width(), view.height());
}

Rect resolve_view(const FrameData& frame, const FigureOptions& o) {
  if (o.view && !o.view->empty()) return *o.view;
  return default_view(frame, o.padding_d);
}

std::vector<Rgb> layer_cycle(const FigureOptions& o) {
  return o.layer_colors.empty() ? palette::layer_shades() : o.layer_colors;
}

std::vector<Rgb> colors_by_layer(vtkPolyData* particles, const FigureOptions& o) {
  const std::vector<Rgb> cycle = layer_cycle(o);
  const vtkIdType n = particles ? particles->GetNumberOfCells() : 0;
  std::vector<Rgb> out(static_cast<std::size_t>(n), cycle.front());
  vtkDataArray* layer = cell_array(particles, "layer");
  const int m = static_cast<int>(cycle.size());
  for (vtkIdType c = 0; c < n && layer; ++c) {
    const int l = cell_int(layer, c, 0);
    out[static_cast<std::size_t>(c)] = cycle[static_cast<std::size_t>(((l % m) + m) % m)];
  }
  return out;
}

void add_walls(SceneFigure& fig, int scene, const FrameData& frame, const FigureOptions& o) {
  vtkPolyData* walls = frame.walls;
  if (!has_cells(walls)) return;
  const std::vector<bool> active = active_walls(walls);
  // Walls may be concave: triangulate (ear cutting) before drawing.
  vtkNew<vtkTriangleFilter> tri;
  tri->SetInputData(subset_cells(walls, active));
  tri->Update();
  fig.scene(scene)->AddActor(detail::make_flat_actor(tri->GetOutput(), nullptr, palette::wall));
  if (o.draw_inactive_walls) {
    std::vector<bool> inactive(active.size());
    for (std::size_t i = 0; i < active.size(); ++i) inactive[i] = !active[i];
    vtkSmartPointer<vtkPolyData> gone = subset_cells(walls, inactive);
    if (gone->GetNumberOfCells() > 0) {
      vtkSmartPointer<vtkActor> a = detail::make_flat_actor(gone, nullptr, palette::wall);
      a->GetProperty()->SetRepresentationToWireframe();
      a->GetProperty()->SetLineWidth(static_cast<float>(std::max(1.0, fig.font() / 16.0)));
      a->SetPosition(0, 0, 0.005);
      fig.scene(scene)->AddActor(a);
    }
  }
}

void add_particles(SceneFigure& fig, int scene, vtkPolyData* particles,
                   const std::vector<Rgb>& colors, const FigureOptions& o, double d,
                   const Rgb& edge_color) {
  if (!has_cells(particles)) return;
  vtkSmartPointer<vtkActor> a = detail::make_flat_actor(particles, &colors, palette::light_grey);
  const double d_px = d * fig.view(scene).pixels_per_metre;
  const bool edges = o.edges == Edges::On || (o.edges == Edges::Auto && d_px >= 12);
  if (edges) {
    vtkProperty* p = a->GetProperty();
    p->EdgeVisibilityOn();
    p->SetEdgeColor(edge_color.r, edge_color.g, edge_color.b);
    p->SetLineWidth(static_cast<float>(std::clamp(d_px / 40.0, 1.0, 3.0)));
  }
  fig.scene(scene)->AddActor(a);
}

std::string caption_for(const FrameData& frame, const FigureOptions& o, const std::string& what) {
  if (!o.caption) return {};
  std::string extra = what;
  if (!o.caption_text.empty()) extra += (extra.empty() ? "" : "  |  ") + o.caption_text;
  return detail::frame_caption(o.series.empty() ? frame.series : o.series, frame.k_coh, frame.time,
                               frame.frame, extra);
}

SceneFigure::Layout single_layout(const Rect& view, const FigureOptions& o, bool colorbar,
                                  const std::string& caption) {
  SceneFigure::Layout l;
  l.worlds = {view};
  l.colorbar = colorbar;
  l.scale_bar = o.scale_bar;
  l.caption = caption;
  return l;
}

std::vector<std::string> wall_names(vtkPolyData* walls) {
  std::vector<std::string> names;
  if (walls == nullptr) return names;
  vtkAbstractArray* a = walls->GetFieldData()->GetAbstractArray("wall_names");
  if (auto* s = vtkStringArray::SafeDownCast(a))
    for (vtkIdType i = 0; i < s->GetNumberOfValues(); ++i) names.push_back(s->GetValue(i));
  return names;
}

struct FieldInfo {
  std::string title;
  bool integral = false;
};

FieldInfo describe_field(vtkPolyData* particles, const std::string& array) {
  static const std::map<std::string, std::string> titles = {
      {"speed", "speed (m/s)"},
      {"velocity", "|velocity| (m/s)"},
      {"contacts", "number of contacts"},
      {"kinetic_energy", "kinetic energy (J)"},
      {"angular_velocity", "angular velocity (rad/s)"},
      {"radius", "radius (m)"},
      {"layer", "filling layer"},
      {"corners", "corners"},
      {"region", "region"},
      {"id", "particle id"}};
  FieldInfo f;
  auto it = titles.find(array);
  f.title = it != titles.end() ? it->second : array;
  if (vtkDataArray* a = cell_array(particles, array.c_str()))
    f.integral = a->GetNumberOfComponents() == 1 && a->GetDataTypeSize() <= 8 &&
                 (a->GetDataType() == VTK_INT || a->GetDataType() == VTK_SHORT ||
                  a->GetDataType() == VTK_CHAR || a->GetDataType() == VTK_SIGNED_CHAR ||
                  a->GetDataType() == VTK_UNSIGNED_CHAR || a->GetDataType() == VTK_UNSIGNED_INT ||
                  a->GetDataType() == VTK_LONG || a->GetDataType() == VTK_LONG_LONG ||
                  a->GetDataType() == VTK_ID_TYPE);
  return f;
}

}  // namespace

// ------------------------------------------------------------------ views

Rect default_view(const FrameData& frame, double padding_d) {
  Rect r;
  bool any = false;
  if (has_cells(frame.walls)) {
    const std::vector<bool> active = active_walls(frame.walls);
    for (vtkIdType c = 0; c < frame.walls->GetNumberOfCells(); ++c) {
      if (!active[static_cast<std::size_t>(c)]) continue;
      double b[6];
      frame.walls->GetCellBounds(c, b);
      grow(r, any, b);
    }
  }
  if (has_cells(frame.particles)) {
    double b[6];
    frame.particles->GetBounds(b);
    grow(r, any, b);
  }
  if (!any) return {0, 1, 0, 1};
  const double d = mean_diameter(frame);
  const double pad = std::isfinite(d) && d > 0 ? padding_d * d : 0.02 * std::max(r.width(), r.height());
  r.xmin -= pad;
  r.xmax += pad;
  r.ymin -= pad;
  r.ymax += pad;
  if (r.width() <= 0) r.xmax = r.xmin + 1e-3;
  if (r.height() <= 0) r.ymax = r.ymin + 1e-3;
  return r;
}

std::optional<Rect> find_outlet(const FrameData& frame) {
  vtkPolyData* walls = frame.walls;
  if (!has_cells(walls)) return std::nullopt;
  const std::vector<bool> active = active_walls(walls);
  const std::vector<std::string> names = wall_names(walls);
  vtkDataArray* index = cell_array(walls, "wall");
  struct Box {
    Rect r;
    double y_right = 0;  // height of the rightmost corner (the highest, if several)
    double y_left = 0;   // height of the leftmost corner
  };
  std::vector<Box> boxes;
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < walls->GetNumberOfCells(); ++c) {
    if (!active[static_cast<std::size_t>(c)]) continue;
    const int w = cell_int(index, c, static_cast<int>(c));
    if (w >= 0 && w < static_cast<int>(names.size())) {
      std::string n = names[static_cast<std::size_t>(w)];
      std::transform(n.begin(), n.end(), n.begin(), ::tolower);
      if (n.find("stopper") != std::string::npos) continue;
    }
    double b[6];
    walls->GetCellBounds(c, b);
    Box box{{b[0], b[1], b[2], b[3]}, -1e300, -1e300};
    const double tol = 1e-6 * std::max(b[1] - b[0], b[3] - b[2]);
    walls->GetCellPoints(c, ids);
    for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k) {
      double x[3];
      walls->GetPoint(ids->GetId(k), x);
      if (x[0] >= b[1] - tol) box.y_right = std::max(box.y_right, x[1]);
      if (x[0] <= b[0] + tol) box.y_left = std::max(box.y_left, x[1]);
    }
    boxes.push_back(box);
  }
  // Two walls side by side (overlapping in height) with nothing between
  // them; for slanted hopper walls, the gap is between their inner ends.
  std::optional<Rect> best;
  for (const Box& a : boxes) {
    for (const Box& b : boxes) {
      const double gap = b.r.xmin - a.r.xmax;
      const double y0 = std::max(a.r.ymin, b.r.ymin), y1 = std::min(a.r.ymax, b.r.ymax);
      const double scale = std::max({a.r.width(), b.r.width(), a.r.height(), b.r.height()});
      if (!(gap > 1e-9 * scale) || !(y1 > y0)) continue;
      bool blocked = false;
      for (const Box& c : boxes)
        if (c.r.xmin < b.r.xmin && c.r.xmax > a.r.xmax && c.r.ymin < y1 && c.r.ymax > y0) blocked = true;
      if (blocked) continue;
      const double level = std::max(a.y_right, b.y_left);
      if (!best || gap < best->width()) best = Rect{a.r.xmax, b.r.xmin, level, level};
    }
  }
  return best;
}

std::optional<Rect> outlet_window(const FrameData& frame, double margin_d) {
  const std::optional<Rect> gap = find_outlet(frame);
  if (!gap) return std::nullopt;
  double d = mean_diameter(frame);
  if (!(d > 0)) d = gap->width() / 10;
  const double w = std::max(2.5 * gap->width(), gap->width() + 2 * margin_d * d);
  const double cx = 0.5 * (gap->xmin + gap->xmax);
  return Rect{cx - 0.5 * w, cx + 0.5 * w, gap->ymax - 0.25 * w, gap->ymax + 0.6 * w};
}

// ---------------------------------------------------------------- figures

std::vector<double> particle_values(const FrameData& frame, const std::string& array) {
  std::vector<double> out;
  vtkPolyData* p = frame.particles;
  if (p == nullptr) return out;
  vtkDataArray* a = cell_array(p, array.c_str());
  if (a == nullptr && array == "speed") a = cell_array(p, "velocity");
  if (a == nullptr) return out;
  if (a->GetNumberOfTuples() != p->GetNumberOfCells())
    throw std::invalid_argument("particle array '" + std::string(a->GetName() ? a->GetName() : array) + "' has " +
                                std::to_string(a->GetNumberOfTuples()) + " values for " +
                                std::to_string(p->GetNumberOfCells()) + " particles; expected one per particle");
  const vtkIdType n = p->GetNumberOfCells();
  out.resize(static_cast<std::size_t>(n), kNaN);
  const int comps = a->GetNumberOfComponents();
  for (vtkIdType c = 0; c < n; ++c) {
    if (comps == 1) {
      out[static_cast<std::size_t>(c)] = a->GetComponent(c, 0);
    } else {
      double s = 0;
      for (int k = 0; k < comps; ++k) s += a->GetComponent(c, k) * a->GetComponent(c, k);
      out[static_cast<std::size_t>(c)] = std::sqrt(s);
    }
  }
  return out;
}

Figure render_layers(const FrameData& frame, const FigureOptions& o) {
  const Rect view = resolve_view(frame, o);
  const double d = diameter_for(frame, view);
  SceneFigure fig(o, single_layout(view, o, false, caption_for(frame, o, "shaded by filling layer")));
  add_walls(fig, 0, frame, o);
  add_particles(fig, 0, frame.particles, colors_by_layer(frame.particles, o), o, d, palette::text);
  if (o.scale_bar && has_diameter(frame)) fig.add_scale_bar(d);
  return fig.finish();
}

Figure render_field(const FrameData& frame, const std::string& array, const FigureOptions& o) {
  if (o.log_scale && o.log_decades < 1)
    throw std::invalid_argument("render_field: FigureOptions::log_decades = " + std::to_string(o.log_decades) +
                                "; expected at least 1 decade");
  const std::vector<double> values = particle_values(frame, array);
  if (values.empty() && has_cells(frame.particles)) {
    std::string names;
    vtkCellData* cd = frame.particles->GetCellData();
    for (int i = 0; i < cd->GetNumberOfArrays(); ++i)
      names += std::string(i ? ", " : "") + (cd->GetArrayName(i) ? cd->GetArrayName(i) : "?");
    throw std::invalid_argument("render_field: particles have no cell array '" + array +
                                "' (have: " + names + ")");
  }
  const FieldInfo info = describe_field(frame.particles, array);
  double lo = 1e300, hi = -1e300, min_positive = 1e300;
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
    if (v > 0) min_positive = std::min(min_positive, v);
  }
  if (lo > hi) lo = 0, hi = 1;
  // Values equal up to rounding (two particles of one speed) are one colour,
  // mid-scale, not the two ends of a colour bar spanning their last digits.
  if (!o.range && hi > lo && hi - lo <= 1e-9 * std::max(std::fabs(lo), std::fabs(hi))) {
    const double mid = 0.5 * (lo + hi), half = 0.1 * std::fabs(mid);
    lo = o.log_scale ? mid / 1.25 : mid - half;
    hi = o.log_scale ? mid * 1.25 : mid + half;
  }
  if (o.range) lo = o.range->first, hi = o.range->second;
  const bool log_scale = o.log_scale;
  // On a log scale with nothing positive (every grain at rest: kinetic energy
  // 0) the bar spans log_decades below 1 (of the array's unit), every value
  // at its open low end.
  const bool none_positive = log_scale && !o.range && !(min_positive < 1e300);
  if (none_positive) hi = 1.0;
  if (log_scale && !(lo > 0)) lo = min_positive < 1e300 ? min_positive : hi * 1e-6;
  if (log_scale && !(hi > lo)) hi = lo * 10;
  // Values below a cut lo are drawn in its colour (on a log scale lo > 0
  // and hi > lo here).
  const bool cut = log_scale && !o.range;
  const double log_floor = cut ? std::pow(10.0, std::ceil(std::log10(hi) - 1e-9) - o.log_decades) : 0.0;
  const bool open_below = cut && (lo < log_floor || none_positive);
  if (open_below) lo = log_floor;
  // Contact numbers on one scale from 0 to at least 6 (the triangular
  // lattice's), so that the colours of two frames or two runs compare and a
  // frame without contacts is the low end, not the top, of the bar.
  if (array == "contacts" && !o.range && !log_scale && info.integral && lo >= 0) {
    lo = 0;
    hi = std::max(hi, 6.0);
  }
  const bool discrete = info.integral && !log_scale && hi - lo <= 24;
  vtkSmartPointer<vtkLookupTable> lut;
  if (discrete) {
    lo = std::floor(lo);
    hi = std::max(std::ceil(hi), lo);
    const int classes = static_cast<int>(hi - lo) + 1;
    lut = palette::viridis_table(lo - 0.5, hi + 0.5, classes);
  } else {
    if (!(hi > lo)) hi = lo + (lo == 0 ? 1 : std::fabs(lo) * 0.1);
    lut = palette::viridis_table(lo, hi, 256, log_scale);
  }
  std::vector<Rgb> colors;
  colors.reserve(values.size());
  for (double v : values) {
    if (!std::isfinite(v) || (log_scale && v <= 0)) {
      colors.push_back(log_scale && v <= 0 ? palette::viridis(0) : palette::light_grey);
      continue;
    }
    double rgb[3];
    lut->GetColor(v, rgb);
    colors.push_back({rgb[0], rgb[1], rgb[2]});
  }

  const Rect view = resolve_view(frame, o);
  const double d = diameter_for(frame, view);
  SceneFigure fig(o, single_layout(view, o, o.colorbar, caption_for(frame, o, "coloured by " + info.title)));
  add_walls(fig, 0, frame, o);
  add_particles(fig, 0, frame.particles, colors, o, d, palette::text);
  if (o.colorbar)
    fig.add_colorbar(lut, lo, hi, log_scale, discrete,
                     o.colorbar_title.empty() ? info.title : o.colorbar_title, open_below);
  if (o.scale_bar && has_diameter(frame)) fig.add_scale_bar(d);
  return fig.finish();
}

Figure render_force_chains(const FrameData& frame, const FigureOptions& o) {
  const Rect view = resolve_view(frame, o);
  const double d = diameter_for(frame, view);

  // Segments and net normal forces. Under cohesion the normal force of a
  // contact is its repulsion minus the cohesive pull k_coh l, and it can pull
  // (an overhang, an arch over the outlet): a figure of the repulsion alone
  // would show every contact of a cohesive heap pressed.
  struct Chain {
    double ax, ay, bx, by;
    double force;  // net normal force (N): > 0 compression, < 0 tension
  };
  std::vector<Chain> chains;
  vtkPolyData* contacts = frame.contacts;
  if (has_cells(contacts)) {
    std::unordered_map<int, vtkIdType> cell_of_id;
    std::vector<std::array<double, 2>> centers;
    if (has_cells(frame.particles)) {
      centers = particle_centers(*frame.particles);
      vtkDataArray* ids = cell_array(frame.particles, "id");
      for (vtkIdType c = 0; c < frame.particles->GetNumberOfCells(); ++c)
        cell_of_id[cell_int(ids, c, static_cast<int>(c))] = c;
    }
    vtkDataArray* ai = cell_array(contacts, "i");
    vtkDataArray* aj = cell_array(contacts, "j");
    // The widths are the forces: without them a figure of equal lines would
    // pass for one of equal forces, without the cohesive part one of
    // compression only.
    vtkDataArray* fn = cell_array(contacts, "normal_force");
    vtkDataArray* fc = cell_array(contacts, "cohesive_force");
    for (const auto& [name, array] : {std::pair{"normal_force", fn}, std::pair{"cohesive_force", fc}})
      if (array == nullptr)
        throw std::invalid_argument("render_force_chains: the contacts of frame " + std::to_string(frame.frame) +
                                    " have no cell array '" + name + "'; expected the contacts of "
                                    "docs/output-format.md");
    vtkNew<vtkIdList> pts;
    for (vtkIdType c = 0; c < contacts->GetNumberOfCells(); ++c) {
      const double f = fn->GetComponent(c, 0) - fc->GetComponent(c, 0);
      if (f == 0 || !std::isfinite(f)) continue;
      contacts->GetCellPoints(c, pts);
      if (pts->GetNumberOfIds() < 1) continue;
      double s1[3], s2[3];
      contacts->GetPoint(pts->GetId(0), s1);
      contacts->GetPoint(pts->GetId(pts->GetNumberOfIds() - 1), s2);
      const double mx = 0.5 * (s1[0] + s2[0]), my = 0.5 * (s1[1] + s2[1]);
      const int i = cell_int(ai, c, -1), j = cell_int(aj, c, -1);
      auto ci = cell_of_id.find(i);
      if (ai == nullptr || ci == cell_of_id.end()) {
        chains.push_back({s1[0], s1[1], s2[0], s2[1], f});  // no ids: the contact line itself
        continue;
      }
      const auto& a = centers[static_cast<std::size_t>(ci->second)];
      auto cj = j >= 0 ? cell_of_id.find(j) : cell_of_id.end();
      if (cj != cell_of_id.end()) {
        const auto& b = centers[static_cast<std::size_t>(cj->second)];
        chains.push_back({a[0], a[1], b[0], b[1], f});
      } else {
        chains.push_back({a[0], a[1], mx, my, f});  // wall contact: to the contact point
      }
    }
  }
  double f_max = 0;
  bool tension = false;
  for (const Chain& c : chains) {
    f_max = std::max(f_max, std::abs(c.force));
    tension = tension || c.force < 0;
  }
  const double f_ref = o.force_reference > 0 ? o.force_reference : f_max;

  // Every contact drawn at least this wide, so that the weak ones (a
  // cohesive pull is the small difference of two forces) are seen at print
  // size; the caption says so.
  constexpr double kMinChainPixels = 1.5;
  // Without a force there is no scale to state (a filling's first frame).
  const std::string what =
      f_ref > 0 ? std::string("force chains: line width ") + (detail::unicode_text() ? "∝" : "~") +
                      " net normal force (" + detail::format_number(o.max_chain_width_d, 2) + " d = " +
                      detail::format_number(f_ref, 3) + " N, at least " +
                      detail::format_number(kMinChainPixels, 2) + " px)" +
                      (tension ? "  |  compression dark, tension vermillion" : "")
                : std::string("force chains: no contact carries a net normal force");
  SceneFigure fig(o, single_layout(view, o, false, caption_for(frame, o, what)));
  const double w_min = kMinChainPixels / fig.view(0).pixels_per_metre;  // m
  add_walls(fig, 0, frame, o);
  if (has_cells(frame.particles)) {
    std::vector<Rgb> grey(static_cast<std::size_t>(frame.particles->GetNumberOfCells()),
                          palette::light_grey);
    add_particles(fig, 0, frame.particles, grey, o, d, Rgb::hex("#B0B0B0"));
  }
  if (!chains.empty() && f_ref > 0) {
    // One ribbon set per sign, each one flat colour.
    const double w_max = o.max_chain_width_d * d;
    for (const bool pulled : {false, true}) {
      vtkNew<vtkPolyData> ribbons;
      vtkNew<vtkPoints> points;
      vtkNew<vtkCellArray> polys;
      for (const Chain& c : chains) {
        if ((c.force < 0) != pulled) continue;
        const double dx = c.bx - c.ax, dy = c.by - c.ay;
        const double len = std::hypot(dx, dy);
        if (!(len > 0)) continue;
        const double half = 0.5 * std::max(w_max * std::min(std::abs(c.force) / f_ref, 4.0), w_min);
        const double nx = -dy / len * half, ny = dx / len * half;
        const vtkIdType ids[4] = {points->InsertNextPoint(c.ax + nx, c.ay + ny, 0.01),
                                  points->InsertNextPoint(c.ax - nx, c.ay - ny, 0.01),
                                  points->InsertNextPoint(c.bx - nx, c.by - ny, 0.01),
                                  points->InsertNextPoint(c.bx + nx, c.by + ny, 0.01)};
        polys->InsertNextCell(4, ids);
      }
      if (polys->GetNumberOfCells() == 0) continue;
      ribbons->SetPoints(points);
      ribbons->SetPolys(polys);
      fig.scene(0)->AddActor(
          detail::make_flat_actor(ribbons, nullptr, pulled ? palette::vermillion : palette::text));
    }
  }
  if (o.scale_bar && has_diameter(frame)) fig.add_scale_bar(d);
  return fig.finish();
}

Figure render_clogging(const FrameData& clogged, const FrameData& released, const FigureOptions& o) {
  Rect view;
  if (o.view && !o.view->empty())
    view = *o.view;
  else if (auto w = outlet_window(clogged))
    view = *w;
  else
    view = default_view(clogged, o.padding_d);
  const double d = diameter_for(clogged, view);
  SceneFigure::Layout layout;
  layout.worlds = {view, view};
  layout.titles = true;
  layout.scale_bar = o.scale_bar;
  if (o.caption) {
    std::string extra = "outlet: left clogged, right after k_coh was set to 0";
    if (!o.caption_text.empty()) extra += "  |  " + o.caption_text;
    layout.caption = detail::frame_caption(o.series.empty() ? clogged.series : o.series, kNaN, kNaN, -1, extra);
  }
  SceneFigure fig(o, layout);
  const FrameData* frames[2] = {&clogged, &released};
  const char* what[2] = {"clogged", "cohesion switched off"};
  std::vector<std::string> titles;
  for (int s = 0; s < 2; ++s) {
    const FrameData& f = *frames[s];
    add_walls(fig, s, f, o);
    add_particles(fig, s, f.particles, colors_by_layer(f.particles, o), o, d, palette::text);
    std::string title = what[s];
    if (std::isfinite(f.k_coh)) title += ": k_coh = " + detail::format_number(f.k_coh) + " N/m";
    if (std::isfinite(f.time)) title += ", t = " + detail::format_time(f.time);
    titles.push_back(title);
  }
  fig.add_titles(titles);
  if (o.scale_bar && has_diameter(clogged)) fig.add_scale_bar(d);
  return fig.finish();
}

Figure render_crater(const FrameData& frame, const CraterOverlay& overlay, const FigureOptions& o) {
  const Rect view = resolve_view(frame, o);
  const double d = diameter_for(frame, view);
  vtkPolyData* particles = frame.particles;
  vtkDataArray* region = cell_array(particles, "region");
  // The caption names the histograms drawn: those with a bar (a region
  // without grains, C before any has fallen, has only NaN tops).
  std::string hist_names;
  bool any_drawn = false;
  for (const OutlineHistogram& h : overlay.histograms) {
    if (std::none_of(h.tops.begin(), h.tops.end(), [](double t) { return std::isfinite(t); })) continue;
    any_drawn = true;
    if (!h.label.empty()) hist_names += (hist_names.empty() ? "" : ", ") + h.label;
  }
  std::string what = region ? "regions A, B, C" : "shaded by filling layer";
  if (any_drawn) what += "; outline histogram" + (hist_names.empty() ? std::string() : " of " + hist_names);
  // The lines of Eq. 0.2: triangles of the heaps' areas, not fits.
  if (!overlay.slopes.empty()) what += overlay.slopes.size() == 1 ? "; equal-area slope" : "; equal-area slopes";
  SceneFigure fig(o, single_layout(view, o, false, caption_for(frame, o, what)));
  add_walls(fig, 0, frame, o);

  std::vector<Rgb> colors;
  if (region != nullptr) {
    for (vtkIdType c = 0; c < particles->GetNumberOfCells(); ++c)
      colors.push_back(palette::region(cell_int(region, c, 0)));
  } else {
    colors = colors_by_layer(particles, o);
  }
  add_particles(fig, 0, particles, colors, o, d, palette::text);

  // Outline histograms: the step outline along the bar tops, from the base
  // up and back down to it, drawn over the particles (the bars' inner edges
  // would cut every grain; the paper's Fig. 1 shows the outline). A bin
  // without a value breaks the outline.
  const double line_px = std::max(1.5, fig.font() / 14.0);
  for (const OutlineHistogram& h : overlay.histograms) {
    if (h.edges.size() != h.tops.size() + 1 || h.tops.empty()) continue;
    vtkNew<vtkPolyData> bars;
    vtkNew<vtkPoints> points;
    vtkNew<vtkCellArray> lines;
    std::vector<vtkIdType> run;  // the outline of one stretch of finite bins
    auto close_run = [&](double x_end) {
      if (run.empty()) return;
      run.push_back(points->InsertNextPoint(x_end, h.base, 0.02));
      lines->InsertNextCell(static_cast<vtkIdType>(run.size()), run.data());
      run.clear();
    };
    for (std::size_t k = 0; k < h.tops.size(); ++k) {
      const double x0 = h.edges[k], x1 = h.edges[k + 1], top = h.tops[k];
      if (!std::isfinite(top)) {
        close_run(x0);
        continue;
      }
      if (run.empty()) run.push_back(points->InsertNextPoint(x0, h.base, 0.02));
      run.push_back(points->InsertNextPoint(x0, top, 0.02));
      run.push_back(points->InsertNextPoint(x1, top, 0.02));
    }
    close_run(h.edges.back());
    bars->SetPoints(points);
    bars->SetLines(lines);
    vtkSmartPointer<vtkActor> a = detail::make_flat_actor(bars, nullptr, palette::black);
    a->GetProperty()->SetLineWidth(static_cast<float>(line_px));
    fig.scene(0)->AddActor(a);
  }
  if (!overlay.slopes.empty()) {
    vtkNew<vtkPolyData> lines_pd;
    vtkNew<vtkPoints> points;
    vtkNew<vtkCellArray> lines;
    for (const OverlayLine& l : overlay.slopes) {
      const vtkIdType ids[2] = {points->InsertNextPoint(l.x0, l.y0, 0.03),
                                points->InsertNextPoint(l.x1, l.y1, 0.03)};
      lines->InsertNextCell(2, ids);
    }
    lines_pd->SetPoints(points);
    lines_pd->SetLines(lines);
    vtkSmartPointer<vtkActor> a = detail::make_flat_actor(lines_pd, nullptr, palette::vermillion);
    a->GetProperty()->SetLineWidth(static_cast<float>(1.5 * line_px));
    fig.scene(0)->AddActor(a);
  }

  // Region letters.
  std::vector<OverlayLabel> labels = overlay.labels;
  if (labels.empty() && overlay.auto_labels && region != nullptr) {
    const std::vector<std::array<double, 2>> centers = particle_centers(*particles);
    // Grains touching nothing are in flight, not in a heap (as the analysis'
    // outlines have it): they place no letter.
    vtkDataArray* contacts = particles->GetCellData()->GetArray("contacts");
    for (int r = 1; r <= 3; ++r) {
      double sx = 0, top = -1e300;
      int n = 0;
      for (vtkIdType c = 0; c < particles->GetNumberOfCells(); ++c) {
        if (cell_int(region, c, 0) != r) continue;
        if (contacts != nullptr && cell_int(contacts, c, 0) == 0) continue;
        sx += centers[static_cast<std::size_t>(c)][0];
        top = std::max(top, centers[static_cast<std::size_t>(c)][1]);
        ++n;
      }
      if (n == 0) continue;
      // Above the region's highest particle by about one letter, and clear
      // of the slope lines across it (a steep slope rises above the heap it
      // measures, and ran through its letter).
      const double em = fig.font() / fig.view(0).pixels_per_metre;  // m, the font size
      const double x = sx / n, letter = 1.5 * em;                  // m, its height
      double y = top + 0.5 * d + em;
      for (const OverlayLine& l : overlay.slopes) {
        const double a = std::max(std::min(l.x0, l.x1), x - 0.5 * letter);
        const double b = std::min(std::max(l.x0, l.x1), x + 0.5 * letter);
        if (a > b) continue;
        auto line_y = [&l](double at) {
          return l.x1 == l.x0 ? std::max(l.y0, l.y1) : l.y0 + (l.y1 - l.y0) * (at - l.x0) / (l.x1 - l.x0);
        };
        y = std::max(y, std::max(line_y(a), line_y(b)) + 0.8 * letter);
      }
      labels.push_back({std::string(1, static_cast<char>('A' + r - 1)), x, y});
    }
  }
  const SceneView& v = fig.view(0);
  for (const OverlayLabel& l : labels) {
    auto p = v.to_pixel(l.x, l.y);
    p[0] = std::clamp(p[0], v.x0 + 0.8 * fig.font(), v.x0 + v.width - 0.8 * fig.font());
    p[1] = std::clamp(p[1], v.y0 + 0.8 * fig.font(), v.y0 + v.height - 0.8 * fig.font());
    fig.add_text(l.text, p[0], p[1], static_cast<int>(1.5 * fig.font()), palette::black, 1, 1, true);
  }

  if (o.scale_bar && has_diameter(frame)) fig.add_scale_bar(d);
  return fig.finish();
}

std::vector<OutlineHistogram> histograms_from_profile(const Table& profile, double base) {
  const std::vector<double> region = profile.numbers("region"), lo = profile.numbers("x_lo"),
                            hi = profile.numbers("x_hi"), top = profile.numbers("top");
  std::map<int, std::vector<std::array<double, 3>>> bins;  // region -> (lo, hi, top)
  for (std::size_t r = 0; r < region.size(); ++r)
    if (std::isfinite(region[r]) && std::isfinite(lo[r]) && std::isfinite(hi[r]))
      bins[static_cast<int>(std::lround(region[r]))].push_back({lo[r], hi[r], top[r]});
  std::vector<OutlineHistogram> out;
  for (auto& [code, b] : bins) {
    std::sort(b.begin(), b.end());
    OutlineHistogram h;
    h.base = base;
    h.label = code >= 1 && code <= 3 ? std::string(1, static_cast<char>('A' + code - 1)) : std::to_string(code);
    for (const auto& bin : b) {
      h.edges.push_back(bin[0]);
      h.tops.push_back(bin[2]);
    }
    h.edges.push_back(b.back()[1]);
    out.push_back(std::move(h));
  }
  return out;
}

void render_layers(const FrameData& frame, const FigureOptions& o, const fs::path& png) {
  save_png(render_layers(frame, o), png);
}
void render_field(const FrameData& frame, const std::string& array, const FigureOptions& o,
                  const fs::path& png) {
  save_png(render_field(frame, array, o), png);
}
void render_force_chains(const FrameData& frame, const FigureOptions& o, const fs::path& png) {
  save_png(render_force_chains(frame, o), png);
}
void render_clogging(const FrameData& clogged, const FrameData& released, const FigureOptions& o,
                     const fs::path& png) {
  save_png(render_clogging(clogged, released, o), png);
}
void render_crater(const FrameData& frame, const CraterOverlay& overlay, const FigureOptions& o,
                   const fs::path& png) {
  save_png(render_crater(frame, overlay, o), png);
}

}  // namespace polygran::vis
