// The polygran program end to end: run, resume after SIGTERM (bit-identical
// to an uninterrupted run), sweep, analyze; and every class of bad input
// refused with its message, a non-zero exit code and no output folder.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <thread>
#include <utility>
#include <vector>

#include "../support/scratch_dir.h"

extern char** environ;

namespace {

namespace fs = std::filesystem;

struct Result {
  int exit_code;
  std::string output;  // stdout and stderr
};

std::string quote(const std::string& s) { return "'" + s + "'"; }

// Whether polygran was built with the vis layer (render, figures), as
// POLYGRAN_BUILD_VIS decided for both.
constexpr bool kWithVis = POLYGRAN_WITH_VIS != 0;

Result polygran(const std::string& args) {
  const std::string cmd = std::string(POLYGRAN_EXE) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (std::size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), out};
}

// Every test's files live under one folder per process, removed when all of
// the process's tests passed and kept when one failed, so that a failure's
// configuration and output can be looked at.
fs::path scratch_root() { return fs::temp_directory_path() / ("polygran_cli_" + std::to_string(getpid())); }
[[maybe_unused]] ::testing::Environment* const kScratchCleanup =
    ::testing::AddGlobalTestEnvironment(new polygran::testing::RemoveScratchRootOnSuccess(scratch_root()));

fs::path scratch(const std::string& name) {
  const fs::path dir = scratch_root() / name;
  fs::remove_all(dir);
  fs::create_directories(dir.parent_path());
  return dir;
}

fs::path write_config(const std::string& name, const std::string& text) {
  const fs::path p = scratch(name + ".toml");
  std::ofstream(p) << text;
  return p;
}

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// `polygran run cfg --out out [extra...]` started in the background, its
// stdout to `stdout_file` (stderr discarded); -1 if it could not be started.
pid_t spawn_polygran(std::vector<std::string> args, const fs::path& stdout_file = "/dev/null") {
  args.insert(args.begin(), POLYGRAN_EXE);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, stdout_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  pid_t pid = -1;
  if (posix_spawn(&pid, POLYGRAN_EXE, &actions, nullptr, argv.data(), environ) != 0) pid = -1;
  posix_spawn_file_actions_destroy(&actions);
  return pid;
}

pid_t spawn_run(const fs::path& cfg, const fs::path& out, const fs::path& stdout_file = "/dev/null",
                const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args = {"run", cfg.string(), "--out", out.string()};
  args.insert(args.end(), extra.begin(), extra.end());
  return spawn_polygran(args, stdout_file);
}

// A tiny crater that drains in a few seconds of wall time.
const char* kTiny = R"([run]
scene = "crater"
max_time = 0.25
[crater]
box_width = 12
fill_height = 5
outlet_width = 5
collect_depth = 8
[protocol]
settle_hold = 0.005
[output]
frame_interval = 0.01
figures = false
)";

// A pile of one row run for a millisecond: a sweep of it takes a moment.
const char* kTinyPile = R"([run]
scene = "pile"
max_time = 0.001
[pile]
width = 4
rows = 1
[output]
figures = false
)";

struct BadInput {
  const char* name;
  const char* toml;
  std::vector<std::string> expected;  // parts of the message
};

class RefusedConfiguration : public ::testing::TestWithParam<BadInput> {};

TEST_P(RefusedConfiguration, GivesItsMessageANonZeroExitAndNoOutputFolder) {
  const BadInput& b = GetParam();
  const fs::path cfg = write_config(b.name, b.toml);
  const fs::path out = scratch(std::string(b.name) + "_out");
  const Result r = polygran("run " + quote(cfg.string()) + " --out " + quote(out.string()));
  EXPECT_EQ(r.exit_code, 2) << "a refused configuration is a usage error\n" << r.output;
  for (const std::string& e : b.expected) EXPECT_NE(r.output.find(e), std::string::npos) << r.output << "\nlacks: " << e;
  EXPECT_FALSE(fs::exists(out)) << "a rejected configuration wrote " << out;
}

INSTANTIATE_TEST_SUITE_P(
    Classes, RefusedConfiguration,
    ::testing::Values(
        BadInput{"syntax", "[law]\nk_coh = [1,\n", {"syntax", ":2"}},
        BadInput{"unknown_key", "[law]\nk_coh = 1\nfriction = 0.5\n", {":3", "law.friction", "did you mean"}},
        BadInput{"wrong_type", "[particles]\ncorners = \"fifteen\"\n", {":2", "particles.corners", "an integer"}},
        BadInput{"out_of_range", "[law]\nmu = 1000\n", {":2", "law.mu", "1000", "[0, 100]"}},
        BadInput{"outlet_wider_than_box", "[crater]\nbox_width = 20\noutlet_width = 30\n",
                 {"crater.outlet_width", "leaves no floor"}},
        BadInput{"particles_do_not_fit", "[run]\nscene = \"pile\"\n[pile]\nwidth = 0.5\n",
                 {"pile.width", "holds no particle"}},
        // A size typed wrong (4.5e8 particles) is refused before it fills the memory.
        BadInput{"crater_far_too_large", "[crater]\nbox_width = 1e5\nfill_height = 5e3\n",
                 {"crater_far_too_large.toml", "would add", "more than max_particles = 2000000 (run.max_particles)",
                  "crater.box_width = 100000.0 at ", "crater_far_too_large.toml:2"}},
        BadInput{"hopper_above_a_lowered_limit",
                 "[run]\nscene = \"hopper\"\nmax_particles = 100\n[hopper]\nfill_height = 20\n",
                 {"hopper_above_a_lowered_limit.toml", "more than max_particles = 100"}},
        // Numbers in scene messages as written, not as std::to_string's 0.000000.
        BadInput{"collect_depth_tiny", "[crater]\ncollect_depth = 1e-9\n", {"crater.collect_depth", "got 1e-09 d"}},
        BadInput{"free_particle_too_fast",
                 "[run]\nscene = \"free\"\n[[free.particle]]\ncorners = 6\nradius = 1e-3\ncentre = [0.0, 0.0]\n"
                 "velocity = [150.0, 0.0]\n",
                 {"free_particle_too_fast.toml", "[[free.particle]] number 1 has a speed of 150",
                  "above integration.max_speed = 100"}},
        BadInput{"free_bodies_in_a_crater", "[[free.particle]]\ncorners = 6\nradius = 1e-3\ncentre = [0.0, 0.0]\n",
                 {"[[free.particle]] and [[free.wall]] tables are read by run.scene = \"free\" only",
                  "run.scene is \"crater\""}},
        // The protocol ends a run at its first look after run.max_time: it must look before.
        BadInput{"check_interval_beyond_max_time", "[run]\nmax_time = 0.01\n[protocol]\ncheck_interval = 1.0\n",
                 {"protocol.check_interval", "1.0", "longer than run.max_time = 0.01"}}),
    [](const ::testing::TestParamInfo<BadInput>& i) { return std::string(i.param.name); });

// Exit codes (README.md): 0 success and --help, 2 any usage or input error,
// CLI11's parse errors included, with CLI11's message naming the option.
struct UsageCase {
  const char* name;
  const char* args;  // {config}: a file holding `config`; {out}: a fresh folder; {missing}: a path that does not exist
  const char* config;
  std::vector<std::string> expected;  // parts of the message
};

void PrintTo(const UsageCase& c, std::ostream* os) { *os << "polygran " << c.args; }

class UsageErrorExit : public ::testing::TestWithParam<UsageCase> {};

TEST_P(UsageErrorExit, IsTwoWithAMessageNamingTheProblem) {
  const UsageCase& c = GetParam();
  const fs::path out = scratch(std::string("usage_") + c.name + "_out");
  const std::map<std::string, std::string> fill = {
      {"{config}", quote(write_config(std::string("usage_") + c.name, c.config).string())},
      {"{out}", quote(out.string())},
      {"{missing}", quote(scratch(std::string("usage_") + c.name + "_missing").string())}};
  std::string args = c.args;
  for (const auto& [key, value] : fill)
    for (auto p = args.find(key); p != std::string::npos; p = args.find(key)) args.replace(p, key.size(), value);
  const Result r = polygran(args);
  EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.output;
  for (const std::string& e : c.expected) EXPECT_NE(r.output.find(e), std::string::npos) << r.output << "\nlacks: " << e;
  // Refused before anything was written.
  if (std::string(c.args).find("{out}") != std::string::npos) {
    EXPECT_FALSE(fs::exists(out)) << "a refused run left its folder";
  }
}

INSTANTIATE_TEST_SUITE_P(
    Classes, UsageErrorExit,
    ::testing::Values(
        UsageCase{"missing_required_argument", "run", "", {"config is required"}},
        UsageCase{"no_subcommand", "", "", {"subcommand is required"}},
        UsageCase{"unknown_subcommand", "bogus {config}", "", {"unknown command 'bogus'", "run", "resume", "sweep", "analyze", "keys"}},
        UsageCase{"config_file_does_not_exist", "run {missing}", "", {"File does not exist", "usage_config_file_does_not_exist_missing"}},
        UsageCase{"unknown_option", "run {config} --no-such-option", "", {"--no-such-option"}},
        UsageCase{"run_folder_does_not_exist", "analyze {missing}", "", {"Directory does not exist"}},
        UsageCase{"bad_config_key", "run {config} --out {out}", "[law]\nfriction = 0.5\n", {"law.friction", "did you mean"}},
        UsageCase{"bad_set", "run {config} --set law.k_coh --out {out}", "", {"--set law.k_coh", "expected key=value"}},
        UsageCase{"empty_out", "run {config} --out ''", "", {"--out", "empty name"}},
        UsageCase{"clockwise_free_particle", "run {config} --out {out}",
                  "[run]\nscene = \"free\"\n[[free.particle]]\npoints = [[0.0, 0.0], [0.0, 1e-3], [1e-3, 0.0]]\n",
                  {"[[free.particle]] number 1", "clockwise"}},
        UsageCase{"free_particles_placed_one_inside_the_other", "run {config} --out {out}",
                  "[run]\nscene = \"free\"\n[[free.particle]]\ncorners = 15\nradius = 1e-3\ncentre = [0.0, 0.0]\n"
                  "[[free.particle]]\ncorners = 15\nradius = 0.5e-3\ncentre = [0.0, 0.0]\n",
                  {"the scene cannot start", "inside the other", "k+1-th [[free.particle]]"}},
        // An empty value between commas, or after the last, is named, not dropped.
        UsageCase{"sweep_value_empty_between_commas", "sweep {config} --vary law.k_coh=0,,1 --out {out}", kTinyPile,
                  {"--vary law.k_coh=0,,1: value 2 of 3 is empty", "expected a value between every two commas"}},
        UsageCase{"sweep_value_empty_before_the_first_comma", "sweep {config} --vary law.k_coh=,0,1 --out {out}",
                  kTinyPile, {"--vary law.k_coh=,0,1: value 1 of 3 is empty"}},
        UsageCase{"sweep_value_empty_after_the_last_comma", "sweep {config} --vary law.k_coh=0,1, --out {out}",
                  kTinyPile, {"--vary law.k_coh=0,1,: value 3 of 3 is empty"}},
        UsageCase{"sweep_value_of_spaces_only", "sweep {config} --vary 'law.k_coh=0, ,1' --out {out}", kTinyPile,
                  {"--vary law.k_coh=0, ,1: value 2 of 3 holds only spaces or tabs"}}),
    [](const ::testing::TestParamInfo<UsageCase>& i) { return std::string(i.param.name); });

TEST(Cli, HelpExitsWithZero) {
  const Result r = polygran("--help");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("Usage"), std::string::npos) << r.output;
}

TEST(Cli, EverySubcommandHasHelp) {
  for (const char* sub : {"run", "resume", "sweep", "analyze", "keys"}) {
    const Result r = polygran(std::string(sub) + " --help");
    EXPECT_EQ(r.exit_code, 0) << sub << ": " << r.output;
    EXPECT_NE(r.output.find("Usage"), std::string::npos) << sub;
  }
}

TEST(Cli, RunPrintsWhereItsFilesAreAndAnalyzeRepeatsTheMetrics) {
  const fs::path cfg = write_config("tiny_run", kTiny);
  const fs::path out = scratch("tiny_run_out");
  const Result r = polygran("run " + quote(cfg.string()) + " --out " + quote(out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find((out / "series.pvd").string()), std::string::npos) << r.output;
  EXPECT_NE(r.output.find((out / "metrics.json").string()), std::string::npos) << r.output;
  for (const char* f : {"series.pvd", "config.toml", "checkpoint.pgc", "metrics.json", "profile.csv", "outflow.csv"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  // The headline metrics: four significant digits and the unit, a flag as a
  // word without one (metrics.json keeps every digit).
  const std::regex angle(R"(\n    angle_of_repose_A = (-?\d+(\.\d+)?(e[-+]\d+)?|null \(not measured\))( deg)?\n)");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.output, m, angle)) << r.output;
  if (m[1].str().rfind("null", 0) != 0) {
    EXPECT_EQ(m[4].str(), " deg") << m[0];
    std::string digits = m[1].str().substr(0, m[1].str().find('e'));
    digits.erase(std::remove(digits.begin(), digits.end(), '.'), digits.end());
    digits.erase(0, digits.find_first_not_of("-0"));
    EXPECT_LE(digits.size(), 4u) << m[0];
  }
  EXPECT_NE(r.output.find("    clog_detected = false\n"), std::string::npos) << r.output;
  const std::string metrics = read(out / "metrics.json");
  fs::remove(out / "metrics.json");
  const Result a = polygran("analyze " + quote(out.string()));
  ASSERT_EQ(a.exit_code, 0) << a.output;
  EXPECT_EQ(read(out / "metrics.json"), metrics);
  // A frame that does not exist is a usage error.
  const Result no_frame = polygran("analyze " + quote(out.string()) + " --frame 9999");
  EXPECT_EQ(no_frame.exit_code, 2) << no_frame.output;
  EXPECT_NE(no_frame.output.find("frame 9999 does not exist"), std::string::npos) << no_frame.output;
  // A second run into the same folder is refused, and the folder kept.
  const Result again = polygran("run " + quote(cfg.string()) + " --out " + quote(out.string()));
  EXPECT_EQ(again.exit_code, 2) << again.output;
  EXPECT_NE(again.output.find("already holds a run"), std::string::npos) << again.output;
}

// A start killed between its first frame and its first checkpoint (SIGKILL,
// a crash) leaves series.pvd without checkpoint.pgc. Nothing can resume that:
// `resume` says so and how to start again, and `run` replaces it, giving
// what a start in a new folder gives.
TEST(Cli, AStartKilledBeforeItsFirstCheckpointIsStartedAgainNotResumed) {
  const fs::path cfg = write_config("killed_start", kTiny);
  const fs::path fresh = scratch("killed_start_fresh"), out = scratch("killed_start_out");
  const std::string short_run = " --set run.max_time=0.01";
  ASSERT_EQ(polygran("run " + quote(cfg.string()) + " --out " + quote(fresh.string()) + short_run).exit_code, 0);
  ASSERT_EQ(polygran("run " + quote(cfg.string()) + " --out " + quote(out.string()) + short_run).exit_code, 0);
  // The state such a start leaves: its config.toml, frame 0 and a series.pvd
  // that lists frame 0 alone.
  for (const auto& e : fs::directory_iterator(out))
    if (e.path().filename() != "config.toml" && e.path().filename() != "frames" &&
        e.path().filename() != "series.pvd")
      fs::remove_all(e.path());
  for (const auto& e : fs::directory_iterator(out / "frames"))
    if (e.path().filename().string().find("_000000.vtp") == std::string::npos) fs::remove(e.path());
  {
    std::istringstream pvd(read(out / "series.pvd"));
    std::string kept;
    for (std::string line; std::getline(pvd, line);)
      if (line.find("<DataSet") == std::string::npos || line.find("_000000.vtp") != std::string::npos)
        kept += line + "\n";
    std::ofstream(out / "series.pvd", std::ios::trunc) << kept;
  }
  const Result resumed = polygran("resume " + quote(out.string()));
  EXPECT_EQ(resumed.exit_code, 3) << resumed.output;
  EXPECT_NE(resumed.output.find("stopped during its start, before its first checkpoint"), std::string::npos)
      << resumed.output;
  EXPECT_NE(resumed.output.find("polygran run " + (out / "config.toml").string() + " --out " + out.string()),
            std::string::npos)
      << resumed.output;
  const Result again = polygran("run " + quote((out / "config.toml").string()) + " --out " + quote(out.string()));
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_EQ(read(out / "metrics.json"), read(fresh / "metrics.json"));
  EXPECT_EQ(read(out / "checkpoint.pgc"), read(fresh / "checkpoint.pgc"));
  // A whole run without its checkpoint (deleted, or left out of a copy) is
  // not such a start: run refuses to replace it, resume says only what is
  // missing, and the folder is left as it was.
  fs::remove(fresh / "checkpoint.pgc");
  const std::string series = read(fresh / "series.pvd");
  const Result replace = polygran("run " + quote(cfg.string()) + " --out " + quote(fresh.string()) + short_run);
  EXPECT_EQ(replace.exit_code, 2) << replace.output;
  EXPECT_NE(replace.output.find("but no checkpoint.pgc"), std::string::npos) << replace.output;
  EXPECT_EQ(read(fresh / "series.pvd"), series);
  EXPECT_TRUE(fs::exists(fresh / "metrics.json"));
  const Result resume_whole = polygran("resume " + quote(fresh.string()));
  EXPECT_EQ(resume_whole.exit_code, 3) << resume_whole.output;
  EXPECT_EQ(resume_whole.output.find("Start it again"), std::string::npos) << resume_whole.output;
}

// A start that fails to write its files leaves the folder as it found it,
// the user's own config.toml there included (run DIR/config.toml --out DIR).
TEST(Cli, AFailedStartPutsBackTheConfigTomlItFoundInTheFolder) {
  const fs::path out = scratch("failed_start_out");
  fs::create_directories(out);
  const std::string mine = std::string("# my own notes\n") + kTiny;
  std::ofstream(out / "config.toml") << mine;
  std::ofstream(out / "frames") << "a file where the frame folder goes\n";
  const Result r = polygran("run " + quote((out / "config.toml").string()) + " --out " + quote(out.string()) +
                            " --set run.max_time=0.01");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("frames"), std::string::npos) << r.output;
  EXPECT_EQ(read(out / "config.toml"), mine);
  EXPECT_FALSE(fs::exists(out / "series.pvd"));
  EXPECT_FALSE(fs::exists(out / "checkpoint.pgc"));
}

// The progress line prints t and run.max_time with the same decimals, enough
// for a short max_time (was "t = 0.0004 / 0.00 s").
TEST(Cli, ProgressLineShowsASmallMaxTimeWithTheDecimalsOfT) {
  // 40000 steps of 2.5e-8 s: about a second, progress every 0.05 s.
  const fs::path cfg = write_config("tiny_progress", std::string(kTiny) + "progress_interval = 0.05\n");
  const fs::path out = scratch("tiny_progress_out");
  const Result r = polygran("run " + quote(cfg.string()) + " --out " + quote(out.string()) +
                            " --set run.max_time=0.001 --set integration.dt=2.5e-8");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::regex progress(R"(^t = (\d+\.(\d+)) / (\d+\.(\d+)) s  step \d+ )");
  int lines = 0;
  std::istringstream in(r.output);
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (line.rfind("t = ", 0) != 0) continue;
    ASSERT_TRUE(std::regex_search(line, m, progress)) << line;
    ++lines;
    EXPECT_EQ(m[3].str(), "0.00100") << line;
    EXPECT_EQ(m[2].length(), m[4].length()) << "t and max_time with different decimals: " << line;
    EXPECT_LE(std::stod(m[1].str()), 0.001) << line;
  }
  EXPECT_GE(lines, 1) << "no progress line in a run of about a second\n" << r.output;
}

// Ctrl-C once the simulation has finished, while its figures are drawn: the
// program stops before the next figure, exits 130 and says how to finish;
// resume then analyses and draws the finished run.
TEST(Cli, CtrlCWhileAFinishedRunIsDrawnExits130AndResumeFinishesIt) {
  if (!kWithVis) GTEST_SKIP() << "built without the vis layer";
  const fs::path cfg = write_config("tiny_ctrl_c", kTiny);
  const fs::path out = scratch("ctrl_c"), log = scratch("ctrl_c.log");
  const pid_t pid = spawn_run(cfg, out, log, {"--set", "output.figures=true"});
  ASSERT_GT(pid, 0);
  // stdout is unbuffered: the line is in the log as soon as it is printed.
  bool finished = false;
  for (int k = 0; k < 60000 && !finished; ++k) {
    finished = read(log).find("finished at t = ") != std::string::npos;
    if (!finished) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_TRUE(finished) << read(log);
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  const std::string printed = read(log);
  ASSERT_TRUE(WIFEXITED(status)) << printed;
  EXPECT_EQ(WEXITSTATUS(status), 130) << printed;
  EXPECT_NE(printed.find("interrupted after the simulation finished"), std::string::npos) << printed;
  EXPECT_NE(printed.find("polygran resume " + out.string()), std::string::npos) << printed;
  const int drawn = fs::exists(out / "figures")
                        ? static_cast<int>(std::distance(fs::directory_iterator(out / "figures"), fs::directory_iterator()))
                        : 0;
  EXPECT_LT(drawn, 7) << "every figure was drawn after the Ctrl-C";
  const Result resumed = polygran("resume " + quote(out.string()));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_TRUE(fs::exists(out / "metrics.json"));
  EXPECT_TRUE(fs::exists(out / "figures" / "crater.png"));
  EXPECT_TRUE(fs::exists(out / "figures" / "speed.png"));
}

// GNU timeout -s INT signals the program and then its process group: two
// SIGINTs microseconds apart. The run takes them for one request: it writes
// its checkpoint, exits 130 and resumes. (Whether the second arrives after
// the first was handled is up to the scheduler, so this end-to-end check
// need not fail with a handler that a second signal kills; the handler's own
// test, InterruptDeathTest.TheSameRequestDeliveredTwiceAtOnceOnlySetsTheFlag,
// does.)
TEST(Cli, TwoSigintsAtOnceAsTimeoutSendsThemStopTheRunWithItsCheckpoint) {
  const fs::path cfg = write_config("tiny_two_sigints", kTiny);
  const fs::path out = scratch("two_sigints");
  const pid_t pid = spawn_run(cfg, out);
  ASSERT_GT(pid, 0);
  for (int k = 0; k < 600 && !fs::exists(out / "frames" / "particles_000002.vtp"); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  kill(pid, SIGINT);
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_TRUE(fs::exists(out / "checkpoint.pgc"));
  const Result resumed = polygran("resume " + quote(out.string()));
  EXPECT_EQ(resumed.exit_code, 0) << resumed.output;
}

TEST(Cli, ResumeAfterSigtermEqualsTheUninterruptedRun) {
  const fs::path cfg = write_config("tiny_resume", kTiny);
  const fs::path straight = scratch("straight"), broken = scratch("broken");
  ASSERT_EQ(polygran("run " + quote(cfg.string()) + " --out " + quote(straight.string())).exit_code, 0);

  // Start the same run, stop it with SIGTERM once a few frames exist.
  const pid_t pid = spawn_run(cfg, broken);
  ASSERT_GT(pid, 0);
  for (int k = 0; k < 600 && !fs::exists(broken / "frames" / "particles_000004.vtp"); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << "SIGTERM must end the run cleanly";
  ASSERT_EQ(WEXITSTATUS(status), 130) << "interrupted runs exit with 130";
  ASSERT_TRUE(fs::exists(broken / "checkpoint.pgc"));
  ASSERT_FALSE(fs::exists(broken / "metrics.json")) << "the run ended before the signal";

  // The crater figure of an interrupted run's last frame is measured from
  // that frame's files (the checkpoint is later): drawn if the stopper had
  // been removed by then, else refused by name, naming why, and left out of
  // "all". Which of the two, the checkpoint's opening time and the last
  // frame's time say (analyze writes the first, series.pvd lists the second).
  if (kWithVis) {
    ASSERT_EQ(polygran("analyze " + quote(broken.string())).exit_code, 0);
    std::smatch opened_at, last_time;
    const std::string metrics = read(broken / "metrics.json"), pvd = read(broken / "series.pvd");
    ASSERT_TRUE(std::regex_search(metrics, opened_at,
                                  std::regex(R"re("stopper_opened_at"\s*:\s*\{[^}]*"value"\s*:\s*([^\s,}]+))re")))
        << metrics;
    std::string t_last;
    const std::regex timestep(R"re(timestep="([^"]+)")re");
    for (auto it = std::sregex_iterator(pvd.begin(), pvd.end(), timestep); it != std::sregex_iterator(); ++it)
      t_last = (*it)[1];
    // Grains below the floor at the protocol's last look up to the last frame
    // (outflow.csv, which analyze wrote: t, below, above).
    double below_at_last_frame = 0;
    {
      std::istringstream csv(read(broken / "outflow.csv"));
      std::string line;
      std::getline(csv, line);  // header
      while (std::getline(csv, line)) {
        const double t = std::stod(line.substr(0, line.find(',')));
        if (t > std::stod(t_last) + 1e-9) break;
        below_at_last_frame = std::stod(line.substr(line.find(',') + 1));
      }
    }
    const bool expect_drawn =
        opened_at[1] != "null" && std::stod(t_last) > std::stod(opened_at[1]) && below_at_last_frame > 0;
    const Result crater = polygran("render " + quote(broken.string()) + " --what crater");
    if (expect_drawn) {
      EXPECT_EQ(crater.exit_code, 0) << crater.output;
      EXPECT_TRUE(fs::exists(broken / "figures" / "crater.png")) << crater.output;
    } else {
      EXPECT_EQ(crater.exit_code, 2) << crater.output;
      EXPECT_NE(crater.output.find("before the stopper was removed"), std::string::npos) << crater.output;
    }
    const bool drawn = crater.exit_code == 0;
    fs::remove_all(broken / "figures");
    const Result all = polygran("render " + quote(broken.string()));
    EXPECT_EQ(all.exit_code, 0) << all.output;
    EXPECT_TRUE(fs::exists(broken / "figures" / "layers.png"));
    EXPECT_EQ(fs::exists(broken / "figures" / "crater.png"), drawn);
  }

  // The same interrupted run as one of a sweep's, analysed meanwhile (which
  // writes a metrics.json): the sweep run again continues it to the end.
  const fs::path sweep = scratch("sweep_of_interrupted");
  fs::create_directories(sweep);
  fs::copy(broken, sweep / "law.k_coh=0", fs::copy_options::recursive);
  ASSERT_EQ(polygran("analyze " + quote((sweep / "law.k_coh=0").string())).exit_code, 0);
  const Result continued =
      polygran("sweep " + quote(cfg.string()) + " --vary law.k_coh=0 --out " + quote(sweep.string()));
  ASSERT_EQ(continued.exit_code, 0) << continued.output;
  EXPECT_EQ(continued.output.find("kept (already finished)"), std::string::npos) << continued.output;
  EXPECT_EQ(read(sweep / "law.k_coh=0" / "checkpoint.pgc"), read(straight / "checkpoint.pgc"))
      << "the sweep did not continue the interrupted run to its end";

  // A limit lowered below the time the interrupted run has reached is
  // refused by name (it would end on a state it never evaluated), and the
  // folder is left as it was.
  const fs::path shortened = scratch("broken_shortened");
  fs::copy(broken, shortened, fs::copy_options::recursive);
  std::string toml = read(shortened / "config.toml");
  toml = std::regex_replace(toml, std::regex(R"(max_time = [^\n]*)"), "max_time = 0.001");
  std::ofstream(shortened / "config.toml") << toml;
  const std::string checkpoint_before = read(shortened / "checkpoint.pgc");
  const Result short_limit = polygran("resume " + quote(shortened.string()));
  EXPECT_EQ(short_limit.exit_code, 2) << short_limit.output;
  EXPECT_NE(short_limit.output.find("run.max_time = 0.001 s is below the time the run has reached"),
            std::string::npos)
      << short_limit.output;
  EXPECT_EQ(read(shortened / "checkpoint.pgc"), checkpoint_before);

  const Result resumed = polygran("resume " + quote(broken.string()));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_EQ(read(broken / "checkpoint.pgc"), read(straight / "checkpoint.pgc"))
      << "the final state differs from the uninterrupted run";
  EXPECT_EQ(read(broken / "series.pvd"), read(straight / "series.pvd"));
  EXPECT_EQ(read(broken / "metrics.json"), read(straight / "metrics.json"));
}

// The [analysis] keys say how a run is measured, not how it runs: edited in
// a finished run's config.toml, `analyze` measures with them.
TEST(Cli, AnalyzeMeasuresWithTheAnalysisKeysOfTheRunFolder) {
  const fs::path cfg = write_config("tiny_reanalysed", kTiny);
  const fs::path out = scratch("reanalysed");
  ASSERT_EQ(polygran("run " + quote(cfg.string()) + " --out " + quote(out.string())).exit_code, 0);
  auto metric = [&](const std::string& key) {
    const std::string m = read(out / "metrics.json");
    const std::regex value("\"" + key + "\": \\{[^}]*\"value\": ([-0-9.e+]+)");
    std::smatch found;
    return std::regex_search(m, found, value) ? std::stod(found[1].str()) : -1.0;
  };
  EXPECT_EQ(metric("floor_threshold"), 0.0);
  EXPECT_LE(metric("bin_width_A"), 0.5);
  std::string config = read(out / "config.toml");
  for (const auto& [from, to] : {std::pair<std::string, std::string>{"floor_threshold = 0.0", "floor_threshold = 1.0"},
                                 {"bin_width = 0.5", "bin_width = 0.25"}}) {
    const auto at = config.find(from);
    ASSERT_NE(at, std::string::npos) << config;
    config.replace(at, from.size(), to);
  }
  std::ofstream(out / "config.toml") << config;
  const Result again = polygran("analyze " + quote(out.string()));
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_EQ(metric("floor_threshold"), 1.0);
  EXPECT_LE(metric("bin_width_A"), 0.25);
  EXPECT_GT(metric("bin_width_A"), 0.2);
  // The checkpoint's state needs no frame file: with one deleted (old frames
  // thinned to save space) the run is measured as before; only that frame,
  // asked for, is an error naming its file.
  const std::string measured = read(out / "metrics.json");
  fs::remove(out / "frames" / "contacts_000001.vtp");
  const Result thinned = polygran("analyze " + quote(out.string()));
  EXPECT_EQ(thinned.exit_code, 0) << thinned.output;
  EXPECT_EQ(read(out / "metrics.json"), measured);
  const Result missing = polygran("analyze " + quote(out.string()) + " --frame 1");
  EXPECT_EQ(missing.exit_code, 1) << missing.output;
  EXPECT_NE(missing.output.find("contacts_000001.vtp"), std::string::npos) << missing.output;
  EXPECT_EQ(read(out / "metrics.json"), measured) << "a refused analysis leaves the metrics alone";
}

// A sweep interrupted in its first run (one run at a time) exits with 130
// and writes a table whose status column tells the interrupted run from the
// ones it never started.
TEST(Cli, AnInterruptedSweepMarksTheRunsItNeverStarted) {
  const fs::path cfg = write_config("tiny_sweep_interrupted", kTiny);
  const fs::path out = scratch("sweep_interrupted");
  const pid_t pid = spawn_polygran({"sweep", cfg.string(), "--vary", "law.k_coh=0,1e3,2e3", "--out", out.string(),
                                    "--parallel", "1"});
  ASSERT_GT(pid, 0);
  for (int k = 0; k < 600 && !fs::exists(out / "law.k_coh=0" / "frames" / "particles_000002.vtp"); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 130);
  std::istringstream table(read(out / "sweep.csv"));
  std::string header, row;
  std::getline(table, header);
  auto column = [](const std::string& line, int index) {
    std::istringstream cells(line);
    std::string cell;
    for (int k = 0; k <= index && std::getline(cells, cell, ','); ++k) {
    }
    return cell;
  };
  int status_column = -1;
  {
    std::istringstream names(header);
    std::string name;
    for (int k = 0; std::getline(names, name, ','); ++k)
      if (name == "status") status_column = k;
  }
  ASSERT_GE(status_column, 0) << header;
  std::vector<std::string> statuses;
  while (std::getline(table, row)) statuses.push_back(column(row, status_column));
  EXPECT_EQ(statuses, (std::vector<std::string>{"interrupted", "not started", "not started"}));
}

TEST(Cli, SweepWritesOneFolderPerValueAndOneTable) {
  const fs::path cfg = write_config("tiny_sweep", kTiny);
  const fs::path out = scratch("sweep");
  const Result r = polygran("sweep " + quote(cfg.string()) + " --vary law.k_coh=0,2e3 --out " + quote(out.string()) +
                            " --set output.progress_interval=0.05");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("law.k_coh=0: t = "), std::string::npos) << "each run's progress, named\n" << r.output;
  EXPECT_TRUE(fs::exists(out / "law.k_coh=0" / "metrics.json"));
  EXPECT_TRUE(fs::exists(out / "law.k_coh=2e3" / "metrics.json"));
  std::istringstream table(read(out / "sweep.csv"));
  std::string header, row;
  std::getline(table, header);
  EXPECT_NE(header.find("angle_of_repose_A[deg]"), std::string::npos) << header;
  EXPECT_NE(header.find("k_coh[N/m]"), std::string::npos) << header;
  int rows = 0;
  while (std::getline(table, row)) ++rows;
  EXPECT_EQ(rows, 2);
  // Run again: its finished runs are kept, each named so, and the table is the same.
  const std::string first_table = read(out / "sweep.csv");
  const Result again = polygran("sweep " + quote(cfg.string()) + " --vary law.k_coh=0,2e3 --out " + quote(out.string()));
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("law.k_coh=0: kept (already finished)"), std::string::npos) << again.output;
  EXPECT_NE(again.output.find("law.k_coh=2e3: kept (already finished)"), std::string::npos) << again.output;
  EXPECT_EQ(read(out / "sweep.csv"), first_table);
  // A finished run whose old frames were deleted is measured again all the
  // same: it is only read.
  fs::remove(out / "law.k_coh=0" / "frames" / "contacts_000001.vtp");
  const Result thinned = polygran("sweep " + quote(cfg.string()) + " --vary law.k_coh=0,2e3 --out " + quote(out.string()));
  ASSERT_EQ(thinned.exit_code, 0) << thinned.output;
  EXPECT_NE(thinned.output.find("law.k_coh=0: kept (already finished)"), std::string::npos) << thinned.output;
  EXPECT_EQ(read(out / "sweep.csv"), first_table);
  // Run again with other settings: refused before anything is written,
  // naming the key; the runs and the table untouched.
  const std::string run_config = read(out / "law.k_coh=0" / "config.toml");
  const Result other = polygran("sweep " + quote(cfg.string()) + " --vary law.k_coh=0,2e3 --out " +
                                quote(out.string()) + " --set law.mu=0.1");
  EXPECT_EQ(other.exit_code, 2) << other.output;
  EXPECT_NE(other.output.find("law.mu = 0.1, the run was started with 0.6"), std::string::npos) << other.output;
  EXPECT_EQ(read(out / "law.k_coh=0" / "config.toml"), run_config);
  EXPECT_EQ(read(out / "sweep.csv"), first_table);
  for (const std::string& command : {"resume " + quote(out.string()), "analyze " + quote(out.string()),
                                    "run " + quote(cfg.string()) + " --out " + quote(out.string())}) {
    const Result r = polygran(command);
    EXPECT_EQ(r.exit_code, 2) << command << r.output;
    EXPECT_NE(r.output.find("a sweep folder"), std::string::npos) << r.output;
  }
  EXPECT_EQ(read(out / "sweep.csv"), first_table);
  // A --set of the varied key would be overruled unseen by every value.
  const Result overruled = polygran("sweep " + quote(cfg.string()) + " --vary law.k_coh=0,2e3 --out " +
                                    quote(out.string()) + " --set law.k_coh=5");
  EXPECT_EQ(overruled.exit_code, 2) << overruled.output;
  EXPECT_NE(overruled.output.find("--set law.k_coh=5: sets the key the sweep varies"), std::string::npos)
      << overruled.output;
  // The thread count changes no result, and --parallel overruled it unseen
  // (sweep.csv gave the value 1 for the run named run.threads=2).
  const fs::path threads_out = scratch("sweep_threads");
  const Result threads = polygran("sweep " + quote(cfg.string()) + " --vary run.threads=1,2 --out " +
                                  quote(threads_out.string()));
  EXPECT_EQ(threads.exit_code, 2) << threads.output;
  EXPECT_NE(threads.output.find("--vary run.threads: the thread count changes no result"), std::string::npos)
      << threads.output;
  EXPECT_FALSE(fs::exists(threads_out));
  // A sweep analyses every run (its table is their metrics): a run set not to
  // be analysed is refused, whichever it is, before any run starts.
  const fs::path unanalysed_out = scratch("sweep_unanalysed");
  for (const std::string args : {" --vary law.k_coh=0,2e3 --set output.analysis=false",
                                 " --vary output.analysis=true,false"}) {
    const Result unanalysed = polygran("sweep " + quote(cfg.string()) + args + " --out " + quote(unanalysed_out.string()));
    EXPECT_EQ(unanalysed.exit_code, 2) << args << "\n" << unanalysed.output;
    EXPECT_NE(unanalysed.output.find("output.analysis = false"), std::string::npos) << unanalysed.output;
    EXPECT_FALSE(fs::exists(unanalysed_out)) << args << ": a refused sweep wrote its folder";
  }
  if (kWithVis) {
    const Result render = polygran("render " + quote(out.string()) + " --what crater");
    EXPECT_EQ(render.exit_code, 2) << "a sweep folder's plots take no --what\n" << render.output;
  }
  // A bad value is refused before any run starts.
  const fs::path out2 = scratch("sweep_bad");
  const Result bad = polygran("sweep " + quote(cfg.string()) + " --vary law.k_coh=0,-5 --out " + quote(out2.string()));
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.output.find("--vary law.k_coh=-5"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(out2));
  const Result twice = polygran("sweep " + quote(cfg.string()) + " --vary law.k_coh=1,1 --out " + quote(out2.string()));
  EXPECT_NE(twice.exit_code, 0);
  EXPECT_NE(twice.output.find("given twice"), std::string::npos) << twice.output;
  EXPECT_FALSE(fs::exists(out2));
  // A value the scene refuses (no room under the outlet) is refused before
  // the run of the other value is spent.
  const Result no_room = polygran("sweep " + quote(cfg.string()) + " --vary crater.collect_depth=8,0.1 --out " +
                                  quote(out2.string()));
  EXPECT_EQ(no_room.exit_code, 2) << no_room.output;
  EXPECT_NE(no_room.output.find("with --vary crater.collect_depth=0.1: "), std::string::npos) << no_room.output;
  EXPECT_NE(no_room.output.find("must leave room for the particles under the outlet"), std::string::npos)
      << no_room.output;
  EXPECT_FALSE(fs::exists(out2)) << "a refused sweep ran or wrote something";
  // One key per sweep: a second --vary is named, not taken for the first.
  // (Options before the file: each --vary takes one value, not the file.)
  const Result two_keys = polygran("sweep --vary law.k_coh=0,1e3 --vary law.mu=0.3,0.6 " + quote(cfg.string()) +
                                   " --out " + quote(out2.string()));
  EXPECT_EQ(two_keys.exit_code, 2) << two_keys.output;
  EXPECT_NE(two_keys.output.find("--vary law.k_coh=0,1e3 --vary law.mu=0.3,0.6: a sweep varies one key"),
            std::string::npos)
      << two_keys.output;
  EXPECT_FALSE(fs::exists(out2));
}

// sweep.csv's value column holds the value as the configuration read it:
// 1_000 is a TOML number as 1000 is.
TEST(Cli, ASweepTableHoldsTheValuesAsTheConfigurationReadThem) {
  const fs::path cfg = write_config("tiny_pile_sweep",
                                    "[run]\nscene = \"pile\"\nmax_time = 0.001\n[pile]\nwidth = 4\nrows = 1\n"
                                    "[output]\nfigures = false\n");
  const fs::path out = scratch("sweep_toml_numbers");
  const Result r = polygran("sweep " + quote(cfg.string()) + " --vary law.k_coh=1_000,2_500.5 --out " +
                            quote(out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::istringstream table(read(out / "sweep.csv"));
  std::string header, row;
  std::getline(table, header);
  std::vector<std::string> starts;
  while (std::getline(table, row)) starts.push_back(row.substr(0, row.find(",finished")));
  EXPECT_EQ(starts, (std::vector<std::string>{"law.k_coh=1_000,law.k_coh=1_000,1000",
                                              "law.k_coh=2_500.5,law.k_coh=2_500.5,2500.5"}))
      << read(out / "sweep.csv");
}

// Spaces around a sweep's value are not part of it: "0, 1e3" names the runs
// of "0,1e3", whose folders and rows they are.
TEST(Cli, SpacesAroundASweepValueAreNotPartOfIt) {
  const fs::path cfg = write_config("tiny_pile_sweep_spaces", kTinyPile);
  const fs::path out = scratch("sweep_spaces");
  const Result r = polygran("sweep " + quote(cfg.string()) + " --vary 'law.k_coh= 0 , 1e3' --out " + quote(out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::vector<std::string> runs;
  for (const fs::directory_entry& e : fs::directory_iterator(out))
    if (e.is_directory()) runs.push_back(e.path().filename().string());
  std::sort(runs.begin(), runs.end());
  EXPECT_EQ(runs, (std::vector<std::string>{"law.k_coh=0", "law.k_coh=1e3"}));
  const std::string table = read(out / "sweep.csv");
  EXPECT_NE(table.find("\nlaw.k_coh=1e3,law.k_coh=1e3,1000,finished,"), std::string::npos) << table;
  const Result again = polygran("sweep " + quote(cfg.string()) + " --vary law.k_coh=0,1e3 --out " + quote(out.string()));
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("law.k_coh=0: kept (already finished)"), std::string::npos) << again.output;
  EXPECT_NE(again.output.find("law.k_coh=1e3: kept (already finished)"), std::string::npos) << again.output;
  EXPECT_EQ(read(out / "sweep.csv"), table);
}

// A sweep folder holds one sweep, its table and plots made of its runs: a
// sweep there of another key, or of the same key without some of its values,
// would replace them with ones without those runs. It is refused before any
// run starts, the folder as it was; the same sweep again, or with more
// values, continues it.
TEST(Cli, ASweepThatWouldLeaveOutTheRunsOfItsFolderIsRefused) {
  const fs::path cfg = write_config("tiny_pile_sweep_folder", kTinyPile);
  const fs::path out = scratch("sweep_folder");
  const std::string sweep = "sweep " + quote(cfg.string()) + " --out " + quote(out.string());
  const Result first = polygran(sweep + " --vary law.k_coh=0,1e3");
  ASSERT_EQ(first.exit_code, 0) << first.output;
  auto files = [&out]() {
    std::map<std::string, std::string> contents;
    for (const fs::directory_entry& e : fs::recursive_directory_iterator(out))
      if (e.is_regular_file()) contents[fs::relative(e.path(), out).string()] = read(e.path());
    return contents;
  };
  const std::map<std::string, std::string> made = files();
  const Result other_key = polygran(sweep + " --vary law.mu=0.3,0.6");
  EXPECT_EQ(other_key.exit_code, 2) << other_key.output;
  EXPECT_NE(other_key.output.find(out.string() + ": holds the runs of a sweep of law.k_coh (law.k_coh=0, "
                                  "law.k_coh=1e3), and --vary law.mu=0.3,0.6 is a sweep of law.mu"),
            std::string::npos)
      << other_key.output;
  EXPECT_NE(other_key.output.find("expected --vary law.k_coh=... to continue or extend that sweep, or another --out"),
            std::string::npos)
      << other_key.output;
  EXPECT_TRUE(files() == made) << "a refused sweep changed its folder";
  const Result fewer = polygran(sweep + " --vary law.k_coh=0,2e3");
  EXPECT_EQ(fewer.exit_code, 2) << fewer.output;
  EXPECT_NE(fewer.output.find(out.string() + ": holds runs of a sweep of law.k_coh that --vary law.k_coh=0,2e3 "
                              "leaves out (law.k_coh=1e3)"),
            std::string::npos)
      << fewer.output;
  EXPECT_NE(fewer.output.find("expected --vary with their values too (1e3)"),
            std::string::npos)
      << fewer.output;
  EXPECT_TRUE(files() == made) << "a refused sweep changed its folder";
  const Result more = polygran(sweep + " --vary law.k_coh=0,1e3,2e3");
  ASSERT_EQ(more.exit_code, 0) << more.output;
  EXPECT_NE(more.output.find("law.k_coh=1e3: kept (already finished)"), std::string::npos) << more.output;
  const std::string table = read(out / "sweep.csv");
  for (const std::string row : {"\nlaw.k_coh=0,", "\nlaw.k_coh=1e3,", "\nlaw.k_coh=2e3,"})
    EXPECT_NE(table.find(row), std::string::npos) << table;
}

// The thread count asked for leaves no trace in the files: the checkpoint,
// the series and the metrics are the same byte for byte. (kTiny's 44
// particles compute on one thread whatever is asked, below
// min_particles_per_thread; computing on two threads is tested by the World
// tests': Determinism, ResumeEqualsUninterrupted, TangentialSprings.)
TEST(Cli, TheThreadCountLeavesNoTraceInTheFiles) {
  const fs::path cfg = write_config("tiny_threads", kTiny);
  const fs::path one = scratch("threads_1"), two = scratch("threads_2");
  // (--set before the file: it takes one value, not the file as a second.)
  ASSERT_EQ(polygran("run --set run.threads=1 " + quote(cfg.string()) + " --out " + quote(one.string())).exit_code, 0);
  ASSERT_EQ(polygran("run " + quote(cfg.string()) + " --set run.threads=2 --out " + quote(two.string())).exit_code, 0);
  for (const char* file : {"checkpoint.pgc", "series.pvd", "metrics.json", "frames/particles_000010.vtp"})
    EXPECT_EQ(read(one / file), read(two / file)) << file;
  // Numbers that read as the same value are one value of a sweep.
  const Result same = polygran("sweep " + quote(cfg.string()) + " --vary law.k_coh=0,0.0 --out " +
                               quote(scratch("sweep_same_value").string()));
  EXPECT_EQ(same.exit_code, 2) << same.output;
  EXPECT_NE(same.output.find("the values 0 and 0.0 are the same value"), std::string::npos) << same.output;
  // A pile's frames are not measured as a crater's: a usage error.
  const fs::path pile = write_config("tiny_pile_analyze",
                                     "[run]\nscene = \"pile\"\nmax_time = 0.002\n[pile]\nwidth = 6\nrows = 1\n"
                                     "[output]\nfigures = false\n");
  const fs::path pile_out = scratch("pile_analyze");
  ASSERT_EQ(polygran("run " + quote(pile.string()) + " --out " + quote(pile_out.string())).exit_code, 0);
  const Result frame = polygran("analyze " + quote(pile_out.string()) + " --frame -1");
  EXPECT_EQ(frame.exit_code, 2) << frame.output;
  EXPECT_NE(frame.output.find("this run is a pile"), std::string::npos) << frame.output;
  // It ended at its time limit: a longer limit written into its config.toml
  // cannot continue it, and says so instead of finishing at once.
  std::string toml = read(pile_out / "config.toml");
  const auto at = toml.find("max_time = 0.002");
  ASSERT_NE(at, std::string::npos) << toml;
  toml.replace(at, 16, "max_time = 0.004");
  std::ofstream(pile_out / "config.toml") << toml;
  const Result longer = polygran("resume " + quote(pile_out.string()));
  EXPECT_EQ(longer.exit_code, 2) << longer.output;
  EXPECT_NE(longer.output.find("finished at its time limit"), std::string::npos) << longer.output;
}

// Runs the review of the session's own changes found broken, each kept
// working: a check interval longer than the default max_time (the saved
// configuration is read back whole), a clogged hopper (its clogging figure
// drawn by name; `resume` of it, ended before its time limit, is no refusal),
// and a sweep of a free scene whose bodies changed (refused, not kept).
TEST(Cli, LongCheckIntervalsClogsAndFreeBodiesSurviveTheirRunsBeingReadBack) {
  // `polygran run` of `toml` (written as NAME.toml) into the folder NAME.
  auto run_named = [](const std::string& name, const std::string& toml) {
    const fs::path out = scratch(name);
    return std::make_pair(out, polygran("run " + quote(write_config(name, toml).string()) + " --out " +
                                        quote(out.string())));
  };
  const char* slow_looks = R"([run]
scene = "free"
max_time = 12.0
[integration]
gravity = 0.0
dt = 1e-2
[protocol]
check_interval = 6.0
[output]
frame_interval = 1.0
figures = false
[[free.particle]]
corners = 15
radius = 0.5e-3
centre = [0.0, 0.0]
)";
  const char* clogging_hopper = R"([run]
scene = "hopper"
max_time = 0.4
[law]
k_coh = 1e5
[hopper]
outlet_width = 2.5
wall_angle = 60
fill_height = 10
[protocol]
unclog = true
max_settle_time = 0.01
clog_time = 0.005
[output]
frame_interval = 0.002
figures = false
)";
  const auto [slow_out, slow] = run_named("slow_looks", slow_looks);
  ASSERT_EQ(slow.exit_code, 0) << slow.output;
  const Result analysed = polygran("analyze " + quote(slow_out.string()));
  EXPECT_EQ(analysed.exit_code, 0) << analysed.output;

  const auto [hopper_out, clogged] = run_named("clogging_hopper", clogging_hopper);
  ASSERT_EQ(clogged.exit_code, 0) << clogged.output;
  ASSERT_NE(clogged.output.find("still clogged"), std::string::npos) << clogged.output;
  const Result again = polygran("resume " + quote(hopper_out.string()));
  EXPECT_EQ(again.exit_code, 0) << "it ended before its time limit\n" << again.output;
  if (kWithVis) {
    const Result figure = polygran("render " + quote(hopper_out.string()) + " --what clogging");
    EXPECT_EQ(figure.exit_code, 0) << figure.output;
    EXPECT_TRUE(fs::exists(hopper_out / "figures" / "clogging.png"));
  }
  // Without the unclogging test the run ends at the clog and k_coh is never
  // set to 0: there is no second panel, so the figure is left out of "all"
  // and refused by name (it was drawn with the clogged frame twice, labelled
  // "cohesion switched off").
  std::string no_unclog = clogging_hopper;
  no_unclog.replace(no_unclog.find("unclog = true"), std::string("unclog = true").size(), "unclog = false");
  const auto [kept_out, kept] = run_named("clogging_hopper_kept", no_unclog);
  ASSERT_EQ(kept.exit_code, 0) << kept.output;
  ASSERT_NE(kept.output.find("clogged"), std::string::npos) << kept.output;
  if (kWithVis) {
    const Result by_name = polygran("render " + quote(kept_out.string()) + " --what clogging");
    EXPECT_EQ(by_name.exit_code, 2) << by_name.output;
    EXPECT_NE(by_name.output.find("protocol.unclog = false"), std::string::npos) << by_name.output;
    const Result all = polygran("render " + quote(kept_out.string()));
    EXPECT_EQ(all.exit_code, 0) << all.output;
    EXPECT_TRUE(fs::exists(kept_out / "figures" / "layers.png"));
    EXPECT_FALSE(fs::exists(kept_out / "figures" / "clogging.png"));
  }
  // With the default frames (every 0.02 s) none lies between the opening
  // (0.01 s) and the clog (0.015 s): the first panel would be the filling
  // with the stopper in place, so the figure is refused, saying why.
  std::string sparse = clogging_hopper;
  sparse.erase(sparse.find("frame_interval = 0.002\n"), std::string("frame_interval = 0.002\n").size());
  const auto [sparse_out, sparse_run] = run_named("clogging_hopper_sparse", sparse);
  ASSERT_EQ(sparse_run.exit_code, 0) << sparse_run.output;
  if (kWithVis) {
    const Result by_name = polygran("render " + quote(sparse_out.string()) + " --what clogging");
    EXPECT_EQ(by_name.exit_code, 2) << by_name.output;
    EXPECT_NE(by_name.output.find("no frame was written between the stopper's removal"), std::string::npos)
        << by_name.output;
    EXPECT_FALSE(fs::exists(sparse_out / "figures"));
  }

  const std::string body = "[[free.particle]]\ncorners = 15\nradius = 0.5e-3\ncentre = [0.0, 0.0]\n";
  const std::string free = "[run]\nscene = \"free\"\nmax_time = 0.01\n[integration]\ndt = 1e-4\n[output]\n"
                           "figures = false\n";
  const fs::path one = write_config("free_sweep_one", free + body);
  const fs::path other = write_config("free_sweep_other", free + body + "velocity = [0.1, 0.0]\n");
  const fs::path sweep = scratch("free_sweep");
  ASSERT_EQ(polygran("sweep " + quote(one.string()) + " --vary run.seed=1,2 --out " + quote(sweep.string())).exit_code, 0);
  const Result changed = polygran("sweep " + quote(other.string()) + " --vary run.seed=1,2 --out " + quote(sweep.string()));
  EXPECT_EQ(changed.exit_code, 2) << changed.output;
  EXPECT_NE(changed.output.find("bodies differ"), std::string::npos) << changed.output;
  // A sweep of free bodies has no crater plots: render of its folder says so.
  if (kWithVis) {
    const Result render = polygran("render " + quote(sweep.string()));
    EXPECT_EQ(render.exit_code, 2) << render.output;
    EXPECT_NE(render.output.find("has no crater columns"), std::string::npos) << render.output;
    EXPECT_FALSE(fs::exists(sweep / "figures"));
  }
}

// A pile of one row, 0.01 s, three frames, no figures, run into a scratch folder.
fs::path tiny_pile_run(const std::string& name) {
  const fs::path cfg = write_config("tiny_" + name,
                                    "[run]\nscene = \"pile\"\nmax_time = 0.01\n[pile]\nwidth = 6\nrows = 1\n"
                                    "[output]\nframe_interval = 0.005\nfigures = false\n");
  const fs::path out = scratch(name);
  const Result r = polygran("run " + quote(cfg.string()) + " --out " + quote(out.string()));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return out;
}

// A figure a run cannot have, asked for by name, is a usage error (2), and
// a damaged frame file an error naming it (1); neither leaves a figures folder.
TEST(Cli, RenderRefusesWhatARunCannotHaveAndDamagedFrames) {
  if (!kWithVis) GTEST_SKIP() << "built without the vis layer";
  const fs::path out = tiny_pile_run("pile_render");
  ASSERT_TRUE(fs::exists(out / "checkpoint.pgc"));
  for (const char* kind : {"crater", "clogging", "outflow", "\"\"", "layers,crater"}) {
    const Result r = polygran("render " + quote(out.string()) + " --what " + kind);
    EXPECT_EQ(r.exit_code, 2) << kind << "\n" << r.output;
    EXPECT_FALSE(fs::exists(out / "figures")) << kind;
  }
  // A frame file missing (old frames deleted) that a figure of the request
  // reads: the error names it before any figure is written (the layers
  // figure was written, then the animation stopped at the missing frame).
  const fs::path first = out / "frames" / "contacts_000000.vtp";
  const std::string first_bytes = read(first);
  fs::remove(first);
  const Result thinned = polygran("render " + quote(out.string()) + " --what layers,animation");
  EXPECT_EQ(thinned.exit_code, 1) << thinned.output;
  EXPECT_NE(thinned.output.find("contacts_000000.vtp: no such frame file"), std::string::npos) << thinned.output;
  EXPECT_FALSE(fs::exists(out / "figures"));
  std::ofstream(first, std::ios::binary) << first_bytes;
  const fs::path frame = out / "frames" / "particles_000001.vtp";
  const std::string bytes = read(frame);
  std::ofstream(frame, std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() / 2);
  const Result r = polygran("render " + quote(out.string()) + " --what layers --frame 1");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("particles_000001.vtp: not a readable VTK XML PolyData file (truncated or corrupted"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(out / "figures"));
}

// The width (from its PNG header) of an image file.
std::pair<unsigned, unsigned> png_size(const fs::path& png) {
  const std::string b = read(png);
  auto be32 = [&](std::size_t at) {
    return (unsigned(static_cast<unsigned char>(b.at(at))) << 24) |
           (unsigned(static_cast<unsigned char>(b.at(at + 1))) << 16) |
           (unsigned(static_cast<unsigned char>(b.at(at + 2))) << 8) | unsigned(static_cast<unsigned char>(b.at(at + 3)));
  };
  return {be32(16), be32(20)};
}

// The tiny crater run to 0.2 s (draining) into a scratch folder.
fs::path short_tiny_run(const std::string& name) {
  const fs::path cfg = write_config("tiny_" + name, kTiny);
  const fs::path out = scratch(name);
  const Result r = polygran("run " + quote(cfg.string()) + " --out " + quote(out.string()) + " --set run.max_time=0.2");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return out;
}

// "all" draws every figure of a run but the animation, which is drawn when
// asked for: its frames 960 px wide by default, --width wide when given,
// never for one --frame.
TEST(Cli, RenderDrawsTheAnimationOnlyWhenAskedFor) {
  if (!kWithVis) GTEST_SKIP() << "built without the vis layer";
  const fs::path out = tiny_pile_run("pile_animation");
  ASSERT_TRUE(fs::exists(out / "checkpoint.pgc"));
  const Result all = polygran("render " + quote(out.string()));
  ASSERT_EQ(all.exit_code, 0) << all.output;
  EXPECT_TRUE(fs::exists(out / "figures" / "layers.png"));
  EXPECT_FALSE(fs::exists(out / "figures" / "frames"));
  // The animation covers the whole run: a frame asked for with it alone
  // would be ignored, and is refused.
  const Result framed = polygran("render " + quote(out.string()) + " --what animation,outflow --frame 1");
  EXPECT_EQ(framed.exit_code, 2) << framed.output;
  EXPECT_NE(framed.output.find("cover the whole run and take no --frame"), std::string::npos) << framed.output;
  EXPECT_FALSE(fs::exists(out / "figures" / "frames"));
  const Result animation = polygran("render " + quote(out.string()) + " --what animation");
  ASSERT_EQ(animation.exit_code, 0) << animation.output;
  EXPECT_EQ(png_size(out / "figures" / "frames" / "frame_000000.png").first, 960u);
  const Result narrow = polygran("render " + quote(out.string()) + " --what animation --width 320");
  ASSERT_EQ(narrow.exit_code, 0) << narrow.output;
  EXPECT_EQ(png_size(out / "figures" / "frames" / "frame_000000.png").first, 320u);
}

// --width sizes the plots too (4:3), and the kinds may be listed with spaces.
TEST(Cli, RenderWidthSizesThePlotsAsWellAsTheScenes) {
  if (!kWithVis) GTEST_SKIP() << "built without the vis layer";
  const fs::path out = short_tiny_run("render_width");
  const Result r = polygran("render " + quote(out.string()) + " --what 'outflow, layers' --width 640");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(png_size(out / "figures" / "outflow.png"), std::make_pair(640u, 480u));
  EXPECT_EQ(png_size(out / "figures" / "layers.png").first, 640u);
}

// The crater figure (Fig. 1) of any frame after the stopper was removed,
// measured from that frame's files; a frame of the filling before it has no
// heaps, and asking for its crater figure says so.
TEST(Cli, TheCraterFigureOfAnEarlierFrameIsDrawnFromThatFrame) {
  if (!kWithVis) GTEST_SKIP() << "built without the vis layer";
  const fs::path out = short_tiny_run("crater_frames");
  const Result before = polygran("render " + quote(out.string()) + " --what crater --frame 0");
  EXPECT_EQ(before.exit_code, 2) << before.output;
  EXPECT_NE(before.output.find("before the stopper was removed"), std::string::npos) << before.output;
  EXPECT_FALSE(fs::exists(out / "figures"));
  const Result earlier = polygran("render " + quote(out.string()) + " --what crater --frame -2");
  ASSERT_EQ(earlier.exit_code, 0) << earlier.output;
  bool drawn = false;
  for (const auto& e : fs::directory_iterator(out / "figures"))
    drawn |= e.path().filename().string().rfind("crater_", 0) == 0;
  EXPECT_TRUE(drawn) << earlier.output;
}

// A run of a sweep that fails (a time step far too large blows it up) is
// named with its reason; the table still holds the runs that finished.
TEST(Cli, ASweepWithAFailingRunStillWritesTheTableOfTheOthers) {
  const fs::path cfg = write_config("tiny_sweep_failing", kTiny);
  const fs::path out = scratch("sweep_failing");
  const Result r = polygran("sweep " + quote(cfg.string()) + " --vary integration.dt=2e-6,1e-4 --out " +
                            quote(out.string()));
  EXPECT_EQ(r.exit_code, 4) << "the code of the failed run: the simulation stopped\n" << r.output;
  EXPECT_NE(r.output.find("integration.dt=1e-4: failed: "), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(out / "integration.dt=2e-6" / "metrics.json"));
  EXPECT_FALSE(fs::exists(out / "integration.dt=1e-4" / "metrics.json"));
  std::istringstream table(read(out / "sweep.csv"));
  std::string header, row;
  std::getline(table, header);
  std::vector<std::string> rows;
  while (std::getline(table, row)) rows.push_back(row);
  ASSERT_EQ(rows.size(), 2u);
  auto fields = [](const std::string& line) {
    std::vector<std::string> f;
    std::stringstream in(line);
    for (std::string x; std::getline(in, x, ',');) f.push_back(x);
    return f;
  };
  const std::vector<std::string> names = fields(header), done = fields(rows[0]), failed = fields(rows[1]);
  const auto angle = std::find(names.begin(), names.end(), "angle_of_repose_A[deg]") - names.begin();
  ASSERT_LT(angle, static_cast<long>(names.size())) << header;
  ASSERT_EQ(done.size(), names.size());
  ASSERT_EQ(failed.size(), names.size());
  EXPECT_EQ(done[0], "integration.dt=2e-6");
  EXPECT_NE(done[angle], "nan") << "the finished run's row: " << rows[0];
  EXPECT_EQ(failed[0], "integration.dt=1e-4");
  // The varied value as a number and each run's status, so that a failure is
  // told from a run whose quantities were not measurable.
  ASSERT_GE(names.size(), 4u);
  EXPECT_EQ(names[2], "value[s]");
  EXPECT_EQ(names[3], "status");
  EXPECT_EQ(std::stod(done[2]), 2e-6);
  EXPECT_EQ(std::stod(failed[2]), 1e-4);
  EXPECT_EQ(done[3], "finished");
  EXPECT_EQ(failed[3], "failed");
  for (std::size_t k = 4; k < failed.size(); ++k) EXPECT_EQ(failed[k], "nan") << names[k];
}

// A sweep of a key other than k_coh is plotted against that key: the x values
// of its plots are the key's values, and its legends name the key. Its plots
// are drawn although one run failed (the exit code is still the failure's).
TEST(Cli, ASweepOfAnotherKeyIsPlottedAgainstThatKeyAndDrawsThePlotsOfTheRunsThatFinished) {
  const fs::path cfg = write_config("tiny_sweep_mu", kTiny);
  const fs::path out = scratch("sweep_mu");
  const Result r = polygran("sweep " + quote(cfg.string()) + " --vary law.mu=0.3,0.9 --out " + quote(out.string()) +
                            " --set run.max_time=0.12 --set output.figures=true --parallel 1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(out / "figures" / "fig6_angle_of_repose_AB.png")) << r.output;
  const std::string table = read(out / "sweep.csv");
  EXPECT_NE(table.find("\nlaw.mu=0.3,law.mu=0.3,0.29999999999999999,finished,"), std::string::npos) << table;
  EXPECT_NE(table.find("\nlaw.mu=0.9,law.mu=0.9,0.90000000000000002,finished,"), std::string::npos) << table;
  // A failing run (a time step far too large) leaves the others' plots.
  const fs::path failing = scratch("sweep_dt_failing");
  const Result f = polygran("sweep " + quote(cfg.string()) + " --vary integration.dt=2e-6,1e-4 --out " +
                            quote(failing.string()) + " --set run.max_time=0.12 --set output.figures=true --parallel 1");
  EXPECT_EQ(f.exit_code, 4) << f.output;
  EXPECT_TRUE(fs::exists(failing / "figures" / "fig6_angle_of_repose_AB.png")) << f.output;
}

}  // namespace
