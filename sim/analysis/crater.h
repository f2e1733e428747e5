// The measurements of the draining crater in one call, and their files
// (issue 4, "Measurements"; paper Figs. 1, 3, 6, 7, 9, 10, 11).
//
//   CraterMeasurements m = measure_crater(grains, contacts, geometry);
//   PersistenceResult p = persistence(start_pairs, end_pairs, grains, m.labels, m.diameter);
//   OutflowMeasurements o = measure_outflow(series);
//   write_crater_outputs(run_dir, m, &p, &o, &series);
//
// For a live World:
//   measure_crater(grains_view(world.particles()),
//                  contact_samples(world.particles(), world.walls(), world.contacts(),
//                                  world.wall_contacts()), geometry);
//
// Profiles: A over [x_left, x_outlet_left] and B over [x_outlet_right,
// x_right] from the material in the box (in_box_mask: including the grains
// above the outlet whose outlines reach over the outlet edges), heights above
// y_floor; C over [collect_left, collect_right] from the grains labelled C,
// heights above y_collect; the outline over the outlet is kept for the CSV.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "analysis/contacts.h"
#include "analysis/histogram.h"
#include "analysis/inputs.h"
#include "analysis/outflow.h"
#include "analysis/output.h"
#include "analysis/persistence.h"
#include "analysis/profile.h"
#include "analysis/raggedness.h"

namespace polygran::analysis {

struct CraterAnalysisOptions {
  double diameter = 0.0;          // d (m); <= 0: mean_diameter(grains)
  double bin_width_d = 0.5;       // requested outline bin width, in d (< 1: narrower than a grain)
  double floor_threshold_d = 0.0; // height (in d) up to which a bin is bare floor
  double fit_margin = 0.1;        // see SlopeOptions
  double max_speed = 0.0;         // m/s; > 0 (with velocities): faster grains are in no region
  // `contacts` are all of the state's contacts (a run's), so the outlines can
  // be the heaps': a grain that touches nothing (walls included) is in flight
  // and raises no bin; it keeps its region and counts in the contact numbers
  // (z = 0, as a rattler). So does a cluster of C grains that touches no wall
  // (a clump falling through the outlet). A cluster of C grains held by a
  // wall but not resting on the collecting floor (glued in the outlet slot or
  // under the box floor) is in no region. Off: bare outlines and positional
  // regions.
  bool contacts_complete = false;
  bool hann_window = false;       // raggedness spectrum window
  SlopeReference slope_reference = SlopeReference::equal_area;  // the raggedness residual's line
  int histogram_bins = 40;        // contact length / overlap area histograms
  bool wall_contacts_in_length_statistics = false;
  bool wall_contacts_in_coordination = true;
};

struct CraterMeasurements {
  CraterGeometry geometry;
  double diameter = 0.0;        // d (m)
  double floor_threshold = 0.0; // m: the height up to which a bin is bare floor
  std::vector<int> labels;      // region of each particle (Region)
  HeightProfile profile_A, profile_outlet, profile_B, profile_C;
  SlopeMeasurement slope_A, slope_B;
  HeapMeasurement heap_C;
  PowerSpectrum spectrum_A, spectrum_B, spectrum_AB;  // spectrum_AB: averaged (Fig. 10)
  ContactStatistics contacts;       // over the particles of A + B + C
  CoordinationStatistics coordination;
};

CraterMeasurements measure_crater(const GrainsView& grains, Span<ContactSample> contacts,
                                  const CraterGeometry& geometry,
                                  const CraterAnalysisOptions& options = CraterAnalysisOptions());

// The outflow series and what is derived from it.
struct OutflowSeries {
  std::vector<double> t;        // s
  std::vector<double> below;    // count_below_floor
  std::vector<double> above;    // count_above_outlet (may be empty)
};

struct OutflowMeasurements {
  RateFit rate;
  FlowStop stop;
};

// The flow stop is looked for, and the rate fitted, over the samples up to
// `regime_end` (s): the time the law changed (k_coh set to 0 on a clog the
// protocol detected), after which the flow is another regime. The rate is
// fitted up to the first stop too.
OutflowMeasurements measure_outflow(const OutflowSeries& series,
                                    const ClogCriteria& criteria = ClogCriteria(),
                                    double lo_fraction = 0.2, double hi_fraction = 0.8,
                                    double regime_end = std::numeric_limits<double>::infinity());

// Every scalar as a named metric with its unit (the content of metrics.json).
// The persistence and outflow metrics are added when given.
MetricList crater_metrics(const CraterMeasurements& m, const PersistenceResult* persistence = nullptr,
                          const OutflowMeasurements* outflow = nullptr);
// The outflow's metrics, as crater_metrics adds them.
MetricList outflow_metrics(const OutflowMeasurements& outflow);

// Sets to null every metric of crater_metrics that describes the measured
// state (regions, heaps, raggedness, contacts, persistence), keeping the
// analysis settings (particle_diameter, bin widths, floor_threshold) and the
// outflow's metrics: for a state reached under another law than the run was
// configured with (k_coh set to 0 by the protocol's unclogging test), whose
// heaps and contacts are not those of the configured k_coh.
void null_state_metrics(MetricList& metrics);

// The heaps (slopes A and B, heap C, their spectra) exist once the stopper
// is removed and grains have left the box (run/analyze.h, heaps_exist):
// before, the outlines are the flat top of the filling, to which Eq. 0.2
// gives some 67 deg. Resets them to "not measured" in `m` (a state without
// heaps), so that their metrics are null and spectrum.csv has no modes; the
// outlines (profile.csv) and the contact statistics stay.
void clear_heaps(CraterMeasurements& m);

// CSV tables.
// profile.csv: region (1 A, 2 B, 3 C, 0 over the outlet), bin, x_lo[m],
//   x_hi[m], x_centre[m], top[m] (nan: empty bin), height[d].
std::vector<CsvColumn> profile_table(const CraterMeasurements& m);
// spectrum.csv: mode, wavenumber[1/l], power_A[d^2], power_B[d^2],
//   power_AB[d^2] (nan where a spectrum has no such mode).
std::vector<CsvColumn> spectrum_table(const CraterMeasurements& m);
// A histogram: bin_lo[unit], bin_hi[unit], count, density[1/unit].
std::vector<CsvColumn> histogram_table(const Histogram& h, const std::string& unit);
// contacts_per_particle.csv: z, count_A, count_B, count_C, count_ABC, fraction_ABC.
std::vector<CsvColumn> coordination_table(const CoordinationStatistics& c);

// Writes into `dir` (which must exist): metrics.json, profile.csv,
// spectrum.csv, contact_length_histogram.csv, overlap_area_histogram.csv,
// contacts_per_particle.csv, and outflow.csv (t[s], below, above) if series
// is given.
void write_crater_outputs(const std::string& dir, const CraterMeasurements& m,
                          const PersistenceResult* persistence = nullptr,
                          const OutflowMeasurements* outflow = nullptr,
                          const OutflowSeries* series = nullptr);

}  // namespace polygran::analysis
