#include "run/analyze.h"

#include "analysis/contacts.h"
#include "analysis/inputs.h"
#include "analysis/frame_reader.h"

#include <cstdio>
#include <filesystem>
#include <limits>
#include <stdexcept>

namespace polygran {

namespace {

void add_run_metrics(analysis::MetricList& m, const Run& run) {
  const World& w = run.world();
  const Config& c = run.config();
  m.push_back(analysis::metric("k_coh", w.settings().law.k_coh, "N/m"));
  m.push_back(analysis::metric("k_coh_configured", c.real("law.k_coh"), "N/m"));
  m.push_back(analysis::metric("time", w.time(), "s"));
  m.push_back(analysis::metric("steps", static_cast<double>(w.step_count()), "count"));
  m.push_back(analysis::metric("particles", static_cast<double>(w.particles().size()), "count"));
  m.push_back(analysis::metric("corners", static_cast<double>(c.integer("particles.corners")), "count"));
  m.push_back(analysis::metric("polydispersity", c.real("particles.polydispersity"), "1"));
  m.push_back(analysis::metric("kinetic_energy", w.kinetic_energy(), "J"));
}

// The draining protocol's outcome. `time_limit_reached` says whether the run
// ended at run.max_time, whatever phase the protocol was in (a clog being
// watched after k_coh = 0 ends there with the outcome unclogged or
// still_clogged, not time_limit).
void add_protocol_metrics(analysis::MetricList& m, const DrainingProtocol& p) {
  const bool at_limit = p.ended_at_time_limit();
  const bool clogged = p.clog_detected_time() >= 0.0;
  const bool opened = p.opening_time() >= 0.0;
  m.push_back(analysis::metric("stopper_opened_at", opened ? p.opening_time() : analysis::kNaN, "s"));
  m.push_back(analysis::flag_metric("settled_before_opening", p.settled_by_criterion()));
  m.push_back(analysis::flag_metric("drained", p.outcome() == DrainOutcome::drained));
  m.push_back(analysis::flag_metric("clog_detected", clogged));
  m.push_back(analysis::metric("clog_detected_at", clogged ? p.clog_detected_time() : analysis::kNaN, "s"));
  m.push_back(analysis::flag_metric("unclogged_after_k_coh_zero", p.flow_resumed()));
  m.push_back(analysis::flag_metric("time_limit_reached", at_limit));
  m.push_back(analysis::metric("discharged", static_cast<double>(p.below()), "count"));
  m.push_back(analysis::metric("left_over_outlet", static_cast<double>(p.above_outlet()), "count"));
}

// Outflow rate and flow stop, from the samples after the stopper was removed.
analysis::OutflowMeasurements measure_outflow_after_opening(const analysis::OutflowSeries& series,
                                                            const DrainingProtocol& p, const Config& c) {
  analysis::OutflowSeries after;
  for (std::size_t k = 0; k < series.t.size(); ++k) {
    if (p.opening_time() < 0 || series.t[k] < p.opening_time()) continue;
    after.t.push_back(series.t[k]);
    after.below.push_back(series.below[k]);
    after.above.push_back(series.above[k]);
  }
  analysis::ClogCriteria clog;
  clog.hold_time = c.real("protocol.clog_time");
  // A clog the protocol detected ended the run or set k_coh = 0 there.
  const double regime_end =
      p.clog_detected_time() >= 0.0 ? p.clog_detected_time() : std::numeric_limits<double>::infinity();
  return analysis::measure_outflow(after, clog, 0.2, 0.8, regime_end);
}

// A run's state lists every contact: its outlines are those of the heaps,
// without the grains in flight (docs/metrics.md, Regions); the bins as its
// [analysis] keys ask.
analysis::CraterAnalysisOptions run_crater_options(const Config& config) {
  analysis::CraterAnalysisOptions o;
  o.contacts_complete = true;
  o.bin_width_d = config.real("analysis.bin_width");
  o.floor_threshold_d = config.real("analysis.floor_threshold");
  o.slope_reference = config.text("analysis.slope_reference") == "least_squares"
                          ? analysis::SlopeReference::least_squares
                          : analysis::SlopeReference::equal_area;
  return o;
}

}  // namespace

analysis::CraterMeasurements measure_run_crater(const Run& run) {
  const World& w = run.world();
  return analysis::measure_crater(
      analysis::grains_view(w.particles()),
      analysis::contact_samples(w.particles(), w.walls(), w.contacts(), w.wall_contacts()),
      run.crater()->geometry, run_crater_options(run.config()));
}

namespace {

void require_crater(const Run& run) {
  if (!run.crater() || run.config().text("run.scene") != "crater")
    throw std::runtime_error(run.run_dir().string() + ": frame analysis measures craters; this run is a " +
                             run.config().text("run.scene"));
}

analysis::CraterMeasurements measure_snapshot(const Run& run, const FrameSnapshot& s) {
  return analysis::measure_crater(s.grains(), s.contacts, run.crater()->geometry, run_crater_options(run.config()));
}

}  // namespace

analysis::CraterMeasurements measure_frame_crater(const Run& run, int frame) {
  require_crater(run);
  return measure_snapshot(run, read_frame(run.run_dir(), frame));
}

bool heaps_exist(const Run& run, double t) {
  if (!run.crater()) return false;
  const DrainingProtocol& p = dynamic_cast<const CraterExperiment&>(run.experiment()).protocol();
  if (!(p.opening_time() >= 0.0 && t > p.opening_time())) return false;
  // The grains below the floor at the protocol's last look at or before t.
  const std::vector<double>& times = p.series_time();
  const std::vector<double>& below = p.series_below();
  const double half_step = 0.5 * run.world().settings().dt;
  double discharged = 0.0;
  for (std::size_t k = 0; k < times.size() && times[k] <= t + half_step; ++k) discharged = below[k];
  return discharged > 0.0;
}

analysis::MetricList analyze_frame(const Run& run, int frame) {
  require_crater(run);
  const FrameSnapshot s = read_frame(run.run_dir(), frame);
  analysis::CraterMeasurements m = measure_snapshot(run, s);
  // A frame before the opening (or before any grain left) shows the filling.
  if (!heaps_exist(run, s.time)) analysis::clear_heaps(m);
  analysis::MetricList metrics = analysis::crater_metrics(m);
  metrics.push_back(analysis::metric("frame", frame, "count"));
  metrics.push_back(analysis::metric("time", s.time, "s"));
  char name[32];
  std::snprintf(name, sizeof name, "analysis_frame_%06d", frame);
  const std::filesystem::path dir = run.run_dir() / name;
  std::filesystem::create_directories(dir);
  analysis::write_crater_outputs(dir.string(), m);
  analysis::write_metrics_json((dir / "metrics.json").string(), metrics);
  return metrics;
}

analysis::MetricList analyze_run(const Run& run) {
  const World& w = run.world();
  const std::string dir = run.run_dir().string();
  analysis::MetricList metrics;
  if (run.crater()) {
    const DrainingProtocol& p = dynamic_cast<const CraterExperiment&>(run.experiment()).protocol();
    const analysis::OutflowSeries series{p.series_time(), p.series_below(), p.series_above()};
    const analysis::OutflowMeasurements outflow = measure_outflow_after_opening(series, p, run.config());
    if (run.config().text("run.scene") == "hopper") {
      // A hopper has no heaps beside the outlet: its measurements are the outflow and clogging.
      add_run_metrics(metrics, run);
      metrics.push_back(analysis::metric("outflow_rate", outflow.rate.rate, "particles/s"));
      metrics.push_back(analysis::metric("outflow_fit_r_squared", outflow.rate.r_squared, "1"));
      metrics.push_back(analysis::metric("outflow_fit_t_begin", outflow.rate.t_begin, "s"));
      metrics.push_back(analysis::metric("outflow_fit_t_end", outflow.rate.t_end, "s"));
      metrics.push_back(analysis::metric("outlet_width", run.config().real("hopper.outlet_width"), "d"));
      add_protocol_metrics(metrics, p);
      analysis::write_time_series_csv(dir + "/outflow.csv", series.t,
                                      {{"below", series.below}, {"above", series.above}});
      analysis::write_metrics_json(dir + "/metrics.json", metrics);
      return metrics;
    }
    analysis::CraterMeasurements m = measure_run_crater(run);
    if (!heaps_exist(run, w.time())) analysis::clear_heaps(m);
    const analysis::GrainsView grains = analysis::grains_view(w.particles());
    const std::vector<analysis::Pair> end_pairs = analysis::contact_pairs(w.contacts());
    const analysis::PersistenceResult persistence = analysis::persistence(
        p.opening_pairs(), end_pairs, grains, m.labels, m.diameter);
    metrics = analysis::crater_metrics(m, &persistence, &outflow);
    // After the unclogging test took k_coh to 0 the heaps and contacts are
    // those of a dry material, not of the configured k_coh they would be
    // tabulated and plotted under. (The clogged state: the run's final state
    // with protocol.unclog = false, or a frame before clog_detected_at.) A
    // run that ended before its stopper was removed (run.max_time before the
    // filling came to rest and before protocol.max_settle_time) holds the
    // closed filling: no crater state either. (An interrupted one is still
    // filling: its contacts are the filling's, as the docs say.)
    if (w.settings().law.k_coh != run.config().real("law.k_coh") || (p.done() && p.opening_time() < 0.0)) {
      analysis::null_state_metrics(metrics);
      analysis::clear_heaps(m);
    }
    add_run_metrics(metrics, run);
    add_protocol_metrics(metrics, p);
    analysis::write_crater_outputs(dir, m, &persistence, &outflow, &series);
    analysis::write_metrics_json(dir + "/metrics.json", metrics);
    return metrics;
  }
  // A pile or a free scene: the contact statistics of the whole system.
  const std::vector<analysis::ContactSample> samples =
      analysis::contact_samples(w.particles(), w.walls(), w.contacts(), w.wall_contacts());
  const double d = analysis::mean_diameter(analysis::grains_view(w.particles()));
  const analysis::ContactStatistics stats = analysis::contact_statistics(samples, d);
  add_run_metrics(metrics, run);
  metrics.push_back(analysis::metric("contact_length_mean", stats.length.mean, "d"));
  metrics.push_back(analysis::metric("overlap_area_mean", stats.area.mean, "d^2"));
  metrics.push_back(analysis::metric("contact_count", static_cast<double>(stats.length.count), "count"));
  const std::vector<int> z = analysis::contacts_per_particle(w.particles().size(), samples);
  double mean_z = 0.0;
  for (int k : z) mean_z += k;
  metrics.push_back(analysis::metric("contacts_per_particle", z.empty() ? 0.0 : mean_z / z.size(), "1"));
  analysis::write_metrics_json(dir + "/metrics.json", metrics);
  return metrics;
}

}  // namespace polygran
