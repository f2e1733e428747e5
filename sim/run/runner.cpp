#include "run/runner.h"

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <nlohmann/json.hpp>

#include "io/atomic_file.h"
#include "io/checkpoint.h"
#include "io/interrupt.h"
#include "analysis/crater.h"
#include "run/analyze.h"
#include "geometry/polygon.h"
#include "scenes/filling.h"

namespace polygran {

namespace fs = std::filesystem;

namespace {

// The experiment ends itself at run.max_time, at its first look at or after
// it; a run that reaches this time has passed that look by more than a step
// (the guard of Run::advance, which only bounds a protocol that would not end).
double hard_stop_time(const Config& c, double dt) {
  return c.real("run.max_time") + c.real("protocol.check_interval") + 2.0 * dt;
}

// A folder a start left when it was killed between its first frame and its
// first checkpoint: series.pvd listing frame 0 alone, no checkpoint, no
// analysis. Anything else without a checkpoint (a series of more frames, a
// checkpoint deleted or not copied) is not to be replaced or restarted.
bool killed_start(const fs::path& run_dir) {
  if (fs::exists(run_dir / "checkpoint.pgc") || !fs::exists(run_dir / "series.pvd")) return false;
  if (fs::exists(run_dir / "metrics.json")) return false;
  try {
    return read_pvd(run_dir / "series.pvd").size() <= 3;  // three parts per frame
  } catch (const std::exception&) {
    return false;  // an unreadable series is not a start's
  }
}

std::string file_contents(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": cannot read it");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::unique_ptr<Experiment> make_experiment(const Config& c, const std::optional<CraterScene>& crater) {
  if (crater) return std::make_unique<CraterExperiment>(*crater, c.draining());
  return std::make_unique<SettlingExperiment>(c.real("protocol.check_interval"),
                                              c.real("protocol.rest_kinetic_energy"),
                                              c.real("protocol.static_hold"), c.real("run.max_time"));
}

nlohmann::json crater_json(const CraterScene& s) {
  const auto& g = s.geometry;
  return {{"x_left", g.x_left}, {"x_right", g.x_right}, {"y_floor", g.y_floor},
          {"x_outlet_left", g.x_outlet_left}, {"x_outlet_right", g.x_outlet_right},
          {"y_collect", g.y_collect}, {"x_collect_left", g.x_collect_left},
          {"x_collect_right", g.x_collect_right}, {"stopper", s.stopper},
          {"diameter", s.diameter}, {"particle_count", s.particle_count}};
}

CraterScene crater_from_json(const nlohmann::json& j) {
  CraterScene s;
  auto& g = s.geometry;
  g.x_left = j.at("x_left");
  g.x_right = j.at("x_right");
  g.y_floor = j.at("y_floor");
  g.x_outlet_left = j.at("x_outlet_left");
  g.x_outlet_right = j.at("x_outlet_right");
  g.y_collect = j.at("y_collect");
  g.x_collect_left = j.at("x_collect_left");
  g.x_collect_right = j.at("x_collect_right");
  s.stopper = j.at("stopper");
  s.diameter = j.at("diameter");
  s.particle_count = j.at("particle_count");
  return s;
}

VtkSeriesOptions series_options(const Config& c) {
  VtkSeriesOptions o;
  const int level = static_cast<int>(c.integer("output.compression_level"));
  o.run_length = level == 0;
  o.compression_level = std::max(1, level);
  return o;
}

}  // namespace

std::optional<CraterScene> build_scene(const Config& c, World& world) {
  SceneRng rng(static_cast<std::uint64_t>(c.integer("run.seed")));
  const std::string scene = c.text("run.scene");
  try {
    if (scene == "crater") return build_crater(world, c.crater(), rng);
    if (scene == "hopper") return build_hopper(world, c.hopper(), rng);
    const ParticleSpec spec = c.particle_spec();
    if (scene == "pile") {
      const double d = 2.0 * spec.radius, width = c.real("pile.width") * d, t = 2.0 * d;
      const int rows = static_cast<int>(c.integer("pile.rows"));
      const double height = (rows * 2.1 * max_radius(spec)) + 5.0 * d;
      world.add_wall("floor", rectangle(-t, -t, width + t, 0.0));
      world.add_wall("left wall", rectangle(-t, 0.0, 0.0, height));
      world.add_wall("right wall", rectangle(width, 0.0, width + t, height));
      fill_rows(world, spec, FillRegion{0.0, width, 0.0, rows, static_cast<int>(c.integer("pile.rows_per_layer"))},
                rng);
      return std::nullopt;
    }
    for (std::size_t k = 0; k < c.free_walls.size(); ++k) {
      const FreeBody& b = c.free_walls[k];
      world.add_wall(b.name.empty() ? "wall " + std::to_string(k) : b.name, b.corners);
    }
    for (const FreeBody& b : c.free_particles)
      world.add_particle(b.corners, b.density > 0 ? b.density : spec.density, b.velocity,
                         b.angular_velocity, b.layer);
    return std::nullopt;
  } catch (const std::invalid_argument& e) {
    throw ConfigError(c.source + ": " + e.what());
  } catch (const std::length_error& e) {
    // Too many particles: name the keys that set the scene's size.
    const std::map<std::string, std::vector<std::string>> size_keys = {
        {"crater", {"crater.box_width", "crater.fill_height"}},
        {"hopper", {"hopper.fill_height", "hopper.wall_angle"}},
        {"pile", {"pile.width", "pile.rows"}}};
    std::string keys;
    if (const auto it = size_keys.find(scene); it != size_keys.end())
      for (const std::string& k : it->second)
        keys += (keys.empty() ? " (" : ", ") + k + " = " + value_text(c.values.at(k)) + " at " + c.where(k);
    throw ConfigError(c.source + ": " + e.what() + (keys.empty() ? "" : keys + ")"));
  }
}

Run Run::prepare(const Config& config, const fs::path& run_dir) {
  Run r;
  r.config_ = config;
  r.run_dir_ = run_dir;
  r.world_ = std::make_unique<World>(config.world_settings());
  r.crater_ = build_scene(config, *r.world_);
  // An impossible start (bodies placed overlapping too deeply) is the
  // configuration's fault, found before any file is written.
  try {
    r.world_->compute_forces();
  } catch (const SimulationError& e) {
    throw ConfigError(config.source + ": the scene cannot start: " + e.what() +
                      (config.text("run.scene") == "free"
                           ? " (particle k is the k+1-th [[free.particle]] table, wall w the w+1-th [[free.wall]])"
                           : ""));
  }
  r.experiment_ = make_experiment(config, r.crater_);
  return r;
}

void Run::check_startable(const Config& config) { prepare(config, fs::path()); }

Run Run::start(const Config& config, const fs::path& run_dir) {
  // Before any file: a Ctrl-C from here on leaves a run that resumes.
  install_interrupt_handlers();
  Run r = prepare(config, run_dir);
  // A start that was killed between its first frame and its first
  // checkpoint (a fraction of a second) left what nothing can resume: this
  // start replaces it. Any other series is a run's.
  if (fs::exists(run_dir / "checkpoint.pgc"))
    throw ConfigError(run_dir.string() +
                      ": this folder already holds a run; choose another output folder or "
                      "continue it with 'polygran resume " + run_dir.string() + "'");
  if (fs::exists(run_dir / "series.pvd") && !killed_start(run_dir))
    throw ConfigError(run_dir.string() +
                      ": this folder holds a run's series.pvd (more than its first frame, or an analysis) but no "
                      "checkpoint.pgc; expected an empty folder or a start stopped before its first "
                      "checkpoint. Choose another output folder, or remove this one");
  const bool folder_existed = fs::exists(run_dir), frames_existed = fs::exists(run_dir / "frames");
  const bool config_existed = fs::exists(run_dir / "config.toml");
  // The user's own file may be that config.toml (run DIR/config.toml --out
  // DIR): a failed start puts it back as it was.
  const std::string config_before = config_existed ? file_contents(run_dir / "config.toml") : std::string();
  fs::create_directories(run_dir);
  try {
    write_file_atomically(run_dir / "config.toml", to_toml(config));
    r.series_ = std::make_unique<VtkSeries>(VtkSeries::create(run_dir, series_options(config)));
    r.write_frame();
    // The initial state: a run killed or failing before its first periodic
    // checkpoint can still be resumed (or analysed) instead of leaving a
    // folder that neither `resume` nor a new `run` accepts.
    r.write_checkpoint();
  } catch (...) {
    // A start that cannot write its files leaves nothing of them behind.
    std::error_code ignored;
    if (!folder_existed) {
      fs::remove_all(run_dir, ignored);
    } else {
      // Only the files this start wrote (checkpoint.pgc did not exist, or
      // it would have refused the folder; a series.pvd was one without a
      // checkpoint, which nothing could resume).
      std::vector<fs::path> written = {run_dir / "series.pvd", run_dir / "checkpoint.pgc"};
      if (!config_existed) written.push_back(run_dir / "config.toml");
      for (const fs::path& f : written)
        if (fs::is_regular_file(f, ignored)) fs::remove(f, ignored);
      if (config_existed) {
        try {
          write_file_atomically(run_dir / "config.toml", config_before);
        } catch (const std::exception&) {
          // The start's own error is the one to report; the folder could not
          // be written to either way.
        }
      }
      if (!frames_existed) fs::remove_all(run_dir / "frames", ignored);
    }
    throw;
  }
  return r;
}

namespace {

// The keys of config.toml that may change between the start of a run and its
// resumption: how long it goes on, how many threads, what it writes. Every
// other key shaped the state in the checkpoint (the law, the time step, the
// scene, the protocol), and a config.toml that says otherwise would describe a
// run that was not made.
bool may_change_on_resume(const std::string& key) {
  return key == "run.max_time" || key == "run.threads" || key.rfind("output.", 0) == 0 ||
         key.rfind("analysis.", 0) == 0;
}

// The [[free.*]] bodies of a configuration as its config.toml lists them.
std::string free_bodies_of(const Config& c) {
  const std::string text = to_toml(c);
  const auto at = text.find("\n[[free.");
  return at == std::string::npos ? std::string() : text.substr(at);
}

// The keys of `now` (other than those `skip` names) whose value differs from
// `saved`'s, one line each, and a line if the free bodies differ.
template <typename Skip>
std::string differing_keys(const Config& saved, const Config& now, Skip skip) {
  std::string changed;
  if (free_bodies_of(saved) != free_bodies_of(now))
    changed += "\n  the [[free.particle]] / [[free.wall]] bodies differ from those the run was started with";
  for (const auto& [key, value] : now.values) {
    if (skip(key)) continue;
    const auto it = saved.values.find(key);
    if (it == saved.values.end() || it->second == value) continue;
    changed += "\n  " + key + " = " + value_text(value) + ", the run was started with " + value_text(it->second);
  }
  return changed;
}

void check_unchanged(const std::string& saved_toml, const Config& now, const fs::path& run_dir) {
  const Config saved = parse_config(saved_toml, (run_dir / "checkpoint.pgc").string());
  const std::string changed = differing_keys(saved, now, may_change_on_resume);
  if (changed.empty()) return;
  throw ConfigError((run_dir / "config.toml").string() + ": keys differ from the run's start:" + changed +
                    "\nexpected them unchanged (only run.max_time, run.threads, output.* and analysis.* may "
                    "change on resume); restore them, or start a new run with the new values");
}

}  // namespace

Run Run::resume(const fs::path& run_dir) { return load(run_dir, false); }

void Run::check_made_with(const Config& config, const fs::path& run_dir) {
  const Config made = load_config((run_dir / "config.toml").string());
  const std::string changed = differing_keys(made, config, [](const std::string& key) {
    return key != "run.max_time" && may_change_on_resume(key);
  });
  if (changed.empty()) return;
  throw ConfigError(run_dir.string() + ": holds a run made with other settings:" + changed +
                    "\nexpected the settings asked for now (all but run.threads, output.* and analysis.*); remove "
                    "the folder, or choose another output folder");
}

Run Run::open(const fs::path& run_dir) { return load(run_dir, true); }

Run Run::load(const fs::path& run_dir, bool for_reading) {
  Run r;
  r.run_dir_ = run_dir;
  r.config_ = load_config((run_dir / "config.toml").string());
  r.world_ = std::make_unique<World>(r.config_.world_settings());
  if (killed_start(run_dir))
    throw CheckpointError((run_dir / "checkpoint.pgc").string() +
                          ": missing: the run was stopped during its start, before its first checkpoint; "
                          "expected a run that got that far. Start it again with 'polygran run " +
                          (run_dir / "config.toml").string() + " --out " + run_dir.string() + "'");
  const std::string state = load_checkpoint(run_dir / "checkpoint.pgc", *r.world_);
  nlohmann::json j;
  int frames = 0;
  try {
    j = nlohmann::json::parse(state);
    if (j.contains("config")) check_unchanged(j.at("config").get<std::string>(), r.config_, run_dir);
    if (j.contains("crater")) r.crater_ = crater_from_json(j.at("crater"));
    r.experiment_ = make_experiment(r.config_, r.crater_);
    r.experiment_->restore_state(j.at("experiment").get<std::string>());
    r.next_frame_time_ = j.at("next_frame_time").get<double>();
    frames = j.at("frames").get<int>();
  } catch (const nlohmann::json::exception& e) {
    throw CheckpointError((run_dir / "checkpoint.pgc").string() +
                          ": the run state is not what this version writes (" + e.what() + ")");
  }
  // A run cannot go back. One past its limit but before the look that ends
  // it (looks come every protocol.check_interval) steps on to that look, as
  // the uninterrupted run does; one past even that would take no step and
  // end on a state it has not evaluated.
  const double max_time = r.config_.real("run.max_time"), t = r.world_->time();
  if (!for_reading && !r.experiment_->done() && t >= hard_stop_time(r.config_, r.world_->settings().dt)) {
    std::ostringstream m;
    m << (run_dir / "config.toml").string() << ": run.max_time = " << max_time
      << " s is below the time the run has reached, t = " << t
      << " s, by more than a protocol.check_interval; expected a limit the run has not passed (it continues "
         "from t), or a new run with the shorter limit";
    throw ConfigError(m.str());
  }
  const VtkSeriesOptions options = series_options(r.config_);
  r.series_ = std::make_unique<VtkSeries>(
      for_reading ? VtkSeries::open(run_dir, options)
                  : VtkSeries::resume(run_dir, frames, options));
  return r;
}

std::string Run::run_state() const {
  nlohmann::json j;
  // What the run was started with (see check_unchanged), run.threads at its
  // default (any thread count is consistent with every other key): the same
  // run gives the same checkpoint with any number of threads.
  Config started = config_;
  for (const KeySpec& k : config_keys())
    if (k.key == "run.threads") started.values[k.key] = k.default_value;
  j["config"] = to_toml(started);
  j["experiment"] = experiment_->state_json();
  j["next_frame_time"] = next_frame_time_;
  j["frames"] = series_->frame_count();
  if (crater_) j["crater"] = crater_json(*crater_);
  return j.dump();
}

void Run::write_checkpoint() const {
  polygran::write_checkpoint(checkpoint_path(), *world_, run_state());
}

void Run::write_frame() {
  // A change between steps (the stopper removed, k_coh set to 0) leaves the
  // contacts of the last evaluation, made before it. The next step would
  // evaluate them again first (dt = 0: nothing loaded, the same result); the
  // frame does it now, so that it shows the contacts of the state it shows.
  if (!world_->forces_valid()) {
    world_->record_contact_details(true);
    world_->compute_forces();
  }
  series_->write_frame(*world_);
  const double interval = config_.real("output.frame_interval");
  // Frames sit on the grid k * interval of simulated time.
  next_frame_time_ = next_grid_time(world_->time(), interval);
}

Run::Stop Run::advance(const ProgressCallback& progress) {
  if (series_->read_only())
    throw std::logic_error(run_dir_.string() + ": this run was opened for reading (Run::open); "
                           "expected Run::start or Run::resume to advance it");
  using clock = std::chrono::steady_clock;
  install_interrupt_handlers();
  const double checkpoint_every = config_.real("output.checkpoint_interval");
  const double progress_every = config_.real("output.progress_interval");
  const double max_time = config_.real("run.max_time");
  const double dt = world_->settings().dt;
  auto last_checkpoint = clock::now(), last_report = clock::now();
  std::int64_t steps_at_report = world_->step_count();
  World& w = *world_;
  const double hard_stop = hard_stop_time(config_, dt);
  auto frame_due = [&](double t) { return reached(t, next_frame_time_, dt); };
  while (!experiment_->done() && w.time() < hard_stop) {
    // The contacts' details only for the steps that are written: a frame's,
    // and those after which the experiment looks and may end, or the guard
    // stops the run (the final frame). World::step advances its clock by
    // time() + dt, the same sum as `next`.
    const double next = w.time() + dt;
    w.record_contact_details(frame_due(next) || experiment_->looks_at(next, dt) || next >= hard_stop);
    w.step();
    experiment_->after_step(w);
    if (experiment_->done()) break;  // the last frame, with the regions, is written below
    if (frame_due(w.time())) write_frame();
    if (interrupt_requested()) {  // the flag stays set: a sweep's other runs stop too
      write_checkpoint();
      return Stop::interrupted;
    }
    if ((w.step_count() & 63) != 0) continue;
    const auto now = clock::now();
    if (std::chrono::duration<double>(now - last_checkpoint).count() >= checkpoint_every) {
      write_checkpoint();
      last_checkpoint = now;
    }
    const double since_report = std::chrono::duration<double>(now - last_report).count();
    if (progress && since_report >= progress_every) {
      Progress p;
      p.time = w.time();
      p.max_time = max_time;
      p.step = w.step_count();
      p.steps_per_second = (w.step_count() - steps_at_report) / since_report;
      p.eta_seconds = p.steps_per_second > 0 ? (max_time - w.time()) / dt / p.steps_per_second : -1.0;
      p.particles = w.particles().size();
      p.remaining = experiment_->remaining();
      p.frames = series_->frame_count();
      p.status = experiment_->status();
      progress(p);
      last_report = now;
      steps_at_report = w.step_count();
    }
  }
  // The final frame carries the analysis' region of every particle (A, B, C
  // or none) for the crater, so that ParaView can colour by it.
  if (series_->frame_times().empty() || series_->frame_times().back() < w.time()) {
    FrameExtras extras;
    std::vector<std::int32_t> regions;
    if (crater_ && config_.text("run.scene") == "crater") {
      const analysis::CraterMeasurements m = measure_run_crater(*this);  // the regions of metrics.json
      regions.assign(m.labels.begin(), m.labels.end());
      extras.particle_arrays.push_back(ExtraArray::of("region", regions));
    }
    series_->write_frame(w, extras);
  }
  write_checkpoint();
  return Stop::finished;
}

}  // namespace polygran
