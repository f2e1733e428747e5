// The measurements of a run's current state, written into its folder:
// metrics.json (every scalar with its unit) and the CSV tables of
// sim/analysis (profiles, spectra, distributions, outflow).
#pragma once


#include "analysis/crater.h"
#include "run/runner.h"

namespace polygran {

// Measures the state of `run` now (normally its final state) and writes the
// files into run.run_dir(). Returns the metrics written to metrics.json.
analysis::MetricList analyze_run(const Run& run);

// Measures frame `frame` of the run's VTK series (read back from its .vtp
// files) with the run's crater geometry and writes metrics.json and the CSV
// tables into run_dir/analysis_frame_NNNNNN/. Returns the metrics.
analysis::MetricList analyze_frame(const Run& run, int frame);

// The crater measurements of a run's current state, as analyze_run makes
// them: every contact known, the bins of its [analysis] keys (also used for
// the final frame's regions and by the figures).
analysis::CraterMeasurements measure_run_crater(const Run& run);

// The same measurements of frame `frame` of the run's series, read back from
// its .vtp files (which list every contact of that step). Throws
// std::runtime_error if the run is not a crater or the frame cannot be read.
analysis::CraterMeasurements measure_frame_crater(const Run& run, int frame);

// Whether the crater has heaps at time t (s): the stopper was removed before
// t (the state at the look that removes it is still the filling's) and some
// grain had left the box by t (an outlet that clogged at once leaves the
// filling's outlines). Before, the heap measurements above are cleared
// (docs/metrics.md).
bool heaps_exist(const Run& run, double t);

}  // namespace polygran
