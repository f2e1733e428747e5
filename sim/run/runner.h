// A run: a configured experiment advanced step by step, written as a VTK
// time series, checkpointed, interruptible and resumable.
//
//   Run run = Run::start(config, "runs/demo");   // or Run::resume("runs/demo")
//   if (run.advance(print_progress) == Run::Stop::finished) run.analyze();
//
// The run folder's layout is docs/output-format.md. A new run refuses a folder
// that already holds one; a rejected configuration writes nothing.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "core/world.h"
#include "io/vtk_series.h"
#include "run/config.h"
#include "run/experiment.h"

namespace polygran {

struct Progress {
  double time = 0.0, max_time = 0.0;  // simulated, s
  std::int64_t step = 0;
  double steps_per_second = 0.0;      // wall-clock rate since the last report
  double eta_seconds = -1.0;          // wall-clock estimate to max_time (upper bound)
  int particles = 0;
  int remaining = -1;                 // particles over the outlet (crater), or -1
  int frames = 0;
  std::string status;
};

using ProgressCallback = std::function<void(const Progress&)>;

// Builds the scene of a configuration into `world`. Throws ConfigError for an
// impossible scene (naming the key). Returns the crater scene for craters.
std::optional<CraterScene> build_scene(const Config& config, World& world);

class Run {
 public:
  enum class Stop { finished, interrupted };

  // Installs the interrupt handlers, validates and builds the scene, then
  // creates the run folder and writes config.toml, frame 0 and the checkpoint
  // of the initial state.
  static Run start(const Config& config, const std::filesystem::path& run_dir);
  // Continues from run_dir/checkpoint.pgc with run_dir/config.toml.
  static Run resume(const std::filesystem::path& run_dir);
  // Throws ConfigError, naming the keys and both values, unless the run in
  // run_dir was made with `config` in every key but run.threads and output.*
  // (a sweep run again continues or keeps only its own runs).
  static void check_made_with(const Config& config, const std::filesystem::path& run_dir);
  // Throws ConfigError where start would, before its first file: builds the
  // scene and evaluates its first forces, then discards them (a sweep checks
  // every value so before its first run).
  static void check_startable(const Config& config);
  // The same state, for reading (analyze, render): the series as it lies on
  // disk, every listed frame kept (resume drops the frames written after the
  // checkpoint, which a killed run may have). Such a run cannot advance.
  static Run open(const std::filesystem::path& run_dir);

  // Steps until the experiment is done (Stop::finished; a last frame and a
  // checkpoint are written) or SIGINT/SIGTERM arrives (Stop::interrupted,
  // after a checkpoint). Installs the interrupt handlers.
  Stop advance(const ProgressCallback& progress = nullptr);

  World& world() { return *world_; }
  const World& world() const { return *world_; }
  const Config& config() const { return config_; }
  const Experiment& experiment() const { return *experiment_; }
  const std::optional<CraterScene>& crater() const { return crater_; }
  const std::filesystem::path& run_dir() const { return run_dir_; }
  const VtkSeries& series() const { return *series_; }
  std::filesystem::path checkpoint_path() const { return run_dir_ / "checkpoint.pgc"; }

  void write_checkpoint() const;

 private:
  Run() = default;
  static Run load(const std::filesystem::path& run_dir, bool for_reading);
  // start's work before any file: the scene, its first forces, the experiment.
  static Run prepare(const Config& config, const std::filesystem::path& run_dir);
  std::string run_state() const;
  void write_frame();

  Config config_;
  std::filesystem::path run_dir_;
  std::unique_ptr<World> world_;
  std::unique_ptr<Experiment> experiment_;
  std::optional<CraterScene> crater_;
  std::unique_ptr<VtkSeries> series_;
  double next_frame_time_ = 0.0;
};

}  // namespace polygran
