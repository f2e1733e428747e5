// The draining protocol on a tiny crater: the stopper is removed once the
// filling is at rest, outflow is counted, and the protocol's state survives a
// JSON round trip exactly.
#include <gtest/gtest.h>

#include "core/state_hash.h"
#include "run/config.h"
#include "run/analyze.h"
#include "run/runner.h"

#include <unistd.h>

#include <filesystem>
#include "scenes/draining.h"

namespace polygran {
namespace {

Config tiny_crater(const std::vector<std::string>& extra = {}) {
  std::vector<std::string> sets = {"crater.box_width=10", "crater.fill_height=5", "crater.outlet_width=4",
                                   "crater.collect_depth=6", "protocol.settle_hold=0.005",
                                   "protocol.static_hold=0.02", "run.max_time=0.6"};
  sets.insert(sets.end(), extra.begin(), extra.end());
  return parse_config("", "tiny", sets);
}

TEST(Draining, StopperOpensAtRestAndParticlesFlowOut) {
  const Config c = tiny_crater();
  World w(c.world_settings());
  const auto scene = build_scene(c, w);
  ASSERT_TRUE(scene.has_value());
  DrainingProtocol protocol(*scene, c.draining());
  const int n = w.particles().size();
  ASSERT_GT(n, 20);
  while (!protocol.done() && protocol.phase() == DrainPhase::settling) {
    w.step();
    protocol.after_step(w);
  }
  ASSERT_EQ(protocol.phase(), DrainPhase::draining);
  EXPECT_TRUE(protocol.settled_by_criterion());
  EXPECT_FALSE(w.walls()[scene->stopper].active);
  EXPECT_GT(protocol.opening_pairs().size(), static_cast<std::size_t>(n));  // a packed filling
  EXPECT_EQ(protocol.below(), 0);
  for (int k = 0; k < 50000 && !protocol.done(); ++k) {
    w.step();
    protocol.after_step(w);
  }
  EXPECT_GT(protocol.below(), 0) << "nothing left the box in 0.1 s after opening";
}

TEST(Draining, StateRoundTripsExactly) {
  const Config c = tiny_crater();
  World w(c.world_settings());
  const auto scene = build_scene(c, w);
  DrainingProtocol a(*scene, c.draining());
  for (int k = 0; k < 20000; ++k) {
    w.step();
    a.after_step(w);
  }
  DrainingProtocol b(*scene, c.draining());
  b.restore_state(a.state_json());
  EXPECT_EQ(a.state_json(), b.state_json());
  EXPECT_EQ(b.series_time(), a.series_time());
  EXPECT_EQ(b.phase(), a.phase());
}

}  // namespace
}  // namespace polygran

namespace polygran {
namespace {

// The measurements of a finished run's last .vtp frame equal those of the
// live state it was written from (the same code on data read back).
TEST(FrameAnalysis, LastFrameReadBackMeasuresLikeTheLiveState) {
  const Config c = tiny_crater({"run.max_time=0.2", "output.figures=false"});
  const auto dir = std::filesystem::temp_directory_path() / ("polygran_frame_analysis_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  polygran::Run run = polygran::Run::start(c, dir);
  ASSERT_EQ(run.advance(), polygran::Run::Stop::finished);
  const analysis::MetricList live = analyze_run(run);
  const analysis::MetricList read = analyze_frame(run, run.series().frame_count() - 1);
  int compared = 0;
  for (const auto& r : read) {
    for (const auto& l : live) {
      if (l.name != r.name || r.name == "frame" || r.name == "time") continue;
      EXPECT_EQ(l.value, r.value) << r.name;
      ++compared;
    }
  }
  EXPECT_GT(compared, 30);
  std::filesystem::remove_all(dir);
}

// A finished run's analysis, read back from its last checkpoint, equals the
// live one (the checkpoint of the last step carries the contacts' details);
// a run saved between frames has none and is refused with a way forward.
TEST(FrameAnalysis, AFinishedRunAnalysesFromItsCheckpointARunSavedBetweenFramesIsRefused) {
  const Config c = tiny_crater({"run.max_time=0.2", "output.figures=false"});
  const auto dir = std::filesystem::temp_directory_path() / ("polygran_saved_analysis_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::int64_t saved_step = 0;
  {
    polygran::Run run = polygran::Run::start(c, dir);
    run.world().record_contact_details(false);  // as advance() does between frames
    while (run.world().wall_contacts().size() == 0 && run.world().step_count() < 100000)
      run.world().step();
    ASSERT_GT(run.world().wall_contacts().size(), 0);
    saved_step = run.world().step_count();
    run.write_checkpoint();
  }
  {
    const polygran::Run saved = polygran::Run::resume(dir);
    try {
      analyze_run(saved);
      ADD_FAILURE() << "a run saved between frames was analysed";
    } catch (const std::runtime_error& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(dir.string()), std::string::npos) << m;
      EXPECT_NE(m.find("step " + std::to_string(saved_step) + ")"), std::string::npos) << m;
      EXPECT_NE(m.find("between two frames"), std::string::npos) << m;
      EXPECT_NE(m.find("polygran resume"), std::string::npos) << m;
    }
  }
  polygran::Run resumed = polygran::Run::resume(dir);
  ASSERT_EQ(resumed.advance(), polygran::Run::Stop::finished);
  const analysis::MetricList live = analyze_run(resumed);
  const analysis::MetricList again = analyze_run(polygran::Run::resume(dir));
  ASSERT_EQ(live.size(), again.size());
  for (std::size_t k = 0; k < live.size(); ++k) {
    EXPECT_EQ(live[k].name, again[k].name);
    EXPECT_EQ(live[k].value, again[k].value) << live[k].name;
  }
  EXPECT_GT(live.size(), 30u);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace polygran
