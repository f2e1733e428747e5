#include "figures.h"

#include <vtkCellData.h>
#include <vtkIntArray.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>

#include "exit_codes.h"
#include "io/interrupt.h"
#include "run/analyze.h"
#include "run/config.h"
#include "run/runner.h"
#include "vis/polygran_vis.h"

namespace polygran::app {

namespace fs = std::filesystem;

const std::vector<std::string>& figure_kinds() {
  static const std::vector<std::string> kinds = {"layers", "crater", "speed", "contacts", "kinetic_energy",
                                                 "force_chains", "clogging", "outflow", "animation"};
  return kinds;
}

namespace {

std::string seconds_text(double t) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.6g s", t);
  return buf;
}

// Asked for by name (not only through "all").
bool named(const FigureRequest& r, const std::string& kind) {
  return std::find(r.what.begin(), r.what.end(), kind) != r.what.end();
}

bool wants(const FigureRequest& r, const std::string& kind) {
  if (named(r, kind)) return true;
  return kind != "animation" && std::find(r.what.begin(), r.what.end(), "all") != r.what.end();
}

// The crater overlay of a measured state: regions, outline histograms and
// the slope lines of the measured angles (paper Fig. 1).
vis::CraterOverlay crater_overlay(const analysis::CraterMeasurements& m, vis::FrameData& frame) {
  auto regions = vtkSmartPointer<vtkIntArray>::New();
  regions->SetName("region");
  regions->SetNumberOfValues(static_cast<vtkIdType>(m.labels.size()));
  for (std::size_t k = 0; k < m.labels.size(); ++k) regions->SetValue(static_cast<vtkIdType>(k), m.labels[k]);
  frame.particles->GetCellData()->AddArray(regions);
  const auto& g = m.geometry;
  vis::CraterOverlay o;
  auto histogram = [&](const analysis::HeightProfile& p, const std::string& label, double base) {
    vis::OutlineHistogram h;
    h.label = label;
    h.base = base;
    bool any_filled = false;  // a region without grains (C before any fell) has no outline to draw or name
    for (int k = 0; k < p.size(); ++k) {
      h.edges.push_back(p.bin_lo(k));
      h.tops.push_back(p.filled(k) ? std::max(p.top[k], base) : base);
      any_filled = any_filled || p.filled(k);
    }
    h.edges.push_back(p.x_end());
    if (any_filled) o.histograms.push_back(std::move(h));
  };
  histogram(m.profile_A, "A", g.y_floor);
  histogram(m.profile_B, "B", g.y_floor);
  histogram(m.profile_C, "C", g.y_collect);
  auto slope = [&](const analysis::SlopeMeasurement& s) {
    if (s.valid) o.slopes.push_back({s.x_wall, g.y_floor + s.base * s.tan_phi, s.x_toe, g.y_floor});
  };
  slope(m.slope_A);
  slope(m.slope_B);
  for (const analysis::FlankMeasurement* f : {&m.heap_C.left, &m.heap_C.right})
    if (f->valid)
      o.slopes.push_back({m.heap_C.x_peak, g.y_collect + f->base * f->tan_phi, f->x_foot, g.y_collect});
  return o;
}

}  // namespace

std::vector<fs::path> render_run_figures(const fs::path& run_dir, const FigureRequest& r) {
  std::vector<fs::path> written;
  if (!fs::exists(run_dir / "series.pvd"))
    throw UsageError(run_dir.string() + ": no series.pvd; expected a run folder (or a sweep folder, with sweep.csv)");
  const fs::path out = run_dir / "figures";  // made with the first figure: a refused request leaves none
  vis::FigureOptions options;
  options.width = r.width;
  const std::vector<vis::SeriesEntry> series = vis::read_series(run_dir);
  if (series.empty()) throw std::runtime_error(run_dir.string() + ": series.pvd lists no frame");
  const int count = static_cast<int>(series.size());
  const int index = frame_index(run_dir.string(), r.frame, count);

  // What the run allows, decided before any figure is drawn: a refused
  // request leaves no figure behind. The crater and clogging figures need the
  // run's checkpoint (its geometry, the protocol's times). The crater figure
  // of the last frame of a finished run is measured from the run's state, as
  // metrics.json is; that of any other frame from the frame's files, as
  // `analyze --frame` measures it; before the stopper was removed, or before
  // any grain left the box, there are no heaps to draw. The clogging figure
  // shows the last frame written between the stopper's removal and the
  // clog's detection and, after k_coh reached 0 (protocol.unclog_ramp after
  // the clog), the first frame half a protocol.clog_time later (the arch giving way; the last frame if the run
  // ended sooner): it needs the unclogging test (protocol.unclog), without
  // which cohesion was never switched off, and both frames. Asked for by
  // name, a figure that cannot be drawn is an error; under "all" it is left
  // out.
  std::optional<Run> opened;
  bool draw_crater = false, draw_clogging = false, crater_from_state = false;
  int clogged_frame = -1, released_frame = -1;
  if (wants(r, "crater") || wants(r, "clogging")) {
    if (!fs::exists(run_dir / "checkpoint.pgc")) {
      if (named(r, "crater") || named(r, "clogging"))
        throw UsageError(run_dir.string() + ": cannot render the crater or clogging figure: the run folder has no "
                         "checkpoint.pgc");
    } else {
      opened.emplace(Run::open(run_dir));
      const Run& run = *opened;
      const std::string scene = run.config().text("run.scene");
      const double t_state = run.world().time();
      crater_from_state =
          index == count - 1 && std::abs(series[index].time - t_state) <= 0.5 * run.world().settings().dt;
      if (wants(r, "crater")) {
        std::string why_not;
        if (!run.crater() || scene != "crater")
          why_not = "the run is a " + scene + ", not a crater";
        else if (!heaps_exist(run, series[index].time))
          why_not = "frame " + std::to_string(index) + " (t = " + seconds_text(series[index].time) +
                    ") shows no heaps yet: the filling before the stopper was removed, or before any grain "
                    "had left the box";
        draw_crater = why_not.empty();
        if (named(r, "crater") && !draw_crater)
          throw UsageError(run_dir.string() + ": cannot render the crater figure: " + why_not);
      }
      if (wants(r, "clogging")) {
        // Why the figure cannot be drawn ("" if it can), its frames chosen.
        auto clogging_refusal = [&]() -> std::string {
          if (!run.crater()) return "the run is a " + scene + ", which has no outlet";
          const auto& p = dynamic_cast<const CraterExperiment&>(run.experiment()).protocol();
          if (p.clog_detected_time() < 0.0 || p.phase() == DrainPhase::draining) return "the run did not clog";
          const std::string clog_at = seconds_text(p.clog_detected_time());
          if (!run.config().boolean("protocol.unclog"))
            return "the run clogged at t = " + clog_at +
                   " with protocol.unclog = false, so k_coh was never set to 0 (the second panel); "
                   "run it with --set protocol.unclog=true";
          const vis::ClogPanels panels =
              vis::clogging_panels(series, p.opening_time(), p.clog_detected_time(), p.cohesion_off_time(),
                                   run.config().real("protocol.clog_time"), p.done());
          clogged_frame = panels.clogged;
          released_frame = panels.released;
          if (panels.clogged < 0)
            return "no frame was written between the stopper's removal at t = " + seconds_text(p.opening_time()) +
                   " and the clog at t = " + clog_at + " (a shorter output.frame_interval writes one)";
          const std::string off_at = (p.cohesion_off() ? "reached 0 at t = " : "reaches 0 at t = ") +
                                     seconds_text(p.cohesion_off_time());
          if (panels.released < 0 && !p.done())
            return "the run was interrupted in its unclogging test, before a frame half a protocol.clog_time "
                   "after k_coh " + off_at + "; resume it";
          if (panels.released < 0 && !p.cohesion_off())
            return "the run ended at t = " + seconds_text(series.back().time) +
                   " while k_coh was still on its ramp to 0 (protocol.unclog_ramp; it " + off_at +
                   "): a longer run.max_time draws it";
          if (panels.released < 0)
            return "no frame was written after k_coh " + off_at + " (the run stopped before its next frame)";
          return "";
        };
        const std::string why_not = clogging_refusal();
        draw_clogging = why_not.empty();
        if (named(r, "clogging") && !draw_clogging)
          throw UsageError(run_dir.string() + ": cannot render the clogging figure: " + why_not);
      }
    }
  }
  const bool has_outflow = fs::exists(run_dir / "outflow.csv");
  if (named(r, "outflow") && !has_outflow)
    throw UsageError(run_dir.string() + ": cannot render the outflow figure: the run has no outflow.csv "
                     "(written by a crater or hopper run when it ends)");

  // Every frame a figure reads is read, or for the animation its files looked
  // for, before the first figure is written: a frame file missing (old
  // frames deleted) leaves no figure behind.
  vis::FrameData frame = vis::load_frame(run_dir, index);
  vis::FrameData clogged, released;
  if (draw_clogging) {
    clogged = vis::load_frame(run_dir, clogged_frame);
    released = vis::load_frame(run_dir, released_frame);
  }
  if (wants(r, "animation"))
    for (const vis::SeriesEntry& e : series)
      for (const fs::path& file : {e.particles, e.contacts, e.walls})
        if (!file.empty() && !fs::exists(file))
          throw std::runtime_error(file.string() + ": no such frame file (listed in " +
                                   (run_dir / "series.pvd").string() + "; the animation draws every frame)");
  auto save = [&](const vis::Figure& f, const std::string& name) {
    const fs::path p = out / name;
    fs::create_directories(out);
    vis::save_png(f, p);
    written.push_back(p);
    // A Ctrl-C while the figures of a run are drawn stops before the next.
    if (interrupt_requested()) throw Interrupted("the figures were being drawn (" + name + " written)");
  };
  const std::string suffix = index == count - 1 ? "" : "_" + std::to_string(index);
  if (wants(r, "layers")) save(vis::render_layers(frame, options), "layers" + suffix + ".png");
  for (const char* field : {"speed", "contacts", "kinetic_energy"}) {
    if (!wants(r, field)) continue;
    vis::FigureOptions o = options;
    o.log_scale = std::string(field) == "kinetic_energy";
    save(vis::render_field(frame, field, o), std::string(field) + suffix + ".png");
  }
  if (wants(r, "force_chains")) save(vis::render_force_chains(frame, options), "force_chains" + suffix + ".png");
  if (draw_crater) {
    vis::FrameData with_regions = vis::load_frame(run_dir, index);
    const analysis::CraterMeasurements m =
        crater_from_state ? measure_run_crater(*opened) : measure_frame_crater(*opened, index);
    const vis::CraterOverlay overlay = crater_overlay(m, with_regions);
    // After the unclogging test the heaps drawn are those of a dry material,
    // which metrics.json leaves null under the configured k_coh: said so.
    vis::FigureOptions crater_options = options;
    const double configured = opened->config().real("law.k_coh");
    if (std::isfinite(with_regions.k_coh) && with_regions.k_coh != configured)
      crater_options.caption_text = "after the unclogging test (configured " + vis::k_coh_label(configured) +
                                    "): not the configured material's heaps, whose metrics are null";
    save(vis::render_crater(with_regions, overlay, crater_options), "crater" + suffix + ".png");
  }
  if (draw_clogging)
    save(vis::render_clogging(clogged, released, options), "clogging.png");
  if (wants(r, "outflow") && has_outflow) {
    vis::PlotOptions o;
    o.width = r.plot_width;
    o.height = r.plot_width * 3 / 4;
    o.title = "Outflow";
    save(vis::plot_outflow({{run_dir.filename().string(), vis::read_csv(run_dir / "outflow.csv")}}, "t",
                           {"below", "above"}, o),
         "outflow.png");
  }
  if (wants(r, "animation")) {
    vis::AnimationOptions a;
    a.figure = options;
    a.figure.width = r.animation_width;
    fs::create_directories(out);
    const auto frames = vis::render_animation(run_dir, out / "frames", a);
    written.insert(written.end(), frames.begin(), frames.end());
    if (vis::ffmpeg_available() && vis::encode_mp4(out / "frames", out / "run.mp4")) written.push_back(out / "run.mp4");
  }
  return written;
}

std::vector<fs::path> render_sweep_figures(const fs::path& sweep_dir, int width) {
  std::vector<fs::path> written;
  const fs::path out = sweep_dir / "figures";
  const vis::Table sweep = vis::read_csv(sweep_dir / "sweep.csv");
  if (!sweep.has(vis::SweepColumns().k_coh) || !sweep.has(vis::SweepColumns().angle_A)) return written;  // not a crater sweep
  vis::PlotOptions sized;
  sized.width = width;
  sized.height = width * 3 / 4;
  const vis::SweepAxis axis = vis::sweep_axis(sweep, sized);
  fs::create_directories(out);
  auto save = [&](const vis::Figure& f, const std::string& name) {
    vis::save_png(f, out / name);
    written.push_back(out / name);
  };
  const vis::SweepColumns& c = axis.columns;
  const vis::PlotOptions& o = axis.options;
  if (axis.numeric) {
    save(vis::plot_angle_of_repose_AB(sweep, c, o), "fig6_angle_of_repose_AB.png");
    save(vis::plot_angle_of_repose_C(sweep, c, o), "fig7_angle_of_repose_C.png");
    save(vis::plot_contact_length(sweep, c, o), "fig3_contact_length.png");
    save(vis::plot_contacts_per_particle(sweep, c, o), "fig9_contacts_per_particle.png");
    save(vis::plot_persistence(sweep, c, o), "fig11_persistence.png");
  }
  std::vector<vis::LabelledTable> spectra, outflows;
  // The line each run's raggedness residual was taken about
  // (analysis.slope_reference): the spectra of the two differ by the
  // artefact ramp of docs/metrics.md, so the plot says which it shows.
  std::vector<std::string> references;
  const std::vector<std::string> runs = sweep.strings("run");
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const fs::path dir = sweep_dir / runs[r];
    const std::string& label = axis.run_labels[r];
    if (fs::exists(dir / "spectrum.csv")) {
      spectra.push_back({label, vis::read_csv(dir / "spectrum.csv")});
      references.push_back(load_config((dir / "config.toml").string()).text("analysis.slope_reference"));
    }
    if (fs::exists(dir / "outflow.csv")) outflows.push_back({label, vis::read_csv(dir / "outflow.csv")});
  }
  if (!spectra.empty()) {
    auto about = [](const std::string& reference) {
      return reference == "least_squares" ? std::string("about the least-squares line")
                                          : std::string("about the equal-area slope");
    };
    vis::PlotOptions titled = sized;
    if (std::all_of(references.begin(), references.end(), [&](const std::string& r) { return r == references[0]; }))
      titled.title = std::string(vis::kSpectraTitle) + " " + about(references[0]);
    else
      for (std::size_t r = 0; r < spectra.size(); ++r) spectra[r].label += ", " + about(references[r]);
    save(vis::plot_spectra(spectra, "wavenumber", "power_AB", titled), "fig10_spectra.png");
  }
  if (!outflows.empty()) save(vis::plot_outflow(outflows, "t", {"below"}, sized), "outflow.png");
  return written;
}

}  // namespace polygran::app
