#include "run/sweep.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <type_traits>
#include <variant>

#include "io/atomic_file.h"
#include "io/interrupt.h"
#include "run/analyze.h"
#include "run/runner.h"

namespace polygran {

namespace fs = std::filesystem;

SweepSpec parse_vary(const std::string& argument) {
  const auto eq = argument.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == argument.size())
    throw ConfigError("--vary " + argument + ": expected key=v1,v2,... e.g. law.k_coh=0,1e5,2e5");
  SweepSpec s;
  s.key = argument.substr(0, eq);
  // Every item between commas, the last one after a trailing comma included.
  std::vector<std::string> items;
  for (std::size_t begin = eq + 1;;) {
    const auto comma = argument.find(',', begin);
    items.push_back(argument.substr(begin, comma == std::string::npos ? std::string::npos : comma - begin));
    if (comma == std::string::npos) break;
    begin = comma + 1;
  }
  for (std::size_t k = 0; k < items.size(); ++k) {
    // Spaces around a value are not part of it (nor of a TOML value): "0, 1"
    // names the values, folders and rows of "0,1".
    const auto first = items[k].find_first_not_of(" \t");
    if (first == std::string::npos)
      throw ConfigError("--vary " + argument + ": value " + std::to_string(k + 1) + " of " +
                        std::to_string(items.size()) + (items[k].empty() ? " is empty" : " holds only spaces or tabs") +
                        "; expected a value between every two commas, none before the first or after the last, "
                        "e.g. law.k_coh=0,1e5,2e5");
    const std::string v = items[k].substr(first, items[k].find_last_not_of(" \t") + 1 - first);
    if (std::find(s.values.begin(), s.values.end(), v) != s.values.end())
      throw ConfigError("--vary " + argument + ": the value " + v + " is given twice; expected distinct values");
    s.values.push_back(v);
  }
  return s;
}

std::string sweep_run_name(const std::string& key, const std::string& value) {
  std::string name = key + "=" + value;
  for (char& c : name)
    if (c == '/' || c == '"' || c == ' ') c = '_';
  return name;
}

void write_sweep_table(const fs::path& table, const std::string& key, const std::vector<SweepRun>& runs) {
  std::vector<std::string> names;
  std::vector<nlohmann::json> docs;
  for (const SweepRun& r : runs) {
    // Only a finished run's metrics: one interrupted, failed or refused may
    // hold those of an `analyze` in between, or of an earlier sweep.
    if (!r.finished) {
      docs.push_back(nlohmann::json::object());
      continue;
    }
    std::ifstream in(r.dir / "metrics.json");
    nlohmann::json j = in ? nlohmann::json::parse(in, nullptr, false) : nlohmann::json::object();
    if (j.is_discarded()) j = nlohmann::json::object();
    for (auto it = j.begin(); it != j.end(); ++it)
      if (std::find(names.begin(), names.end(), it.key()) == names.end()) names.push_back(it.key());
    docs.push_back(std::move(j));
  }
  // The varied value as a number (a flag's as 0 / 1, a text key's nan: the
  // key and run columns name it), with the key's unit.
  std::string unit_of_key;
  for (const KeySpec& k : config_keys())
    if (k.key == key) unit_of_key = k.unit;
  std::ostringstream os;
  os.precision(17);
  os << "key,run,value" << (unit_of_key.empty() ? "" : "[" + unit_of_key + "]") << ",status";
  for (const std::string& n : names) {
    std::string unit;
    for (const auto& j : docs)
      if (j.contains(n) && j[n].contains("unit")) unit = j[n]["unit"].get<std::string>();
    os << "," << n << (unit.empty() ? "" : "[" + unit + "]");
  }
  os << "\n";
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const SweepRun& run = runs[r];
    os << key << "=" << run.value << "," << run.dir.filename().string() << ",";
    if (std::isfinite(run.number)) os << run.number;
    else os << "nan";
    // A failed run's row is nan throughout; its status tells it from a run
    // whose quantities were not measurable (null in its metrics.json).
    os << "," << (run.finished                          ? "finished"
                  : run.status.rfind("failed", 0) == 0 ? "failed"
                  : run.status.empty()                 ? "not started"
                                                       : "interrupted");
    for (const std::string& n : names) {
      os << ",";
      const nlohmann::json& j = docs[r];
      if (!j.contains(n) || !j[n].contains("value") || j[n]["value"].is_null()) { os << "nan"; continue; }
      const nlohmann::json& v = j[n]["value"];
      if (v.is_boolean()) os << (v.get<bool>() ? 1 : 0);
      else if (v.is_number()) os << v.get<double>();
      else os << "nan";
    }
    os << "\n";
  }
  write_file_atomically(table, os.str());
}

namespace {

// The runs an earlier sweep made in `out`, by folder name: its subfolders
// holding a config.toml (written as a run starts, before its first step).
std::vector<std::string> earlier_runs(const fs::path& out) {
  std::vector<std::string> names;
  if (fs::is_directory(out))
    for (const fs::directory_entry& e : fs::directory_iterator(out))
      if (e.is_directory() && fs::exists(e.path() / "config.toml")) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// A sweep's table and plots are made of its own runs only: one that would
// leave out runs already in `out` (a sweep of another key, or of the same key
// without some of its values) would replace that sweep's table and plots
// with ones without them. Its runs, named key=value, are the record of the
// sweep made there (sweep.csv is written only when a sweep ends).
void check_keeps_earlier_runs(const fs::path& out, const SweepSpec& spec, const std::vector<SweepRun>& runs) {
  auto join = [](const std::vector<std::string>& items, const std::string& between) {
    std::string text;
    for (std::size_t k = 0; k < items.size(); ++k) text += (k == 0 ? "" : between) + items[k];
    return text;
  };
  std::vector<std::string> other_keys, other_runs, left_out, left_out_values;
  for (const std::string& name : earlier_runs(out)) {
    if (std::any_of(runs.begin(), runs.end(), [&name](const SweepRun& r) { return r.dir.filename() == name; }))
      continue;
    const auto eq = name.find('=');
    const std::string key = name.substr(0, eq);
    if (key == spec.key) {
      left_out.push_back(name);
      // The value as --vary takes it to name that folder again: a number or
      // flag as its folder writes it (1e3 stays 1e3), a text quoted, from
      // the run's configuration (its folder's name has the quotes replaced).
      const ConfigValue v = load_config((out / name / "config.toml").string()).values.at(key);
      left_out_values.push_back(std::holds_alternative<std::string>(v) ? "\"" + std::get<std::string>(v) + "\""
                                                                       : name.substr(eq + 1));
      continue;
    }
    if (std::find(other_keys.begin(), other_keys.end(), key) == other_keys.end()) other_keys.push_back(key);
    other_runs.push_back(name);
  }
  const std::string vary = "--vary " + spec.key + "=" + join(spec.values, ",");
  if (!other_runs.empty())
    throw ConfigError(out.string() + ": holds the runs of a sweep of " + join(other_keys, " and ") + " (" +
                      join(other_runs, ", ") + "), and " + vary + " is a sweep of " + spec.key +
                      ", whose table (sweep.csv) and plots would replace that sweep's; expected --vary " +
                      join(other_keys, "=... or ") + "=... to continue or extend that sweep, or another --out "
                      "for the sweep of " + spec.key);
  if (!left_out.empty())
    throw ConfigError(out.string() + ": holds runs of a sweep of " + spec.key + " that " + vary + " leaves out (" +
                      join(left_out, ", ") + "): its table (sweep.csv) and plots would be replaced by ones without "
                      "them; expected --vary with their values too (" + join(left_out_values, ", ") +
                      "), or another --out");
}

}  // namespace

SweepResult run_sweep(const std::string& config_path, const std::vector<std::string>& overrides,
                      const SweepSpec& spec, const fs::path& out, int parallel_runs, const SweepLog& log,
                      const SweepProgress& progress) {
  // A --set of the varied key would be overruled by every value, unseen.
  for (const std::string& o : overrides)
    if (o.substr(0, o.find('=')) == spec.key)
      throw ConfigError("--set " + o + ": sets the key the sweep varies (--vary " + spec.key +
                        "=...), whose values would overrule it; expected the key in one of the two");
  // A run is the same for any thread count, and with --parallel above 1 a
  // sweep runs each run on one thread (which overruled the varied value unseen).
  if (spec.key == "run.threads")
    throw ConfigError("--vary run.threads: the thread count changes no result (a run is the same for any "
                      "count), and with --parallel above 1 each run takes one thread; expected a key that "
                      "changes the run");
  // Every configuration first: a rejected value writes nothing.
  std::vector<Config> configs;
  SweepResult result;
  for (const std::string& v : spec.values) {
    configs.push_back(load_config(config_path, overrides, {spec.key + "=" + v}));
    for (std::size_t k = 0; k + 1 < configs.size(); ++k)
      if (configs[k].values.at(spec.key) == configs.back().values.at(spec.key))
        throw ConfigError("--vary " + spec.key + ": the values " + spec.values[k] + " and " + v +
                          " are the same value; expected distinct values");
    if (parallel_runs > 1) configs.back().values["run.threads"] = std::int64_t{1};
    SweepRun r;
    r.value = v;
    // As the configuration read it (1_000 and 0x10 are TOML numbers too);
    // flags as 0 / 1, as the metrics' flags are.
    std::visit(
        [&r](const auto& x) {
          using T = std::decay_t<decltype(x)>;
          if constexpr (std::is_same_v<T, bool>) r.number = x ? 1.0 : 0.0;
          else if constexpr (std::is_same_v<T, std::string>) r.number = NAN;
          else r.number = static_cast<double>(x);
        },
        configs.back().values.at(spec.key));
    r.dir = out / sweep_run_name(spec.key, v);
    result.runs.push_back(r);
  }
  // Its table is made of the runs' metrics: every run is analysed, and a
  // configuration that says otherwise would be silently overruled.
  for (std::size_t k = 0; k < configs.size(); ++k)
    if (!configs[k].boolean("output.analysis"))
      throw ConfigError("output.analysis = false (run " + result.runs[k].dir.filename().string() +
                        "): a sweep analyses every run, its table (sweep.csv) is made of their metrics; "
                        "expected output.analysis = true (the default) for a sweep");
  result.figures = std::any_of(configs.begin(), configs.end(), [](const Config& c) { return c.boolean("output.figures"); });
  // The folder of an earlier sweep takes only a sweep that keeps all its runs,
  // and those continue only if they were made with these settings. All is
  // checked before anything is written, so that a refused sweep leaves its
  // folder as it was, table included.
  check_keeps_earlier_runs(out, spec, result.runs);
  // A new run's scene is built once here too, so that a value the scene
  // refuses (crater.collect_depth leaving no room, say) is refused before
  // any run is spent.
  for (std::size_t k = 0; k < configs.size(); ++k) {
    if (fs::exists(result.runs[k].dir / "checkpoint.pgc")) Run::check_made_with(configs[k], result.runs[k].dir);
    else {
      try {
        Run::check_startable(configs[k]);
      } catch (const ConfigError& e) {
        throw ConfigError("with --vary " + spec.key + "=" + spec.values[k] + ": " + e.what());
      }
    }
  }
  fs::create_directories(out);
  install_interrupt_handlers();
  std::atomic<std::size_t> next{0};
  std::mutex m;
  std::exception_ptr failure;
  auto progress_of = [&](const fs::path& dir) -> ProgressCallback {
    if (!progress) return nullptr;
    return [&, dir](const Progress& p) {
      std::lock_guard<std::mutex> lock(m);
      progress(dir, p);
    };
  };
  auto worker = [&]() {
    for (std::size_t k = next++; k < configs.size(); k = next++) {
      SweepRun& r = result.runs[k];
      try {
        // A run of an earlier sweep (made with these settings, checked
        // above) continues: whether it finished is its checkpoint's to say (a
        // metrics.json may come from `analyze` of an interrupted run).
        const bool earlier = fs::exists(r.dir / "checkpoint.pgc");
        // The keys that may differ (run.threads, output.*, analysis.*) take
        // the values asked for now, as an edited config.toml does for `resume`.
        if (earlier) write_file_atomically(r.dir / "config.toml", to_toml(configs[k]));
        // A finished run is only measured again: opened for reading, it
        // needs no frame file (old frames may have been deleted).
        Run run = earlier ? Run::open(r.dir) : Run::start(configs[k], r.dir);
        const bool kept = earlier && run.experiment().done() && fs::exists(r.dir / "metrics.json");
        if (earlier && !kept) run = Run::resume(r.dir);
        if (kept) {
          // Measured again: its [analysis] keys may be new.
          analyze_run(run);
          r.finished = true;
          r.status = "kept (already finished), measured again";
        } else {
          if (run.advance(progress_of(r.dir)) == Run::Stop::finished) {
            analyze_run(run);
            r.finished = true;
          }
          r.status = run.experiment().status();
        }
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(m);
        if (!failure) failure = std::current_exception();
        r.status = std::string("failed: ") + e.what();
      } catch (...) {
        std::lock_guard<std::mutex> lock(m);
        if (!failure) failure = std::current_exception();
        r.status = "failed";
      }
      std::lock_guard<std::mutex> lock(m);
      if (log) log(r.dir.string() + ": " + r.status);
      if (interrupt_requested()) return;
    }
  };
  const int workers = std::max(1, std::min<int>(parallel_runs, static_cast<int>(configs.size())));
  std::vector<std::thread> pool;
  for (int t = 0; t < workers; ++t) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  // The table of the runs that finished, whichever failed (their rows are
  // nan); the first failure is the caller's to report.
  result.interrupted = interrupt_requested();
  result.table = out / "sweep.csv";
  write_sweep_table(result.table, spec.key, result.runs);
  result.failure = failure;
  return result;
}

}  // namespace polygran
