// polygran: the command line.
//
//   polygran run CONFIG [--out DIR] [--set key=value ...]
//   polygran resume DIR
//   polygran keys [--markdown]
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <sstream>
#include <thread>

#include "exit_codes.h"
#include "io/checkpoint.h"
#include "io/interrupt.h"
#ifdef POLYGRAN_WITH_VIS
#include "figures.h"
#include "vis/plots.h"
#endif
#include "run/analyze.h"
#include "run/config.h"
#include "run/runner.h"
#include "run/sweep.h"

namespace fs = std::filesystem;
using namespace polygran;
using namespace polygran::app;

namespace {

std::string format_duration(double s) {
  char buf[64];
  if (s < 0) return "?";
  if (s < 120) std::snprintf(buf, sizeof buf, "%.0f s", s);
  else if (s < 7200) std::snprintf(buf, sizeof buf, "%.0f min", s / 60);
  else std::snprintf(buf, sizeof buf, "%.1f h", s / 3600);
  return buf;
}

// Decimals of t and max_time in the progress line, the same for both: 4, or
// more to show 3 significant digits of max_time (0.00400, not 0.00).
int progress_decimals(double max_time) {
  if (!(max_time > 0) || !std::isfinite(max_time)) return 4;
  return std::clamp(2 - static_cast<int>(std::floor(std::log10(max_time))), 4, 15);
}

std::string progress_line(const Progress& p) {
  const int decimals = progress_decimals(p.max_time);
  char line[320];
  std::snprintf(line, sizeof line,
                "t = %.*f / %.*f s  step %lld  %.0f steps/s  %d particles%s  frames %d  %s  (at most %s left)",
                decimals, p.time, decimals, p.max_time, static_cast<long long>(p.step), p.steps_per_second,
                p.particles,
                p.remaining >= 0 ? (", " + std::to_string(p.remaining) + " over the outlet").c_str() : "",
                p.frames, p.status.c_str(), format_duration(p.eta_seconds).c_str());
  return line;
}

// A live line on a terminal; plain log lines otherwise (batch jobs, CI).
ProgressCallback progress_printer() {
  const bool tty = isatty(fileno(stderr));
  return [tty](const Progress& p) {
    const std::string line = progress_line(p);
    if (tty) std::fprintf(stderr, "\r\033[K%s", line.c_str());
    else std::fprintf(stderr, "%s\n", line.c_str());
    std::fflush(stderr);
  };
}

void print_headline_metrics(const analysis::MetricList& metrics) {
  for (const analysis::Metric& m : metrics) {
    static const char* headline[] = {"angle_of_repose_A", "angle_of_repose_B", "angle_of_repose_C",
                                     "contact_length_mean", "contacts_per_particle_ABC",
                                     "contact_persistence_all", "contact_persistence_C", "contact_persistence_particles_C",
                                     "outflow_rate", "clog_detected"};
    for (const char* h : headline) {
      if (m.name != h) continue;
      // Four significant digits here; metrics.json keeps every digit.
      char text[64];
      if (m.value.is_number()) std::snprintf(text, sizeof text, "%.4g", m.value.get<double>());
      else std::snprintf(text, sizeof text, "%s", m.value.is_null() ? "null (not measured)" : m.value.dump().c_str());
      const bool unit = m.value.is_number() && m.unit != "1";
      std::cout << "    " << m.name << " = " << text << (unit ? " " + m.unit : "") << "\n";
    }
  }
}

int finish(Run& run, Run::Stop stop) {
  if (isatty(fileno(stderr))) std::fprintf(stderr, "\n");
  const fs::path dir = run.run_dir();
  if (stop == Run::Stop::interrupted) {
    std::cout << "interrupted at t = " << run.world().time() << " s; checkpoint written to "
              << run.checkpoint_path().string() << "\ncontinue with: polygran resume " << dir.string() << "\n";
    return kInterrupted;
  }
  std::cout << "finished at t = " << run.world().time() << " s: " << run.experiment().status() << "\n"
            << "  time series: " << (dir / "series.pvd").string() << " (" << run.series().frame_count()
            << " frames)\n"
            << "  checkpoint:  " << run.checkpoint_path().string() << "\n";
  if (run.config().boolean("output.analysis")) {
    if (interrupt_requested()) throw Interrupted("the analysis was about to start");
    const analysis::MetricList metrics = analyze_run(run);
    std::cout << "  metrics:     " << (dir / "metrics.json").string() << "\n";
    print_headline_metrics(metrics);
  }
#ifdef POLYGRAN_WITH_VIS
  if (run.config().boolean("output.figures")) {
    // (Without figures a Ctrl-C during the analysis leaves nothing undone.)
    if (interrupt_requested()) throw Interrupted("the figures were about to be drawn");
    const auto files = app::render_run_figures(dir, app::FigureRequest());
    std::cout << "  figures:     " << (dir / "figures").string() << " (" << files.size() << " images)\n";
  }
#endif
  return kSuccess;
}

}  // namespace

int main(int argc, char** argv) {
  // Every line out at once: a batch job's log keeps what was printed even if
  // the process is killed (a second Ctrl-C).
  std::cout << std::unitbuf;
  CLI::App app{"polygran: 2D DEM of cohesive polygonal particles (Matuttis & Schinner)"};
  app.require_subcommand(1);

  std::string config_path, out_dir;
  std::vector<std::string> sets;
  CLI::App* run = app.add_subcommand("run", "Simulate a configuration, then analyse and render it");
  run->add_option("config", config_path, "Configuration file (TOML)")->required()->check(CLI::ExistingFile);
  // An empty --out would fall back to the default folder unseen.
  const CLI::Validator non_empty(
      [](std::string& s) { return s.empty() ? std::string("expected a folder, found an empty name") : std::string(); },
      "FOLDER");
  run->add_option("--out", out_dir, "Run folder (default: runs/<config name>)")->check(non_empty);
  // One value per --set or --vary: a list option would otherwise take the
  // configuration file after it (run --set law.k_coh=0 demo.toml) as a value.
  run->add_option("--set", sets, "Override a key: --set law.k_coh=2e5 (repeatable)")->allow_extra_args(false);

  std::string resume_dir;
  CLI::App* resume = app.add_subcommand("resume", "Continue an interrupted run from its checkpoint");
  resume->add_option("dir", resume_dir, "Run folder")->required()->check(CLI::ExistingDirectory);

  std::string sweep_config, sweep_out;
  std::vector<std::string> varies, sweep_sets;
  int parallel_runs = 0;
  CLI::App* sweep = app.add_subcommand("sweep", "One run per value of a key, and one table of all metrics");
  sweep->add_option("config", sweep_config, "Configuration file (TOML)")->required()->check(CLI::ExistingFile);
  // Taken as a list so that a second --vary is refused by name (CLI11 says
  // only "At Most 1 required but received 2").
  sweep->add_option("--vary", varies, "key=v1,v2,... (one key per sweep), e.g. law.k_coh=0,1e5,2e5")
      ->required()
      ->allow_extra_args(false);
  sweep->add_option("--out", sweep_out, "Sweep folder (default: runs/<config name>-sweep)")->check(non_empty);
  sweep->add_option("--set", sweep_sets, "Override a key for every run (repeatable)")->allow_extra_args(false);
  sweep->add_option("--parallel", parallel_runs, "Runs side by side (default 0: the number of cores)")
      ->check(CLI::NonNegativeNumber);

  std::string analyze_dir;
  CLI::App* analyze = app.add_subcommand("analyze", "Measure a run's final state again (metrics.json, CSV files)");
  analyze->add_option("dir", analyze_dir, "Run folder")->required()->check(CLI::ExistingDirectory);
  int analyze_frame_index = 0;
  CLI::Option* analyze_frame_option = analyze->add_option(
      "--frame", analyze_frame_index,
      "Measure this frame of series.pvd from its .vtp files (negative: from the end, -1 the last; "
      "default: the run's state in its checkpoint)");

#ifdef POLYGRAN_WITH_VIS
  std::string render_dir;
  app::FigureRequest request;
  std::string what = "all";
  CLI::App* render = app.add_subcommand("render", "Render figures of a run folder (or the plots of a sweep folder)");
  render->add_option("dir", render_dir, "Run or sweep folder")->required()->check(CLI::ExistingDirectory);
  CLI::Option* render_frame =
      render->add_option("--frame", request.frame, "Frame of series.pvd (negative: from the end; default -1, the last)");
  CLI::Option* render_what = render->add_option("--what", what,
                     "Comma-separated kinds: all, layers, crater, speed, contacts, kinetic_energy, force_chains, "
                     "clogging, outflow, animation. --frame selects the frame of layers, crater (any frame after "
                     "the stopper was removed), speed, contacts, kinetic_energy and force_chains; clogging shows "
                     "the last frame before the clog and one half a protocol.clog_time after k_coh was set to 0; "
                     "outflow and animation cover the whole run");
  CLI::Option* render_width =
      render->add_option("--width", request.width, "Image width in pixels (scenes 1600, plots 1200, the frames of an animation 960 by default)")
          ->check(CLI::Range(vis::kMinPlotWidth, 16384));
#endif

  bool markdown = false;
  CLI::App* keys = app.add_subcommand("keys", "List every configuration key with its default");
  keys->add_flag("--markdown", markdown, "Print the reference as Markdown (docs/configuration.md)");

  // CLI11 would take a mistyped command for a stray argument and say only
  // that a subcommand is required.
  const std::vector<CLI::App*> commands = app.get_subcommands([](const CLI::App*) { return true; });
  if (argc > 1 && argv[1][0] != '-' &&
      std::none_of(commands.begin(), commands.end(), [&](const CLI::App* c) { return c->check_name(argv[1]); })) {
    std::cerr << "polygran: unknown command '" << argv[1] << "'; expected one of:";
    for (const CLI::App* c : commands) std::cerr << " " << c->get_name();
    std::cerr << " (polygran --help lists them)\n";
    return kUsage;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 prints its message (naming the option) or the help; its own
    // codes (105, 106, 109, ...) become polygran's one code of a usage error.
    return app.exit(e) == 0 ? kSuccess : kUsage;
  }

  try {
    if (*keys) {
      if (markdown) std::cout << config_reference_markdown();
      else {
        Config defaults = parse_config("", "defaults");
        std::cout << to_toml(defaults);
      }
      return kSuccess;
    }
    if (*run) {
      const Config config = load_config(config_path, sets);
      if (out_dir.empty()) out_dir = (fs::path("runs") / fs::path(config_path).stem()).string();
      if (fs::exists(fs::path(out_dir) / "sweep.csv"))
        throw UsageError(out_dir + ": a sweep folder (it holds sweep.csv); expected a folder for one run, "
                         "outside the sweep's (a sweep's runs are made by the sweep command)");
      Run r = Run::start(config, out_dir);
      std::cout << "run folder: " << out_dir << " (" << r.world().particles().size() << " particles)\n";
      return finish(r, r.advance(progress_printer()));
    }
    if (*sweep) {
      if (varies.size() > 1) {
        std::string given;
        for (const std::string& v : varies) given += " --vary " + v;
        throw UsageError("sweep:" + given + ": a sweep varies one key; expected one --vary (a sweep of another "
                         "key is a second sweep, each run's other keys set with --set)");
      }
      const SweepSpec spec = parse_vary(varies.front());
      if (sweep_out.empty()) sweep_out = (fs::path("runs") / (fs::path(sweep_config).stem().string() + "-sweep")).string();
      if (parallel_runs <= 0) parallel_runs = static_cast<int>(std::thread::hardware_concurrency());
      const std::size_t values = spec.values.size();
      std::cout << "sweep of " << spec.key << " over " << values << (values == 1 ? " value" : " values")
                << " into " << sweep_out << " ("
                << std::min<std::size_t>(static_cast<std::size_t>(parallel_runs), values) << " side by side)\n";
      // Progress as log lines, one per report of each run (several runs at once
      // would fight over one live line).
      const SweepResult r = run_sweep(
          sweep_config, sweep_sets, spec, sweep_out, parallel_runs,
          [](const std::string& line) { std::cout << "  " << line << std::endl; },
          [](const fs::path& dir, const Progress& p) {
            std::fprintf(stderr, "  %s: %s\n", dir.string().c_str(), progress_line(p).c_str());
            std::fflush(stderr);
          });
      std::cout << "table: " << r.table.string() << "\n";
#ifdef POLYGRAN_WITH_VIS
      if (!r.interrupted && r.figures)
        for (const fs::path& f : app::render_sweep_figures(sweep_out)) std::cout << "  " << f.string() << "\n";
#endif
      // The plots above show the runs that finished; the exit code is the failure's.
      if (r.failure) std::rethrow_exception(r.failure);
      if (r.interrupted) {
        std::cout << "interrupted; run the same command again to continue the sweep\n";
        return kInterrupted;
      }
      return kSuccess;
    }
#ifdef POLYGRAN_WITH_VIS
    if (*render) {
      const fs::path dir = render_dir;
      std::vector<fs::path> files;
      if (fs::exists(dir / "sweep.csv")) {
        if (render_frame->count() > 0 || render_what->count() > 0)
          throw UsageError(dir.string() + ": a sweep folder's plots take no --frame or --what (they are drawn "
                           "from sweep.csv); render one of its runs for those");
        files = app::render_sweep_figures(dir, render_width->count() > 0 ? request.width : app::kPlotWidth);
        if (files.empty())
          throw UsageError(dir.string() + ": its sweep.csv has no crater columns (k_coh_configured, "
                           "angle_of_repose_A): the plots of a sweep are those of a crater sweep (paper Figs. 3, "
                           "6, 7, 9-11); render one of its runs for its figures");
      } else {
        request.what.clear();
        std::stringstream list(what);
        for (std::string kind; std::getline(list, kind, ',');) {
          // "layers, speed" as well as "layers,speed"
          kind.erase(0, kind.find_first_not_of(" \t"));
          kind.erase(kind.find_last_not_of(" \t") + 1);
          request.what.push_back(kind);
        }
        if (request.what.empty()) request.what.push_back("");
        const auto& kinds = app::figure_kinds();
        for (const std::string& kind : request.what) {
          if (kind == "all" || std::find(kinds.begin(), kinds.end(), kind) != kinds.end()) continue;
          std::cerr << "polygran render: unknown figure kind '" << kind << "'; expected all or one of:";
          for (const auto& k : kinds) std::cerr << " " << k;
          std::cerr << "\n";
          return kUsage;
        }
        // A frame asked for with only whole-run figures would be ignored.
        const bool whole_run_only = std::all_of(request.what.begin(), request.what.end(), [](const std::string& k) {
          return k == "outflow" || k == "animation";
        });
        if (render_frame->count() > 0 && whole_run_only)
          throw UsageError("render --frame " + std::to_string(request.frame) + " --what " + what +
                           ": outflow and animation cover the whole run and take no --frame; --frame selects the "
                           "frame of layers, crater, speed, contacts, kinetic_energy and force_chains");
        if (render_width->count() > 0) request.plot_width = request.animation_width = request.width;
        files = app::render_run_figures(dir, request);
      }
      for (const fs::path& f : files) std::cout << f.string() << "\n";
      return kSuccess;
    }
#endif
    // resume and analyze take a run folder, not a sweep's.
    for (const std::string* dir : {&analyze_dir, &resume_dir})
      if (!dir->empty() && fs::exists(fs::path(*dir) / "sweep.csv") && !fs::exists(fs::path(*dir) / "config.toml"))
        throw UsageError(*dir + ": a sweep folder (it holds sweep.csv); expected one run's folder, such as one of "
                         "its subfolders, or the sweep command run again to continue the sweep");
    if (*analyze) {
      const Run r = Run::open(analyze_dir);
      if (analyze_frame_option->count() > 0) {
        if (!r.crater() || r.config().text("run.scene") != "crater")
          throw UsageError(analyze_dir + ": --frame measures a crater's frames; this run is a " +
                           r.config().text("run.scene") + " (analyze without --frame measures its state)");
        const int index = frame_index(analyze_dir, analyze_frame_index, r.series().frame_count());
        const analysis::MetricList metrics = analyze_frame(r, index);
        char name[32];
        std::snprintf(name, sizeof name, "analysis_frame_%06d", index);
        std::cout << "metrics: " << (fs::path(analyze_dir) / name / "metrics.json").string() << "\n";
        print_headline_metrics(metrics);
        return kSuccess;
      }
      const analysis::MetricList metrics = analyze_run(r);
      std::cout << "measured the checkpoint's state at t = " << r.world().time() << " s\n"
                << "metrics: " << (fs::path(analyze_dir) / "metrics.json").string() << "\n";
      print_headline_metrics(metrics);
      return kSuccess;
    }
    if (*resume) {
      Run r = Run::resume(resume_dir);
      // A protocol that ended at the time limit has ended: a longer
      // run.max_time would be silently ignored, not honoured.
      const double max_time = r.config().real("run.max_time");
      if (r.experiment().ended_at_time_limit() && !reached(r.world().time(), max_time, r.world().settings().dt)) {
        std::ostringstream m;
        m << resume_dir << ": the run finished at its time limit, t = " << r.world().time() << " s, and run.max_time = "
          << max_time << " s in config.toml cannot continue it (its protocol has ended); expected the limit it ran "
          << "to, or a new run with the longer run.max_time";
        throw UsageError(m.str());
      }
      std::cout << "resuming " << resume_dir << " at t = " << r.world().time() << " s\n";
      return finish(r, r.advance(progress_printer()));
    }
  } catch (const ConfigError& e) {
    std::cerr << "polygran: configuration error: " << e.what() << "\n";
    return kUsage;
  } catch (const UsageError& e) {
    std::cerr << "polygran: " << e.what() << "\n";
    return kUsage;
  } catch (const Interrupted& e) {
    const std::string dir = *resume ? resume_dir : out_dir;
    std::cout << "interrupted after the simulation finished, while " << e.what()
              << "; its checkpoint is written\nanalyse and draw it with: polygran resume " << dir << "\n";
    return kInterrupted;
  } catch (const CheckpointError& e) {
    std::cerr << "polygran: checkpoint error: " << e.what() << "\n";
    return kBadCheckpoint;
  } catch (const SimulationError& e) {
    std::cerr << "\npolygran: the simulation stopped: " << e.what() << "\n";
    return kSimulationStopped;
  } catch (const std::exception& e) {
    std::cerr << "polygran: error: " << e.what() << "\n";
    return kFailed;
  }
  return kSuccess;
}
