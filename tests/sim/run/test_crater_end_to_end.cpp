// The draining crater end to end (issue 4): without cohesion both side
// angles are those of a dry granulate and equal; strong cohesion steepens
// them; a narrow outlet with strong cohesion clogs and flows again once
// k_coh is set to zero (paper Section 5, Fig. 8).
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>

#include "run/analyze.h"
#include "run/config.h"
#include "run/runner.h"

namespace polygran {
namespace {

namespace fs = std::filesystem;

struct CraterOutcome {
  double angle_A = 0, angle_B = 0, angle_C = 0;
  bool clog = false, resumed = false;
  double discharged = 0;
};

double value(const analysis::MetricList& m, const std::string& name) {
  for (const auto& x : m)
    if (x.name == name) return x.value.is_boolean() ? x.value.get<bool>() : (x.value.is_null() ? NAN : x.value.get<double>());
  ADD_FAILURE() << "no metric " << name;
  return NAN;
}

// A small crater filled 10 d high with polydisperse 15-gons (the monodisperse
// ones order on a triangular lattice, paper Section 3).
CraterOutcome run_crater(const std::string& name, const std::vector<std::string>& extra) {
  std::vector<std::string> sets = {"crater.box_width=24", "crater.fill_height=10", "crater.outlet_width=10",
                                   "crater.collect_depth=14", "particles.polydispersity=0.25",
                                   "run.max_time=1.2", "output.frame_interval=0.1",
                                   "protocol.static_hold=0.03"};
  sets.insert(sets.end(), extra.begin(), extra.end());
  const Config c = parse_config("", name, sets);
  // One folder per process: ctest runs the tests of this file side by side.
  const fs::path dir = fs::temp_directory_path() / ("polygran_e2e_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  Run run = Run::start(c, dir);
  EXPECT_EQ(run.advance(), Run::Stop::finished);
  const analysis::MetricList m = analyze_run(run);
  CraterOutcome o;
  o.angle_A = value(m, "angle_of_repose_A");
  o.angle_B = value(m, "angle_of_repose_B");
  o.angle_C = value(m, "angle_of_repose_C");
  o.clog = value(m, "clog_detected") != 0;
  o.resumed = value(m, "unclogged_after_k_coh_zero") != 0;
  o.discharged = value(m, "discharged");
  fs::remove_all(dir);
  return o;
}

// The dry crater is shared by two tests.
const CraterOutcome& dry_crater() {
  static const CraterOutcome dry = run_crater("dry", {"law.k_coh=0"});
  return dry;
}

TEST(CraterEndToEnd, DryCraterHasEqualSideAnglesOfADryGranulate) {
  const CraterOutcome& dry = dry_crater();
  EXPECT_FALSE(dry.clog);
  // Dry frictional polygons: the paper and experiments give 20-23 degrees for
  // large systems; a box of 24 diameters scatters more. Sensible: 15-40.
  EXPECT_GT(dry.angle_A, 15.0);
  EXPECT_LT(dry.angle_A, 40.0);
  EXPECT_GT(dry.angle_B, 15.0);
  EXPECT_LT(dry.angle_B, 40.0);
  // Mirror-symmetric set-up: the two sides agree within the scatter of a
  // 7-diameter slope (one particle of height over its base is ~8 degrees).
  EXPECT_NEAR(dry.angle_A, dry.angle_B, 8.0);
  // Region C lies below the side angles (paper Fig. 7).
  EXPECT_LT(dry.angle_C, 0.5 * (dry.angle_A + dry.angle_B));
}

TEST(CraterEndToEnd, StrongCohesionSteepensTheSides) {
  const CraterOutcome& dry = dry_crater();
  // 3e4 N/m in a 24-diameter box: cohesion strong against the weight of the
  // slope (the paper's strong regime is reached at larger k_coh in its
  // 160-diameter box, since cohesive slopes "fail in depth").
  const CraterOutcome wet = run_crater("wet", {"law.k_coh=3e4"});
  const double a_dry = 0.5 * (dry.angle_A + dry.angle_B), a_wet = 0.5 * (wet.angle_A + wet.angle_B);
  EXPECT_GT(a_wet, a_dry + 10.0) << "dry " << a_dry << " deg, cohesive " << a_wet << " deg";
}

TEST(CraterEndToEnd, NarrowCohesiveOutletClogsAndFlowsAgainWithoutCohesion) {
  // An outlet of 6 diameters, above the dry clogging width of 5-6 (paper
  // Section 5), glued shut by strong cohesion.
  const CraterOutcome o = run_crater("clog", {"law.k_coh=5e4", "crater.box_width=20",
                                              "crater.outlet_width=6", "protocol.unclog=true"});
  EXPECT_TRUE(o.clog);
  EXPECT_TRUE(o.resumed);
  EXPECT_GT(o.discharged, 20.0);
}

}  // namespace
}  // namespace polygran
