#include "analysis/crater.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string>

namespace polygran::analysis {

namespace {

constexpr double kDegree = 180.0 / 3.14159265358979323846;

double deg(double rad) { return rad * kDegree; }

double mean_of_valid(double a, double b) {
  const bool va = std::isfinite(a), vb = std::isfinite(b);
  if (va && vb) return 0.5 * (a + b);
  if (va) return a;
  if (vb) return b;
  return kNaN;
}

// How a grain labelled C is held, judged for its cluster: the C grains
// joined to it through contacts between C grains.
enum class Held : unsigned char {
  not_c,
  on_the_floor,  // the cluster holds a grain that touches a wall with its lowest corner within 0.1 d of y_collect
  elsewhere,     // it touches a wall, but not so: glued in the outlet slot, under the box floor, ...
  in_flight,     // it touches no wall: falling (or a lone rattler)
};

std::vector<Held> how_c_grains_are_held(const GrainsView& grains, Span<ContactSample> contacts, Span<int> labels,
                                        double y_collect, double d) {
  const int n = grains.size();
  std::vector<std::vector<int>> touching(n);
  std::vector<unsigned char> on_wall(n, 0);
  for (const ContactSample& c : contacts) {
    if (c.with_wall()) {
      on_wall[c.i] = 1;
    } else if (labels[c.i] == kRegionC && labels[c.j] == kRegionC) {
      touching[c.i].push_back(c.j);
      touching[c.j].push_back(c.i);
    }
  }
  auto on_floor = [&](int p) {
    if (!on_wall[p]) return false;
    const Vec2* corner = grains.polygon(p);
    double lowest = corner[0].y();
    for (int k = 1; k < grains.polygon_size(p); ++k) lowest = std::min(lowest, corner[k].y());
    return lowest <= y_collect + 0.1 * d;
  };
  std::vector<Held> held(n, Held::not_c);
  std::vector<unsigned char> seen(n, 0);
  std::vector<int> cluster;
  for (int first = 0; first < n; ++first) {
    if (labels[first] != kRegionC || seen[first]) continue;
    cluster.assign(1, first);
    seen[first] = 1;
    bool floor = false, wall = false;
    for (std::size_t k = 0; k < cluster.size(); ++k) {
      const int p = cluster[k];
      floor = floor || on_floor(p);
      wall = wall || on_wall[p];
      for (const int q : touching[p])
        if (!seen[q]) {
          seen[q] = 1;
          cluster.push_back(q);
        }
    }
    const Held h = floor ? Held::on_the_floor : (wall ? Held::elsewhere : Held::in_flight);
    for (const int p : cluster) held[p] = h;
  }
  return held;
}

}  // namespace

CraterMeasurements measure_crater(const GrainsView& grains, Span<ContactSample> contacts,
                                  const CraterGeometry& geometry,
                                  const CraterAnalysisOptions& options) {
  geometry.validate();
  if (!(options.bin_width_d > 0.0))
    throw std::invalid_argument("measure_crater: bin_width_d must be positive");
  CraterMeasurements m;
  m.geometry = geometry;
  m.diameter = options.diameter > 0.0 ? options.diameter : mean_diameter(grains);
  if (!(m.diameter > 0.0))
    throw std::invalid_argument(
        "measure_crater: no particle diameter (no particles and options.diameter not set)");
  const double d = m.diameter;
  const CraterGeometry& g = geometry;

  m.labels = region_labels(grains, g, options.max_speed);
  std::vector<unsigned char> box = in_box_mask(grains, g, options.max_speed);
  std::vector<unsigned char> in_c = region_mask(m.labels, kRegionC);
  // A grain touching nothing is in flight (falling through the outlet,
  // bouncing off the surface), not part of a heap; a rattler inside a heap has
  // no contact either, but it never tops a bin.
  if (options.contacts_complete) {
    const std::vector<int> z = contacts_per_particle(grains.size(), contacts, true);
    for (int p = 0; p < grains.size(); ++p)
      if (z[p] == 0) box[p] = 0;
    // Heap C rests on the collecting floor. A cluster of C grains that touches
    // no wall is in flight (a clump falling through the outlet, as a single
    // grain): it keeps its region but raises no bin. One held by a wall but
    // not resting on the collecting floor (glued in the outlet slot or under
    // the box floor, paper Section 5) is in no region.
    const std::vector<Held> held = how_c_grains_are_held(grains, contacts, m.labels, g.y_collect, d);
    for (int p = 0; p < grains.size(); ++p) {
      if (held[p] == Held::on_the_floor || held[p] == Held::not_c) continue;
      in_c[p] = 0;
      if (held[p] == Held::elsewhere) m.labels[p] = kRegionNone;
    }
  }
  const double w = options.bin_width_d * d;
  m.profile_A = height_profile(grains, box, g.x_left, g.x_outlet_left, w, g.y_floor);
  if (g.x_outlet_right > g.x_outlet_left)
    m.profile_outlet = height_profile(grains, box, g.x_outlet_left, g.x_outlet_right, w, g.y_floor);
  m.profile_B = height_profile(grains, box, g.x_outlet_right, g.x_right, w, g.y_floor);
  m.profile_C = height_profile(grains, in_c, g.collect_left(), g.collect_right(), w, g.y_collect);

  SlopeOptions so;
  so.floor_threshold = m.floor_threshold = options.floor_threshold_d * d;
  so.fit_margin = options.fit_margin;
  m.slope_A = measure_slope(m.profile_A, WallSide::left, so);
  m.slope_B = measure_slope(m.profile_B, WallSide::right, so);
  m.heap_C = measure_heap(m.profile_C, so);

  m.spectrum_A = slope_spectrum(m.profile_A, WallSide::left, m.slope_A, options.hann_window, options.slope_reference);
  m.spectrum_B = slope_spectrum(m.profile_B, WallSide::right, m.slope_B, options.hann_window, options.slope_reference);
  m.spectrum_AB = average_spectra(m.spectrum_A, m.spectrum_B);

  std::vector<unsigned char> in_abc(m.labels.size());
  for (std::size_t p = 0; p < m.labels.size(); ++p) in_abc[p] = m.labels[p] != kRegionNone;
  ContactStatsOptions co;
  co.include_wall_contacts = options.wall_contacts_in_length_statistics;
  co.include = in_abc;
  co.bins = options.histogram_bins;
  m.contacts = contact_statistics(contacts, d, co);
  m.coordination = coordination_statistics(m.labels, contacts, options.wall_contacts_in_coordination);
  return m;
}

OutflowMeasurements measure_outflow(const OutflowSeries& series, const ClogCriteria& criteria,
                                    double lo_fraction, double hi_fraction, double regime_end) {
  OutflowMeasurements o;
  // The flow under the configured law ends at regime_end: stops are looked
  // for before it, so that a clog the protocol met (and answered by k_coh =
  // 0) is not hidden by the flow that k_coh = 0 started.
  std::size_t in_regime = series.t.size();
  while (in_regime > 0 && series.t[in_regime - 1] > regime_end) --in_regime;
  const Span<double> above =
      series.above.empty() ? Span<double>() : Span<double>(series.above.data(), in_regime);
  o.stop = detect_flow_stop(Span<double>(series.t.data(), in_regime), Span<double>(series.below.data(), in_regime),
                            above, criteria);
  // The steady flow is the discharge up to its first stop: after a clog that
  // broke (an arch that gave way) the flow is another regime, and a window
  // across the stop would fit a line through the plateau; so is the flow
  // after k_coh was set to 0 (regime_end), which the protocol may do before
  // this stop (it counts the delay before the first grain leaves as no flow).
  // A drained crater's count stays at its maximum after the stop, so its
  // window is the same either way.
  const double end = o.stop.stopped ? std::min(o.stop.t_stop, regime_end) : regime_end;
  std::size_t n = series.t.size();
  while (n > 0 && series.t[n - 1] > end) --n;
  o.rate = steady_outflow_rate(Span<double>(series.t.data(), n), Span<double>(series.below.data(), n), lo_fraction,
                               hi_fraction);
  return o;
}

void clear_heaps(CraterMeasurements& m) {
  m.slope_A = SlopeMeasurement();
  m.slope_B = SlopeMeasurement();
  m.heap_C = HeapMeasurement();
  m.spectrum_A = PowerSpectrum();
  m.spectrum_B = PowerSpectrum();
  m.spectrum_AB = PowerSpectrum();
}

MetricList crater_metrics(const CraterMeasurements& m, const PersistenceResult* persistence,
                          const OutflowMeasurements* outflow) {
  const double d = m.diameter;
  MetricList l;
  auto add = [&](const std::string& name, double v, const std::string& unit) {
    l.push_back(metric(name, v, unit));
  };
  add("particle_diameter", d, "m");
  add("particles_A", m.coordination.A.particles, "count");
  add("particles_B", m.coordination.B.particles, "count");
  add("particles_C", m.coordination.C.particles, "count");
  add("bin_width_A", m.profile_A.bin_width / d, "d");
  add("bin_width_B", m.profile_B.bin_width / d, "d");
  add("bin_width_C", m.profile_C.bin_width / d, "d");
  add("floor_threshold", m.floor_threshold / d, "d");

  // Angle of repose, Eq. 0.2 (Figs. 6, 7) and the least-squares comparison.
  add("angle_of_repose_A", deg(m.slope_A.angle), "deg");
  add("angle_of_repose_B", deg(m.slope_B.angle), "deg");
  add("angle_of_repose_AB", deg(mean_of_valid(m.slope_A.angle, m.slope_B.angle)), "deg");
  add("angle_of_repose_C", deg(m.heap_C.angle), "deg");
  add("angle_of_repose_C_left", deg(m.heap_C.left.angle), "deg");
  add("angle_of_repose_C_right", deg(m.heap_C.right.angle), "deg");
  add("angle_fit_A", deg(m.slope_A.fit_angle), "deg");
  add("angle_fit_B", deg(m.slope_B.fit_angle), "deg");
  add("angle_fit_C", deg(m.heap_C.fit_angle), "deg");
  add("base_length_A", m.slope_A.base / d, "d");
  add("base_length_B", m.slope_B.base / d, "d");
  add("slope_area_A", m.slope_A.area / (d * d), "d^2");
  add("slope_area_B", m.slope_B.area / (d * d), "d^2");
  add("heap_C_height", m.heap_C.height / d, "d");
  add("heap_C_peak_x", m.heap_C.x_peak, "m");
  add("heap_C_base_left", m.heap_C.left.base / d, "d");
  add("heap_C_base_right", m.heap_C.right.base / d, "d");

  // Raggedness (Fig. 10): rms of the residual about the straight slope.
  auto rms = [](const PowerSpectrum& s) {
    return s.power.empty() ? kNaN : std::sqrt(s.roughness_mean_square());
  };
  add("raggedness_rms_A", rms(m.spectrum_A) / d, "d");
  add("raggedness_rms_B", rms(m.spectrum_B) / d, "d");
  add("raggedness_rms_AB", rms(m.spectrum_AB) / d, "d");

  // Contact geometry (Fig. 3).
  add("contact_count", static_cast<double>(m.contacts.length.count), "count");
  add("contact_length_mean", m.contacts.length.mean, "d");
  add("contact_length_std", m.contacts.length.std_dev, "d");
  add("contact_length_median", m.contacts.length.median, "d");
  add("contact_length_max", m.contacts.length.max, "d");
  add("overlap_area_mean", m.contacts.area.mean, "d^2");
  add("overlap_area_std", m.contacts.area.std_dev, "d^2");
  add("overlap_area_median", m.contacts.area.median, "d^2");
  add("overlap_area_max", m.contacts.area.max, "d^2");

  // Contacts per particle (Fig. 9).
  add("contacts_per_particle_A", m.coordination.A.mean, "1");
  add("contacts_per_particle_B", m.coordination.B.mean, "1");
  add("contacts_per_particle_C", m.coordination.C.mean, "1");
  add("contacts_per_particle_ABC", m.coordination.all.mean, "1");
  add("rattler_fraction_ABC", m.coordination.all.rattler_fraction, "1");

  if (persistence) {  // Fig. 11
    const PersistenceResult& p = *persistence;
    add("persistence_max_gap", p.max_gap / d, "d");
    add("contact_persistence_all", p.contact_all.fraction(), "1");
    add("contact_persistence_C", p.contact_C.fraction(), "1");
    add("contact_persistence_pairs_all", static_cast<double>(p.contact_all.pairs), "count");
    add("contact_persistence_pairs_C", static_cast<double>(p.contact_C.pairs), "count");
    add("contact_persistence_particles_all", p.particles_all.fraction(), "1");
    add("contact_persistence_particles_C", p.particles_C.fraction(), "1");
    add("nearest_within_gap_all", p.nearest_all.fraction(), "1");
    add("nearest_within_gap_C", p.nearest_C.fraction(), "1");
    add("next_nearest_within_gap_all", p.next_nearest_all.fraction(), "1");
    add("next_nearest_within_gap_C", p.next_nearest_C.fraction(), "1");
    add("next_nearest_pairs_all", static_cast<double>(p.next_nearest_all.pairs), "count");
    add("next_nearest_pairs_C", static_cast<double>(p.next_nearest_C.pairs), "count");
  }
  if (outflow) {
    const MetricList o = outflow_metrics(*outflow);
    l.insert(l.end(), o.begin(), o.end());
  }
  return l;
}

MetricList outflow_metrics(const OutflowMeasurements& o) {
  MetricList l;
  l.push_back(metric("outflow_rate", o.rate.rate, "particles/s"));
  l.push_back(metric("outflow_fit_r_squared", o.rate.r_squared, "1"));
  l.push_back(metric("outflow_fit_t_begin", o.rate.t_begin, "s"));
  l.push_back(metric("outflow_fit_t_end", o.rate.t_end, "s"));
  l.push_back(flag_metric("flow_stopped", o.stop.stopped));
  l.push_back(flag_metric("clogged", o.stop.clogged));
  l.push_back(flag_metric("flow_resumed", o.stop.resumed));
  l.push_back(metric("flow_stop_time", o.stop.t_stop, "s"));
  l.push_back(metric("count_below_at_stop", o.stop.count_at_stop, "count"));
  l.push_back(metric("count_above_outlet_at_stop", o.stop.above_at_stop, "count"));
  return l;
}

void null_state_metrics(MetricList& metrics) {
  static const std::set<std::string> kept = [] {
    std::set<std::string> k = {"particle_diameter", "bin_width_A", "bin_width_B", "bin_width_C",
                               "floor_threshold"};
    for (const Metric& m : outflow_metrics(OutflowMeasurements())) k.insert(m.name);
    return k;
  }();
  for (Metric& m : metrics)
    if (!kept.count(m.name)) m.value = nullptr;
}

std::vector<CsvColumn> profile_table(const CraterMeasurements& m) {
  std::vector<CsvColumn> c = {{"region", {}}, {"bin", {}},       {"x_lo[m]", {}}, {"x_hi[m]", {}},
                              {"x_centre[m]", {}}, {"top[m]", {}}, {"height[d]", {}}};
  auto append = [&](const HeightProfile& p, int region) {
    for (int k = 0; k < p.size(); ++k) {
      c[0].values.push_back(region);
      c[1].values.push_back(k);
      c[2].values.push_back(p.bin_lo(k));
      c[3].values.push_back(p.bin_hi(k));
      c[4].values.push_back(p.bin_centre(k));
      c[5].values.push_back(p.top[k]);
      c[6].values.push_back(p.height(k) / m.diameter);
    }
  };
  append(m.profile_A, kRegionA);
  append(m.profile_outlet, kRegionNone);
  append(m.profile_B, kRegionB);
  append(m.profile_C, kRegionC);
  return c;
}

std::vector<CsvColumn> spectrum_table(const CraterMeasurements& m) {
  const int modes = std::max({m.spectrum_A.size(), m.spectrum_B.size(), m.spectrum_AB.size()});
  std::vector<CsvColumn> c = {{"mode", {}},
                              {"wavenumber[1/l]", {}},
                              {"power_A[d^2]", {}},
                              {"power_B[d^2]", {}},
                              {"power_AB[d^2]", {}}};
  const double d2 = m.diameter * m.diameter;
  auto at = [&](const PowerSpectrum& s, int k) { return k < s.size() ? s.power[k] / d2 : kNaN; };
  for (int k = 0; k < modes; ++k) {
    c[0].values.push_back(k);
    c[1].values.push_back(k);  // q in units of 1/l is the mode number
    c[2].values.push_back(at(m.spectrum_A, k));
    c[3].values.push_back(at(m.spectrum_B, k));
    c[4].values.push_back(at(m.spectrum_AB, k));
  }
  return c;
}

std::vector<CsvColumn> histogram_table(const Histogram& h, const std::string& unit) {
  std::vector<CsvColumn> c = {{"bin_lo[" + unit + "]", {}},
                              {"bin_hi[" + unit + "]", {}},
                              {"count", {}},
                              {"density[1/" + unit + "]", {}}};
  for (int k = 0; k < h.size(); ++k) {
    c[0].values.push_back(h.bin_lo(k));
    c[1].values.push_back(h.bin_hi(k));
    c[2].values.push_back(static_cast<double>(h.count[k]));
    c[3].values.push_back(h.density(k));
  }
  return c;
}

std::vector<CsvColumn> coordination_table(const CoordinationStatistics& s) {
  const std::size_t zmax =
      std::max({s.A.distribution.size(), s.B.distribution.size(), s.C.distribution.size(),
                s.all.distribution.size()});
  std::vector<CsvColumn> c = {{"z", {}},       {"count_A", {}},   {"count_B", {}},
                              {"count_C", {}}, {"count_ABC", {}}, {"fraction_ABC", {}}};
  auto at = [](const Coordination& r, std::size_t z) {
    return z < r.distribution.size() ? static_cast<double>(r.distribution[z]) : 0.0;
  };
  for (std::size_t z = 0; z < zmax; ++z) {
    c[0].values.push_back(static_cast<double>(z));
    c[1].values.push_back(at(s.A, z));
    c[2].values.push_back(at(s.B, z));
    c[3].values.push_back(at(s.C, z));
    c[4].values.push_back(at(s.all, z));
    c[5].values.push_back(s.all.particles > 0 ? at(s.all, z) / s.all.particles : kNaN);
  }
  return c;
}

void write_crater_outputs(const std::string& dir, const CraterMeasurements& m,
                          const PersistenceResult* persistence, const OutflowMeasurements* outflow,
                          const OutflowSeries* series) {
  const std::string base = dir.empty() || dir.back() == '/' ? dir : dir + "/";
  write_metrics_json(base + "metrics.json", crater_metrics(m, persistence, outflow));
  write_csv(base + "profile.csv", profile_table(m));
  write_csv(base + "spectrum.csv", spectrum_table(m));
  write_csv(base + "contact_length_histogram.csv", histogram_table(m.contacts.length_histogram, "d"));
  write_csv(base + "overlap_area_histogram.csv", histogram_table(m.contacts.area_histogram, "d^2"));
  write_csv(base + "contacts_per_particle.csv", coordination_table(m.coordination));
  if (series) {
    std::vector<CsvColumn> cols = {{"below", series->below}};
    if (!series->above.empty()) cols.push_back({"above", series->above});
    write_time_series_csv(base + "outflow.csv", series->t, cols);
  }
}

}  // namespace polygran::analysis
