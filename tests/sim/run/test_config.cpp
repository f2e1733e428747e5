// Configurations: every class of bad input gets a message naming the place,
// the key, what was found and what was expected; the reference in docs/ is
// the registry; the resolved configuration reads back to itself.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "../../support/scratch_dir.h"
#include "run/config.h"
#include "run/runner.h"

namespace polygran {
namespace {

std::string error_of(const std::string& toml, const std::vector<std::string>& sets = {}) {
  try {
    parse_config(toml, "test.toml", sets);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

void expect_all(const std::string& message, const std::vector<std::string>& parts) {
  ASSERT_FALSE(message.empty()) << "expected an error";
  for (const std::string& p : parts) EXPECT_NE(message.find(p), std::string::npos) << message << "\n  lacks: " << p;
}

TEST(Config, DefaultsAreThePapersValues) {
  const Config c = parse_config("", "empty");
  const WorldSettings s = c.world_settings();
  EXPECT_DOUBLE_EQ(s.law.youngs_modulus, 1e7);
  EXPECT_DOUBLE_EQ(s.dt, 2e-6);
  EXPECT_DOUBLE_EQ(s.law.mu, 0.6);
  EXPECT_DOUBLE_EQ(s.gravity.y(), -9.81);
  EXPECT_DOUBLE_EQ(c.particle_spec().density, 5000.0);
  EXPECT_DOUBLE_EQ(2.0 * c.particle_spec().radius, 1e-3);
}

TEST(Config, SyntaxErrorNamesFileAndLine) {
  expect_all(error_of("[law]\nk_coh = = 3\n"), {"test.toml:2", "syntax"});
}

TEST(Config, UnknownKeyNamesLineAndNearestKey) {
  expect_all(error_of("[law]\nmu = 0.5\nk_cho = 1e5\n"), {"test.toml:3", "law.k_cho", "law.k_coh"});
  expect_all(error_of("[crater]\noutlet = 3\n"), {"crater.outlet", "crater.outlet_width"});
  expect_all(error_of("[lw]\nk_coh = 1\n"), {"lw.k_coh", "law.k_coh"});
}

TEST(Config, WrongTypeNamesKeyFoundAndExpected) {
  expect_all(error_of("[law]\nk_coh = \"strong\"\n"), {"test.toml:2", "law.k_coh", "a string", "a number"});
  expect_all(error_of("[particles]\ncorners = 15.5\n"), {"particles.corners", "an integer"});
  expect_all(error_of("[protocol]\nunclog = 1\n"), {"protocol.unclog", "boolean"});
}

TEST(Config, OutOfRangeNamesKeyValueAndRange) {
  expect_all(error_of("[law]\nmu = -0.1\n"), {"law.mu", "-0.1", "[0, 100]"});
  expect_all(error_of("[integration]\ndt = 0\n"), {"integration.dt", "(0, 0.01]"});
  expect_all(error_of("[particles]\ncorners = 2\n"), {"particles.corners", "[3, 128]"});
  expect_all(error_of("[run]\nscene = \"hopper2\"\n"), {"run.scene", "one of", "\"crater\""});
}

// A check of two keys names where each value came from, and leads with the
// place of the one that was given: a run.max_time given on the command line
// was blamed on the file, where neither key was.
TEST(Config, TwoKeysInConflictNameWhereEachValueCameFrom) {
  expect_all(error_of("[run]\nseed = 2\n", {"run.max_time=1e-9"}),
             {"--set run.max_time=1e-9: key 'protocol.check_interval' = 0.001 (the default) is longer than "
              "run.max_time = 1e-09 (--set run.max_time=1e-9)"});
  expect_all(error_of("[protocol]\ncheck_interval = 6.0\n"),
             {"test.toml:2: key 'protocol.check_interval' = 6.0 (test.toml:2) is longer than run.max_time = 5.0 "
              "(the default)"});
  expect_all(error_of("", {"integration.dt=0.005"}),
             {"--set integration.dt=0.005: key 'protocol.check_interval' = 0.001 (the default) is shorter than the "
              "time step integration.dt = 0.005 (--set integration.dt=0.005)"});
}

TEST(Config, ImpossibleGeometryIsRefused) {
  expect_all(error_of("[crater]\nbox_width = 20\noutlet_width = 25\n"),
             {"crater.outlet_width", "leaves no floor", "crater.box_width"});
  expect_all(error_of("[crater]\nfill_height = 0.5\n"), {"crater.fill_height", "no row"});
  expect_all(error_of("[run]\nscene = \"pile\"\n[pile]\nwidth = 1\n"), {"pile.width", "no particle"});
}

TEST(Config, FramesAndLooksComeAtMostOncePerStep) {
  expect_all(error_of("[output]\nframe_interval = 1e-7\n"),
             {"test.toml:2", "output.frame_interval", "1e-07", "integration.dt = 2e-06", "at least 2e-06"});
  expect_all(error_of("", {"protocol.check_interval=1e-3", "integration.dt=2e-3"}),
             {"--set protocol.check_interval=1e-3", "shorter than the time step"});
  EXPECT_EQ(error_of("[output]\nframe_interval = 2e-6\n"), "");  // one frame per step is allowed
}

TEST(Config, OverridesAreValidatedLikeTheFile) {
  const Config c = parse_config("", "x", {"law.k_coh=2e5", "run.scene=pile", "crater.box_width=50"});
  EXPECT_DOUBLE_EQ(c.real("law.k_coh"), 2e5);
  EXPECT_EQ(c.text("run.scene"), "pile");
  expect_all(error_of("", {"law.kcoh=1"}), {"--set law.kcoh=1", "law.k_coh"});
  expect_all(error_of("", {"law.k_coh=abc"}), {"--set law.k_coh=abc", "not valid TOML"});
  expect_all(error_of("", {"law.mu=-1"}), {"law.mu", "out of range"});
}

TEST(Config, ResolvedTomlReadsBackToTheSameValues) {
  const Config c = parse_config(
      "[law]\nk_coh = 123456.789\n[run]\nscene = \"free\"\n[[free.particle]]\ncorners = 5\n"
      "radius = 1e-3\ncentre = [0.0, 0.01]\n[[free.wall]]\npoints = [[-1.0, -1.0], [1.0, -1.0], [1.0, 0.0], [-1.0, 0.0]]\nname = \"floor\"\n",
      "a.toml");
  const Config back = parse_config(to_toml(c), "resolved.toml");
  EXPECT_EQ(back.values, c.values);
  ASSERT_EQ(back.free_particles.size(), 1u);
  ASSERT_EQ(back.free_walls.size(), 1u);
  EXPECT_EQ(back.free_walls[0].name, "floor");
  for (std::size_t k = 0; k < c.free_particles[0].corners.size(); ++k)
    EXPECT_EQ(back.free_particles[0].corners[k], c.free_particles[0].corners[k]);
}

TEST(Config, FreeBodiesWithUnknownKeysAreRefused) {
  expect_all(error_of("[run]\nscene = \"free\"\n[[free.particle]]\ncorner = 5\n"),
             {"test.toml:4", "free.particle.corner", "corners"});
  expect_all(error_of("[run]\nscene = \"free\"\n"), {"free.particle"});
}

// A hand-placed body's values are checked where they are read: nothing
// nonsensical is replaced by a default or wrapped into range.
struct BadBody {
  const char* name;
  const char* lines;  // after "corners/radius/centre" defaults are given below
  std::vector<std::string> parts;
};
class FreeBodyValues : public ::testing::TestWithParam<BadBody> {};
TEST_P(FreeBodyValues, NonsenseIsRefusedWithKeyValueAndExpectation) {
  const BadBody& b = GetParam();
  expect_all(error_of(std::string("[run]\nscene = \"free\"\n[[free.particle]]\n") + b.lines), b.parts);
}
INSTANTIATE_TEST_SUITE_P(
    Cases, FreeBodyValues,
    ::testing::Values(
        BadBody{"NegativeDensity", "corners = 5\nradius = 1e-3\ncentre = [0.0, 0.0]\ndensity = -5.0\n",
                {"test.toml:7", "free.particle.density", "-5", "> 0"}},
        BadBody{"ZeroDensity", "corners = 5\nradius = 1e-3\ncentre = [0.0, 0.0]\ndensity = 0.0\n",
                {"free.particle.density", "> 0"}},
        BadBody{"MissingCentre", "corners = 5\nradius = 1e-3\n", {"test.toml:3", "centre"}},
        BadBody{"CornersBeyondInt", "corners = 4294967311\nradius = 1e-3\ncentre = [0.0, 0.0]\n",
                {"test.toml:4", "free.particle.corners", "4294967311", "[3, 128]"}},
        BadBody{"NegativeLayer", "corners = 5\nradius = 1e-3\ncentre = [0.0, 0.0]\nlayer = -7\n",
                {"free.particle.layer", "-7"}},
        BadBody{"NanAngularVelocity", "corners = 5\nradius = 1e-3\ncentre = [0.0, 0.0]\nangular_velocity = nan\n",
                {"free.particle.angular_velocity", "nan", "finite"}},
        BadBody{"InfiniteVelocity", "corners = 5\nradius = 1e-3\ncentre = [0.0, 0.0]\nvelocity = [inf, 0.0]\n",
                {"free.particle.velocity", "finite"}},
        // The corners of points are in the world frame: a centre, radius or
        // angle beside them would be dropped unseen.
        BadBody{"CentreBesidePoints", "points = [[0.0, 0.0], [1e-3, 0.0], [0.0, 1e-3]]\ncentre = [5.0, 5.0]\n",
                {"test.toml:5", "free.particle.centre", "given by points", "one form"}},
        BadBody{"AngleBesidePoints", "points = [[0.0, 0.0], [1e-3, 0.0], [0.0, 1e-3]]\nangle = 1.0\n",
                {"test.toml:5", "free.particle.angle", "given by points"}},
        BadBody{"RadiusBesidePoints", "radius = 3.0\npoints = [[0.0, 0.0], [1e-3, 0.0], [0.0, 1e-3]]\n",
                {"test.toml:4", "free.particle.radius", "given by points"}}),
    [](const ::testing::TestParamInfo<BadBody>& i) { return std::string(i.param.name); });

// A value set on the command line is named as such, also by the checks
// that relate several keys; a non-finite number is called that.
TEST(Config, CommandLineValuesAreNamedByTheirSet) {
  expect_all(error_of("[crater]\nbox_width = 22\n", {"crater.outlet_width=30"}),
             {"--set crater.outlet_width=30", "leaves no floor"});
  expect_all(error_of("[crater]\nbox_width = 22\noutlet_width = 30\n"), {"test.toml:3", "leaves no floor"});
  expect_all(error_of("", {"run.max_time=inf"}), {"--set run.max_time=inf", "not a finite number", "> 0"});
  expect_all(error_of("", {"output.analysis=yes"}), {"--set output.analysis=yes", "boolean"});
  // A second assignment smuggled in after a line break is not dropped unseen.
  expect_all(error_of("", {"law.k_coh=5\nrun.seed=3"}), {"--set law.k_coh=5", "more than one TOML assignment"});
  expect_all(error_of("", {"run=3"}), {"--set run=3", "'run' is a table, not a key", "'run."});
}

// Messages echo numbers as written, not with the noise of 17 digits.
TEST(Config, NumbersInMessagesAreTheShortestThatReadBack) {
  expect_all(error_of("[integration]\ndt = -1e-6\n"), {"= -1e-06", "integration.dt"});
  const std::string m = error_of("[integration]\ndt = -1e-6\n");
  EXPECT_EQ(m.find("9999"), std::string::npos) << m;
}

TEST(Config, ReferenceInDocsListsEveryKeyWithItsDefault) {
  std::ifstream in(std::string(POLYGRAN_SOURCE_DIR) + "/docs/configuration.md");
  ASSERT_TRUE(in) << "docs/configuration.md is missing";
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), config_reference_markdown())
      << "docs/configuration.md is stale: regenerate it with `polygran keys --markdown`";
  for (const KeySpec& k : config_keys()) EXPECT_NE(text.str().find("`" + k.key + "`"), std::string::npos) << k.key;
}

TEST(Config, EveryShippedConfigurationParses) {
  const std::filesystem::path data = std::filesystem::path(POLYGRAN_SOURCE_DIR) / "data";
  int count = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(data)) {
    if (entry.path().extension() != ".toml") continue;
    EXPECT_NO_THROW(load_config(entry.path().string())) << entry.path();
    ++count;
  }
  EXPECT_GE(count, 4);
}

TEST(Run, RejectedConfigurationWritesNothing) {
  const testing::ScratchDir scratch("rejected_run");
  const auto& dir = scratch.path();
  // Two polygons placed one inside the other: a configuration error, caught
  // before any file is written.
  const Config c = parse_config(
      "[run]\nscene = \"free\"\n[[free.particle]]\ncorners = 6\nradius = 1e-3\ncentre = [0.0, 0.0]\n"
      "[[free.particle]]\ncorners = 6\nradius = 0.2e-3\ncentre = [0.0, 0.0]\n",
      "inside.toml");
  try {
    Run::start(c, dir);
    ADD_FAILURE() << "the start should be refused";
  } catch (const ConfigError& e) {
    // The cause is the placement, not the time step (which is the paper's).
    const std::string m = e.what();
    EXPECT_NE(m.find("inside.toml: the scene cannot start"), std::string::npos) << m;
    EXPECT_NE(m.find("one lies entirely inside the other"), std::string::npos) << m;
    EXPECT_NE(m.find("overlap as they were placed"), std::string::npos) << m;
    EXPECT_EQ(m.find("too large"), std::string::npos) << m;
  }
  EXPECT_FALSE(std::filesystem::exists(dir));
}

// A folder the run cannot use (a file where its frames/ folder goes, a
// folder where its config.toml goes) is refused and left as it was.
TEST(Run, AStartThatCannotWriteItsFilesLeavesTheFolderAsItWas) {
  namespace fs = std::filesystem;
  const Config c = parse_config(
      "[run]\nscene = \"free\"\nmax_time = 0.001\n[[free.particle]]\ncorners = 6\nradius = 1e-3\n"
      "centre = [0.0, 0.0]\n",
      "one.toml");
  auto listing = [](const fs::path& dir) {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  };
  for (const char* blocker : {"frames", "config.toml"}) {
    const testing::ScratchDir scratch("blocked_run_" + std::string(blocker));
    const fs::path& dir = scratch.path();
    fs::create_directories(dir);
    if (std::string(blocker) == "frames") std::ofstream(dir / blocker) << "not a folder";
    else fs::create_directory(dir / blocker);
    const std::vector<std::string> before = listing(dir);
    EXPECT_THROW(Run::start(c, dir), std::exception) << blocker;
    EXPECT_EQ(listing(dir), before) << blocker;
  }
}

}  // namespace
}  // namespace polygran
