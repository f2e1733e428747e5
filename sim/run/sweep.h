// A sweep: the same configuration over a list of values of one key, each run
// in its own folder, and one table (sweep.csv) collecting every run's metrics.
//
// Runs go side by side, one thread each, up to `parallel_runs` at once: for
// the crater's few thousand particles, independent runs scale better than
// threads inside one run (docs/performance.md). An interrupted sweep is
// continued by running the same command again: finished runs (with a
// metrics.json) are kept, interrupted ones resume from their checkpoints.
#pragma once

#include <cmath>
#include <exception>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "run/config.h"
#include "run/runner.h"

namespace polygran {

struct SweepSpec {
  std::string key;
  std::vector<std::string> values;  // TOML values as written on the command line, without spaces around them
};

// Parses "key=v1,v2,..." (validated against the registry when the configs are
// built). Spaces around a value are not part of it ("0, 1" is "0,1": the same
// folders and rows); an empty value (0,,1 or 0,1,) is refused, by position.
SweepSpec parse_vary(const std::string& argument);

struct SweepRun {
  std::string value;   // as given to --vary
  double number = NAN;  // the value read: a number's, a flag's 0 / 1, a text key's nan
  std::filesystem::path dir;
  bool finished = false;
  std::string status;
};

struct SweepResult {
  std::vector<SweepRun> runs;
  std::filesystem::path table;  // out/sweep.csv
  bool interrupted = false;
  bool figures = true;  // output.figures of some run: the sweep's plots are wanted
  // The first run's failure, if any run failed: the table and the plots hold
  // the others; the caller reports it (and exits with its code).
  std::exception_ptr failure;
};

using SweepLog = std::function<void(const std::string&)>;
// A run's progress, as Run::advance reports it, with the run's folder. Called
// by one run at a time.
using SweepProgress = std::function<void(const std::filesystem::path& run_dir, const Progress&)>;

// Validates every configuration first (nothing is written if one is
// rejected), then runs them and writes out/sweep.csv; a run that fails is
// noted in the result, not thrown (the table holds the others). A run folder already
// there (the sweep run again) must hold a run made with the same settings
// (else ConfigError): it is continued, or kept if it had finished. A sweep
// that would leave out a run already in `out` (one of another key, or a value
// not asked for now), whose table and plots would replace those of the runs
// there, is refused (ConfigError) before anything is written.
SweepResult run_sweep(const std::string& config_path, const std::vector<std::string>& overrides,
                      const SweepSpec& spec, const std::filesystem::path& out, int parallel_runs,
                      const SweepLog& log, const SweepProgress& progress = nullptr);

// The folder name of one run of a sweep: key=value with '/' made safe.
std::string sweep_run_name(const std::string& key, const std::string& value);

// Collects the metrics.json files of the runs into one CSV table at `table`:
// columns `key` (key=value), `run` (its folder), `value` (the varied value as
// a number, with the key's unit; a flag as 0/1, a text key nan), `status`
// (finished, failed, interrupted or not started), then every metric name (numbers; booleans as 0/1;
// null as nan) in the order of the first run that has them.
void write_sweep_table(const std::filesystem::path& table, const std::string& key,
                       const std::vector<SweepRun>& runs);

}  // namespace polygran
