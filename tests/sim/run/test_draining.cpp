// The draining protocol on a tiny crater: the stopper is removed once the
// filling is at rest, outflow is counted, and the protocol's state survives a
// JSON round trip exactly.
#include <gtest/gtest.h>

#include "core/state_hash.h"
#include "io/checkpoint.h"
#include "io/interrupt.h"
#include "run/config.h"
#include "run/analyze.h"
#include "run/runner.h"
#include "analysis/frame_reader.h"

#include <nlohmann/json.hpp>

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkPolyData.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include "scenes/draining.h"
#include "../../support/scratch_dir.h"

namespace polygran {
namespace {

using testing::ScratchDir;

Config tiny_crater(const std::vector<std::string>& extra = {}) {
  std::vector<std::string> sets = {"crater.box_width=10", "crater.fill_height=5", "crater.outlet_width=4",
                                   "crater.collect_depth=6", "protocol.settle_hold=0.005",
                                   "protocol.static_hold=0.02", "run.max_time=0.6"};
  sets.insert(sets.end(), extra.begin(), extra.end());
  return parse_config("", "tiny", sets);
}

// A strongly cohesive filling over a 15-diameter outlet clogs at once (the
// paper: k_coh > 2e5 N/m clogs outlets of 15-20 diameters). In this one a
// grain glued to an edge of the outlet rocks across the floor line with
// growing swings (the crossing-midpoint force point, docs/ARCHITECTURE.md):
// the count below the floor goes up and down while nothing leaves. Each rise
// counted as outflow, and the clog went undetected to the time limit (0.6 s
// here; 2 s in a longer run).
TEST(Draining, AGrainRockingAcrossTheFloorLineDoesNotHideAClog) {
  const Config c = parse_config("", "rocking", {"crater.box_width=40", "crater.fill_height=10",
                                                "crater.outlet_width=15", "crater.collect_depth=14",
                                                "particles.polydispersity=0.25", "law.k_coh=2e5",
                                                "protocol.max_settle_time=0.4", "protocol.static_hold=0.03",
                                                "run.seed=1", "run.max_time=0.6"});
  World w(c.world_settings());
  const auto scene = build_scene(c, w);
  ASSERT_TRUE(scene.has_value());
  DrainingProtocol protocol(*scene, c.draining());
  while (!protocol.done()) {
    w.step();
    protocol.after_step(w);
  }
  const std::vector<double>& below = protocol.series_below();
  ASSERT_GT(protocol.opening_time(), 0.0);
  // The precondition of the case: the count fell back at least once.
  bool fell = false;
  for (std::size_t k = 1; k < below.size(); ++k) fell |= below[k] < below[k - 1];
  ASSERT_TRUE(fell) << "no grain crossed back over the floor line: the case no longer tests the rocking";
  EXPECT_EQ(protocol.outcome(), DrainOutcome::clogged) << to_string(protocol.outcome());
  EXPECT_LT(protocol.clog_detected_time(), protocol.opening_time() + c.draining().clog_time + 0.05);
  EXPECT_LE(*std::max_element(below.begin(), below.end()), 1.0) << "nothing left but the rocking grain";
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

// The unclogging test (paper Fig. 8): from the clog k_coh falls to 0 over
// protocol.unclog_ramp (0.02 s), reaching it at the first look at or after
// the ramp's end; the flow counts as resumed once protocol.unclog_particles
// more grains (3 by default) are below the floor than at the clog, and the
// outlet as still clogged once twice protocol.clog_time (0.1 s) has passed
// without since k_coh reached 0, or once the filling has rested for
// protocol.static_hold since then: a clog at rest while cohesion still
// weakens is not judged, and that rest does not count. The protocol is put
// into the unclogging phase through its state, at a look at t = 0.5 s of a
// filling at rest: its series has one look at the clog, s seconds ago, with
// nothing below the floor; k_coh reached 0 at the ramp's end if that has
// passed; the filling has rested for r seconds (r = 0: from this look); and
// k grains are moved below the floor for this look.
struct UnclogCase {
  const char* name;
  int left_since;        // grains below the floor now, less those at the clog
  double since_clog;     // s
  double static_hold;    // s (protocol.static_hold)
  double at_rest_for;    // s
  bool resumed, done;
};

void PrintTo(const UnclogCase& c, std::ostream* os) { *os << c.name; }

class UnclogVerdict : public ::testing::TestWithParam<UnclogCase> {};

// The state of p in its unclogging test at a look at `now`: the stopper
// removed 0.1 s before a clog `since_clog` ago, one look at the clog with
// nothing below the floor and 20 grains over the outlet.
nlohmann::json unclogging_state(const DrainingProtocol& p, double now, double since_clog) {
  nlohmann::json j = nlohmann::json::parse(p.state_json());
  j["phase"] = static_cast<int>(DrainPhase::unclogging);
  j["next_check"] = now;
  j["opening_time"] = now - since_clog - 0.1;
  j["clog_time"] = now - since_clog;
  j["t"] = std::vector<double>{now - since_clog};
  j["below"] = std::vector<double>{0};
  j["above"] = std::vector<double>{20};
  return j;
}

TEST_P(UnclogVerdict, FlowResumedAtUnclogParticlesStillCloggedAfterTwiceTheClogTime) {
  const UnclogCase& u = GetParam();
  const Config c = tiny_crater({"protocol.unclog=true", "protocol.static_hold=" + std::to_string(u.static_hold)});
  World w(c.world_settings());
  const auto scene = build_scene(c, w);
  DrainingProtocol p(*scene, c.draining());
  const double now = 0.5, ramp = c.draining().unclog_ramp;  // before run.max_time (0.6 s)
  w.set_clock(now, 250000);
  nlohmann::json j = unclogging_state(p, now, u.since_clog);
  j["cohesion_off_at"] = u.since_clog > ramp + 1e-9 ? now - u.since_clog + ramp : -1.0;
  j["rest_since"] = u.at_rest_for > 0.0 ? now - u.at_rest_for : -1.0;
  p.restore_state(j.dump());
  for (int k = 0; k < u.left_since; ++k)
    w.particles().position[k].y() = scene->geometry.y_floor - 2.0 * scene->diameter;
  p.after_step(w);
  ASSERT_EQ(p.below(), u.left_since);
  EXPECT_EQ(p.flow_resumed(), u.resumed);
  EXPECT_EQ(p.done(), u.done);
  if (u.done) {
    EXPECT_EQ(p.outcome(), DrainOutcome::still_clogged);
  }
  EXPECT_EQ(p.cohesion_off(), u.since_clog >= ramp - 1e-9);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, UnclogVerdict,
    ::testing::Values(UnclogCase{"ThreeGrainsLeftIsResumed", 3, 0.05, 0.02, 0.0, true, false},
                      UnclogCase{"TwoGrainsLeftIsNot", 2, 0.05, 0.02, 0.0, false, false},
                      UnclogCase{"StillWaitingOneAndAHalfClogTimesAfterTheRamp", 0, 0.17, 0.02, 0.0, false, false},
                      UnclogCase{"StillCloggedTwoClogTimesAfterTheRamp", 0, 0.22, 0.02, 0.0, false, true},
                      UnclogCase{"AtRestDuringTheRampIsNotJudged", 0, 0.01, 0.0, 0.01, false, false},
                      UnclogCase{"AtRestAfterTheRampIsStillClogged", 0, 0.03, 0.0, 0.0, false, true},
                      // At rest through the ramp, which ends at this look: the rest counts from here.
                      UnclogCase{"AtRestThroughTheRampCountsFromItsEnd", 0, 0.02, 0.01, 0.02, false, false},
                      UnclogCase{"AtRestForStaticHoldSinceTheRampIsStillClogged", 0, 0.035, 0.01, 0.015, false, true}),
    [](const ::testing::TestParamInfo<UnclogCase>& i) { return std::string(i.param.name); });

// run.max_time inside the ramp, with k_coh not yet 0 and no flow: the test
// was cut short and has no verdict (time_limit, not still_clogged).
TEST(Draining, ATimeLimitInTheUnclogRampIsNoVerdict) {
  const Config c = tiny_crater({"protocol.unclog=true"});
  World w(c.world_settings());
  const auto scene = build_scene(c, w);
  DrainingProtocol p(*scene, c.draining());
  const double now = 0.6;  // run.max_time
  w.set_clock(now, 300000);
  nlohmann::json j = unclogging_state(p, now, 0.01);
  j["k_coh_at_clog"] = 1e4;
  p.restore_state(j.dump());
  p.after_step(w);
  ASSERT_TRUE(p.done());
  EXPECT_EQ(p.outcome(), DrainOutcome::time_limit) << to_string(p.outcome());
  EXPECT_FALSE(p.cohesion_off());
}

// Every field of the state is restored, not only those a settling run has
// set: a state in the unclogging phase whose flow resumed, each field given a
// value other than its default, reads back to the same text.
TEST(Draining, EveryFieldOfTheStateIsRestored) {
  const Config c = tiny_crater();
  World w(c.world_settings());
  const auto scene = build_scene(c, w);
  DrainingProtocol a(*scene, c.draining());
  nlohmann::json j = nlohmann::json::parse(a.state_json());
  j["phase"] = static_cast<int>(DrainPhase::unclogging);
  j["outcome"] = static_cast<int>(DrainOutcome::unclogged);
  j["next_check"] = 0.321;
  j["rest_since"] = 0.3;
  j["opening_time"] = 0.12;
  j["settled_by_criterion"] = true;
  j["clog_time"] = 0.25;
  j["k_coh_at_clog"] = 2e5;
  j["cohesion_off_at"] = 0.27;
  j["flow_resumed"] = true;
  j["ended_at_time_limit"] = true;
  j["opening_pairs"] = std::vector<std::pair<int, int>>{{0, 1}, {2, 5}};
  j["t"] = std::vector<double>{0.1, 0.2};
  j["below"] = std::vector<double>{3, 11};
  j["above"] = std::vector<double>{20, 19};
  ASSERT_EQ(j.size(), nlohmann::json::parse(a.state_json()).size()) << "a field of the state is not set above";
  DrainingProtocol b(*scene, c.draining());
  b.restore_state(j.dump());
  EXPECT_EQ(nlohmann::json::parse(b.state_json()), j);
  EXPECT_TRUE(b.flow_resumed());
  EXPECT_TRUE(b.ended_at_time_limit());
  EXPECT_EQ(b.clog_detected_time(), 0.25);
}

// The outflow bookkeeping is derived from the looks' series, not read: a
// checkpoint written when every change of the count was outflow (its
// last_outflow_time at the rocking grain's last dip, 0.05 s before this
// look) resumes by today's rule, outflow a new largest count (the last at
// -0.35 s), and detects the clog of an outlet that has let nothing new
// through for 0.35 s (protocol.clog_time 0.1 s). With the stored time it
// would wait on.
TEST(Draining, AnOldCheckpointResumesByTodaysOutflowRule) {
  const Config c = tiny_crater();
  World w(c.world_settings());
  const auto scene = build_scene(c, w);
  DrainingProtocol p(*scene, c.draining());
  nlohmann::json j = nlohmann::json::parse(p.state_json());
  j["phase"] = static_cast<int>(DrainPhase::draining);
  j["next_check"] = 0.0;
  j["opening_time"] = -0.5;
  j["t"] = std::vector<double>{-0.45, -0.35, -0.25, -0.15, -0.05};
  j["below"] = std::vector<double>{0, 1, 0, 1, 0};
  j["above"] = std::vector<double>{20, 20, 20, 20, 20};
  j["last_outflow_time"] = -0.05;  // the old rule's, ignored
  j["last_below"] = 0;
  j["below_at_clog"] = 0;
  p.restore_state(j.dump());
  w.set_wall_active(scene->stopper, false);
  p.after_step(w);
  ASSERT_EQ(p.below(), 0);
  ASSERT_GT(p.above_outlet(), 0);
  EXPECT_EQ(p.clog_detected_time(), 0.0);
  EXPECT_EQ(p.outcome(), DrainOutcome::clogged);
}

}  // namespace
}  // namespace polygran

namespace polygran {
namespace {

// The measurements of a finished run's last .vtp frame equal those of the
// live state it was written from (the same code on data read back).
TEST(FrameAnalysis, LastFrameReadBackMeasuresLikeTheLiveState) {
  const Config c = tiny_crater({"run.max_time=0.2", "output.figures=false"});
  const ScratchDir scratch("frame_analysis");
  const auto& dir = scratch.path();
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
  // The frame reads back as the state it was written from: centres,
  // velocities and radii to the bit (Float64 arrays).
  const FrameSnapshot snapshot = read_frame(dir, run.series().frame_count() - 1);
  const Particles& p = run.world().particles();
  ASSERT_EQ(static_cast<int>(snapshot.position.size()), p.size());
  for (int k = 0; k < p.size(); ++k) {
    EXPECT_EQ(snapshot.position[k], p.position[k]) << "particle " << k;
    EXPECT_EQ(snapshot.velocity[k], p.velocity[k]) << "particle " << k;
    EXPECT_EQ(snapshot.radius[k], p.radius[k]) << "particle " << k;
  }
  // Frame 0 shows the filling before the stopper was removed: no heaps.
  const analysis::MetricList first = analyze_frame(run, 0);
  for (const auto& x : first) {
    if (x.name.rfind("angle_of_repose_", 0) == 0) {
      EXPECT_TRUE(x.value.is_null()) << x.name << " = " << x.value;
    }
  }
  for (const auto& x : read) {
    if (x.name == "angle_of_repose_A") {
      EXPECT_FALSE(x.value.is_null()) << "the last frame's heaps";
    }
  }
}

// A frame shows the contacts of the state it shows: the frame written at the
// look that removes the stopper has no contact with it. (Removing a wall
// leaves the last evaluation's contacts, made with it; the frame evaluates
// them again first, as the next step would have.)
TEST(Frames, NoContactWithAWallTheSameFrameShowsRemoved) {
  // A frame at every look of the protocol, so one is written at the look
  // that removes the stopper.
  const Config c = tiny_crater({"run.max_time=0.1", "output.figures=false", "output.analysis=false",
                                "output.frame_interval=0.001", "protocol.check_interval=0.001"});
  const ScratchDir scratch("frames_walls");
  const auto& dir = scratch.path();
  polygran::Run run = polygran::Run::start(c, dir);
  ASSERT_EQ(run.advance(), polygran::Run::Stop::finished);
  int removals_seen = 0;
  bool was_active = true;
  for (int f = 0; f < run.series().frame_count(); ++f) {
    const auto walls = read_polydata_file(run.series().frame_path(2, f));
    vtkDataArray* active = walls->GetCellData()->GetArray("active");
    ASSERT_NE(active, nullptr);
    const FrameSnapshot frame = read_frame(dir, f);
    int stopper = -1;
    for (vtkIdType w = 0; w < walls->GetNumberOfCells(); ++w)
      if (run.world().walls()[static_cast<std::size_t>(w)].name == "stopper") stopper = static_cast<int>(w);
    ASSERT_GE(stopper, 0);
    const bool is_active = active->GetTuple1(stopper) != 0;
    if (was_active && !is_active) ++removals_seen;
    was_active = is_active;
    for (const analysis::ContactSample& k : frame.contacts) {
      if (k.j >= 0) continue;
      const int w = -1 - k.j;
      EXPECT_NE(active->GetTuple1(w), 0) << "frame " << f << ": a contact of particle " << k.i
                                         << " with wall " << w << ", removed in that frame";
    }
  }
  EXPECT_EQ(removals_seen, 1) << "the stopper is removed within the run, in one frame";
}

const nlohmann::json& value_of(const analysis::MetricList& m, const std::string& name) {
  for (const analysis::Metric& x : m)
    if (x.name == name) return x.value;
  throw std::out_of_range("no metric " + name);
}

// The metrics of a run of `c` to its end, in the folder `dir` (the caller's
// ScratchDir, so that it is kept when the caller's assertions fail); with
// `last_frame`, also `analyze --frame`'s of its last frame.
analysis::MetricList metrics_of_finished_run(const Config& c, const ScratchDir& dir,
                                             analysis::MetricList* last_frame = nullptr) {
  polygran::Run run = polygran::Run::start(c, dir.path());
  EXPECT_EQ(run.advance(), polygran::Run::Stop::finished);
  analysis::MetricList m = analyze_run(run);
  if (last_frame) *last_frame = analyze_frame(run, run.series().frame_count() - 1);
  return m;
}

// A run that reaches run.max_time while the filling settles never removed the
// stopper: it has no opening time (null, not a number that reads as a time),
// no outflow, no heaps, and no crater state to tabulate: its contacts are the
// closed filling's, which a sweep's plots would have shown beside the drained
// craters of the other values (the status says why).
TEST(FrameAnalysis, ARunEndedWhileSettlingHasNoOpeningTime) {
  const ScratchDir dir("never_opened");
  polygran::Run run = polygran::Run::start(tiny_crater({"run.max_time=0.01", "output.figures=false"}), dir.path());
  ASSERT_EQ(run.advance(), polygran::Run::Stop::finished);
  EXPECT_EQ(run.experiment().status(), "done (time limit, before the stopper was removed)");
  const analysis::MetricList m = analyze_run(run);
  EXPECT_TRUE(value_of(m, "stopper_opened_at").is_null()) << value_of(m, "stopper_opened_at");
  EXPECT_EQ(value_of(m, "time_limit_reached"), true);
  EXPECT_EQ(value_of(m, "settled_before_opening"), false);
  EXPECT_TRUE(value_of(m, "outflow_rate").is_null());
  EXPECT_EQ(value_of(m, "discharged"), 0.0);
  // No heaps yet: the flat top of the filling has no angle of repose.
  for (const char* name : {"angle_of_repose_A", "angle_of_repose_B", "angle_of_repose_AB", "angle_fit_A",
                           "base_length_B", "slope_area_A", "raggedness_rms_AB", "heap_C_height"})
    EXPECT_TRUE(value_of(m, name).is_null()) << name << " = " << value_of(m, name);
  for (const char* name : {"contact_count", "contact_length_mean", "contacts_per_particle_ABC",
                           "contact_persistence_all"})
    EXPECT_TRUE(value_of(m, name).is_null()) << name << " = " << value_of(m, name);
  EXPECT_NEAR(value_of(m, "particle_diameter").get<double>(), 1e-3, 1e-15);
}

// An outlet that clogs before any grain has left the box leaves the filling's
// outlines: no heaps (Eq. 0.2 would give the full box some 60-70 deg), and
// the clog is reported.
TEST(FrameAnalysis, ACraterThatClogsBeforeAnyGrainLeftHasNoHeaps) {
  const ScratchDir dir("clogged_at_once");
  analysis::MetricList frame;
  const analysis::MetricList m = metrics_of_finished_run(
      tiny_crater({"law.k_coh=2e5", "crater.outlet_width=3", "protocol.clog_time=0.03", "output.figures=false"}),
      dir, &frame);
  ASSERT_FALSE(value_of(m, "stopper_opened_at").is_null());
  ASSERT_EQ(value_of(m, "discharged"), 0.0);
  EXPECT_EQ(value_of(m, "clog_detected"), true);
  for (const char* name : {"angle_of_repose_A", "angle_of_repose_B", "angle_of_repose_AB", "raggedness_rms_AB"}) {
    EXPECT_TRUE(value_of(m, name).is_null()) << name << " = " << value_of(m, name);
    // The same state measured from its frame's files (`analyze --frame`).
    EXPECT_TRUE(value_of(frame, name).is_null()) << "frame: " << name << " = " << value_of(frame, name);
  }
}

// A hopper's run ends once every grain has left through the outlet: its
// measurements are the outflow and clogging, and the discharged grains need
// not come to rest on the collecting floor first (a crater waits for heap C).
TEST(Hopper, EndsDrainedOnceEveryGrainHasLeft) {
  const Config c = parse_config("", "tiny_hopper",
                                {"run.scene=\"hopper\"", "hopper.outlet_width=6", "hopper.fill_height=6",
                                 "run.max_time=1.5", "output.figures=false"});
  const ScratchDir scratch("hopper");
  const auto& dir = scratch.path();
  polygran::Run run = polygran::Run::start(c, dir);
  ASSERT_EQ(run.advance(), polygran::Run::Stop::finished);
  const analysis::MetricList m = analyze_run(run);
  EXPECT_EQ(value_of(m, "discharged"), value_of(m, "particles"));
  EXPECT_EQ(value_of(m, "drained"), true);
  EXPECT_EQ(value_of(m, "time_limit_reached"), false);
  EXPECT_LT(value_of(m, "time").get<double>(), 1.0);
}

// The clock is a sum of steps of dt, which falls off the decimal grid by its
// rounding (0.8 s of 2e-6 s steps sums to 0.79999999999243): the run still
// ends on the step nearest run.max_time, with its frames every
// frame_interval and no extra frame a step after the last. Both experiments:
// the settling of a pile and the crater, here stopped while it settles.
class TimeLimit : public ::testing::TestWithParam<std::string> {};

TEST_P(TimeLimit, EndsOnTheStepNearestItWithFramesOnTheirGrid) {
  const bool pile = GetParam() == "pile";
  const Config c =
      pile ? parse_config("", "pile to its limit",
                          {"run.scene=pile", "pile.width=6", "pile.rows=1", "run.max_time=0.8",
                           "output.frame_interval=0.02", "protocol.static_hold=10", "output.figures=false"})
           : tiny_crater({"run.max_time=0.8", "output.frame_interval=0.02", "protocol.settle_hold=10",
                          "protocol.max_settle_time=10", "output.figures=false"});
  const ScratchDir scratch("time_limit_" + GetParam());
  const auto& dir = scratch.path();
  polygran::Run run = polygran::Run::start(c, dir);
  ASSERT_EQ(run.advance(), polygran::Run::Stop::finished);
  EXPECT_EQ(run.world().step_count(), 400000);
  const std::vector<double>& times = run.series().frame_times();
  ASSERT_EQ(times.size(), 41u);
  for (std::size_t k = 0; k < times.size(); ++k) EXPECT_NEAR(times[k], 0.02 * k, 1e-6) << "frame " << k;
  const analysis::MetricList m = analyze_run(run);
  EXPECT_EQ(value_of(m, "steps"), 400000.0);
  if (!pile) {
    EXPECT_EQ(value_of(m, "time_limit_reached"), true);
  }
}

INSTANTIATE_TEST_SUITE_P(Experiments, TimeLimit, ::testing::Values("pile", "crater"));

// A pile's contact statistics carry the crater's key names.
TEST(FrameAnalysis, APilesContactStatisticsUseTheCratersKeyNames) {
  const ScratchDir dir("pile_keys");
  const analysis::MetricList m = metrics_of_finished_run(
      parse_config("", "tiny pile",
                   {"run.scene=pile", "pile.width=8", "pile.rows=2", "run.max_time=0.03", "output.figures=false"}),
      dir);
  EXPECT_GT(value_of(m, "contact_count").get<double>(), 0.0);
  EXPECT_GT(value_of(m, "contact_length_mean").get<double>(), 0.0);
  EXPECT_GT(value_of(m, "overlap_area_mean").get<double>(), 0.0);
  EXPECT_THROW(value_of(m, "mean_contact_length"), std::out_of_range);
}

// A run's analysis from its checkpoint equals that of the live state it was
// saved from: between frames (an interrupted run, whose checkpoint
// carries no contact details) and at the end (whose checkpoint carries them).
TEST(FrameAnalysis, ARunAnalysesFromItsCheckpointAsFromItsLiveState) {
  const Config c = tiny_crater({"run.max_time=0.2", "output.figures=false"});
  const ScratchDir scratch("saved_analysis");
  const auto& dir = scratch.path();
  auto expect_same = [](const analysis::MetricList& a, const analysis::MetricList& b) {
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k) {
      EXPECT_EQ(a[k].name, b[k].name);
      EXPECT_EQ(a[k].value, b[k].value) << a[k].name;
    }
    EXPECT_GT(a.size(), 30u);
  };
  {
    polygran::Run run = polygran::Run::start(c, dir);
    run.world().record_contact_details(false);  // as advance() does between frames
    while (run.world().wall_contacts().size() < 10 && run.world().step_count() < 100000)
      run.world().step();
    ASSERT_GE(run.world().wall_contacts().size(), 10);
    run.write_checkpoint();
    const polygran::Run saved = polygran::Run::resume(dir);
    ASSERT_FALSE(saved.world().wall_contacts().has_details());
    expect_same(analyze_run(run), analyze_run(saved));
  }
  polygran::Run resumed = polygran::Run::resume(dir);
  ASSERT_EQ(resumed.advance(), polygran::Run::Stop::finished);
  const analysis::MetricList live = analyze_run(resumed);
  const polygran::Run finished = polygran::Run::resume(dir);
  ASSERT_TRUE(finished.world().wall_contacts().has_details());
  expect_same(live, analyze_run(finished));
}

// A run killed right after it started, before its first periodic
// checkpoint (the default is a minute of wall-clock time away), resumes from
// the checkpoint its start wrote and ends as the uninterrupted run does.
TEST(FrameAnalysis, ARunStoppedBeforeItsFirstPeriodicCheckpointResumes) {
  namespace fs = std::filesystem;
  const Config c = tiny_crater({"run.max_time=0.05", "output.figures=false"});
  const ScratchDir scratch("early_kill");
  const auto& base = scratch.path();
  polygran::Run whole = polygran::Run::start(c, base / "whole");
  ASSERT_EQ(whole.advance(), polygran::Run::Stop::finished);
  {
    const polygran::Run started = polygran::Run::start(c, base / "killed");
    ASSERT_TRUE(fs::exists(base / "killed" / "checkpoint.pgc"));
  }  // "killed": nothing written after start
  polygran::Run resumed = polygran::Run::resume(base / "killed");
  EXPECT_EQ(resumed.world().step_count(), 0);
  ASSERT_EQ(resumed.advance(), polygran::Run::Stop::finished);
  EXPECT_GT(resumed.world().step_count(), 1000);
  EXPECT_EQ(state_hash(resumed.world()), state_hash(whole.world()));
  EXPECT_EQ(resumed.series().frame_count(), whole.series().frame_count());
}

// config.toml edited between the start and a resume: a key that shaped the
// saved state (the law, the time step) is refused with both values; how long
// the run goes on may change.
TEST(FrameAnalysis, ResumeRefusesAConfigurationThatDiffersFromTheRunsStart) {
  namespace fs = std::filesystem;
  const Config c = tiny_crater({"run.max_time=0.01", "output.figures=false", "law.k_coh=5000"});
  const ScratchDir scratch("edited_config");
  const auto& dir = scratch.path();
  { const polygran::Run started = polygran::Run::start(c, dir); }
  const auto read = [&]() {
    std::ifstream in(dir / "config.toml");
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string original = read();
  auto write_with = [&](const std::string& from, const std::string& to) {
    std::string text = original;
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    std::ofstream(dir / "config.toml") << text;
  };
  write_with("k_coh = 5000.0", "k_coh = 100000.0");
  try {
    polygran::Run::resume(dir);
    ADD_FAILURE() << "an edited law.k_coh must be refused";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("law.k_coh = 100000.0, the run was started with 5000.0"), std::string::npos) << m;
    EXPECT_NE(m.find("config.toml"), std::string::npos) << m;
  }
  write_with("max_time = 0.01", "max_time = 0.02");
  polygran::Run resumed = polygran::Run::resume(dir);
  ASSERT_EQ(resumed.advance(), polygran::Run::Stop::finished);
  EXPECT_NEAR(resumed.world().time(), 0.02, 0.5 * resumed.world().settings().dt);  // on to the new limit
}

// Looks come every protocol.check_interval, and the run ends at the first
// one at or after run.max_time. A run interrupted at t, its limit then
// lowered to just after the last look before t (so below t, but its ending
// look still ahead), resumes and ends where a run started with that limit
// ends; it is not refused as past its limit.
TEST(FrameAnalysis, ALimitBelowTheTimeReachedButBeforeTheEndingLookResumes) {
  namespace fs = std::filesystem;
  constexpr double kLooks = 0.04;  // s
  const std::vector<std::string> sets = {"protocol.check_interval=0.04", "output.figures=false",
                                         "output.progress_interval=0.05"};
  auto with = [&](std::vector<std::string> extra) {
    extra.insert(extra.end(), sets.begin(), sets.end());
    return tiny_crater(extra);
  };
  const ScratchDir scratch("past_limit");
  const auto& base = scratch.path();
  double t = 0;
  {
    polygran::Run run = polygran::Run::start(with({"run.max_time=0.5"}), base / "interrupted");
    // Reports come every 0.05 s of wall-clock time; the first after the
    // first look asks for the interrupt.
    const polygran::Run::Stop stop = run.advance([](const Progress& p) {
      if (p.time > 1.2 * 0.04) std::raise(SIGINT);
    });
    clear_interrupt();
    ASSERT_EQ(stop, polygran::Run::Stop::interrupted);
    t = run.world().time();
  }
  // The limit lies between the last look and t, more than half a step from
  // both (within half a step of a look the look counts as reaching it).
  const double last_look = std::floor(t / kLooks) * kLooks;
  ASSERT_GT(t - last_look, 4e-6) << "t = " << t << " s: interrupted at a look";
  std::ostringstream limit;
  limit.precision(17);
  limit << last_look + std::min(1e-4, 0.5 * (t - last_look));
  {
    std::ifstream in(base / "interrupted" / "config.toml");
    std::string toml(std::istreambuf_iterator<char>(in), {});
    const auto at = toml.find("max_time = 0.5");
    ASSERT_NE(at, std::string::npos) << toml;
    toml.replace(at, std::string("max_time = 0.5").size(), "max_time = " + limit.str());
    std::ofstream(base / "interrupted" / "config.toml") << toml;
  }
  polygran::Run resumed = polygran::Run::resume(base / "interrupted");
  ASSERT_EQ(resumed.advance(), polygran::Run::Stop::finished);
  polygran::Run whole = polygran::Run::start(with({"run.max_time=" + limit.str()}), base / "whole");
  ASSERT_EQ(whole.advance(), polygran::Run::Stop::finished);
  EXPECT_GT(whole.world().time(), t) << "the run with the lower limit ends at the look after t";
  EXPECT_EQ(state_hash(resumed.world()), state_hash(whole.world()));
}

// A checkpoint whose checksums hold but whose run state lacks a key (a
// hand-edited or foreign file) is a checkpoint error naming the file and the
// key, as a damaged one is, not a stray JSON exception.
class RunStateKey : public ::testing::TestWithParam<const char*> {};
TEST_P(RunStateKey, MissingIsACheckpointErrorNamingIt) {
  namespace fs = std::filesystem;
  const Config c = tiny_crater({"run.max_time=0.01", "output.figures=false"});
  const ScratchDir scratch("state_key_" + std::string(GetParam()));
  const auto& dir = scratch.path();
  { const polygran::Run started = polygran::Run::start(c, dir); }
  World w(c.world_settings());
  nlohmann::json state = nlohmann::json::parse(load_checkpoint(dir / "checkpoint.pgc", w));
  ASSERT_TRUE(state.contains(GetParam())) << state.dump();
  state.erase(GetParam());
  write_checkpoint(dir / "checkpoint.pgc", w, state.dump());
  try {
    polygran::Run::resume(dir);
    ADD_FAILURE() << "a run state without '" << GetParam() << "' must be refused";
  } catch (const CheckpointError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("checkpoint.pgc"), std::string::npos) << m;
    EXPECT_NE(m.find("'" + std::string(GetParam()) + "'"), std::string::npos) << m;
  }
}
INSTANTIATE_TEST_SUITE_P(Keys, RunStateKey, ::testing::Values("frames", "next_frame_time", "experiment"));

// A killed run has frames written after its last checkpoint. Reading it
// (analyze, render) must leave them where they are; resuming supersedes them.
TEST(FrameAnalysis, OpeningAKilledRunForReadingKeepsEveryFrame) {
  namespace fs = std::filesystem;
  const Config c = tiny_crater({"run.max_time=0.2", "output.figures=false"});
  const ScratchDir scratch("killed_open");
  const auto& dir = scratch.path();
  {
    polygran::Run run = polygran::Run::start(c, dir);
    run.write_checkpoint();  // at frame 1; the "kill" comes after the frames below
    fs::copy_file(dir / "checkpoint.pgc", dir / "early.pgc");
    ASSERT_EQ(run.advance(), polygran::Run::Stop::finished);
  }
  fs::rename(dir / "early.pgc", dir / "checkpoint.pgc");
  auto read = [](const fs::path& f) {
    std::ifstream in(f, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string pvd = read(dir / "series.pvd");
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir / "frames")) files += e.is_regular_file();
  ASSERT_GT(files, 3 * 2);

  polygran::Run opened = polygran::Run::open(dir);
  EXPECT_EQ(opened.series().frame_count(), files / 3);
  EXPECT_EQ(opened.world().step_count(), 0);
  analyze_run(opened);
  EXPECT_THROW(opened.advance(), std::logic_error);
  EXPECT_EQ(read(dir / "series.pvd"), pvd);
  int after = 0;
  for (const auto& e : fs::directory_iterator(dir / "frames")) after += e.is_regular_file();
  EXPECT_EQ(after, files);

  const polygran::Run resumed = polygran::Run::resume(dir);
  EXPECT_EQ(resumed.series().frame_count(), 1);  // the later frames are superseded
}

// The unclogging test releases a clog, it does not blow it apart. Cohesion
// holds its contacts Y A / l_c = k_coh l deep (at 2e5 N/m, 4% of a diameter):
// switched off at once they spring apart with that elastic energy. Taken to 0
// over protocol.unclog_ramp (0.02 s, some 20 contact response times) they
// unload and their energy is damped out: what the grains gain beyond the
// potential energy of their fall (kinetic energy less its value at the clog,
// less m g times the drop of every centre, the largest over 0.1 s) stays
// below a quarter of M g d, the energy that lifts the whole filling by one
// diameter. Measured: 0.16 M g d at 0.02 s, 0.13 and 0.12 at 0.05 and 0.1 s
// (the rest, whatever the ramp, is the elastic energy of the filling's weight
// and the flow's); released at once, 14.5 M g d, the control: more than 5.
// Returns that largest gain in units of M g d.
double gain_beyond_the_fall(double ramp) {
  const Config c = parse_config("", "release", {"crater.box_width=16", "crater.fill_height=6", "crater.outlet_width=5",
                                                "crater.collect_depth=14", "law.k_coh=2e5", "protocol.unclog=true",
                                                "protocol.unclog_ramp=" + std::to_string(ramp), "run.max_time=0.6"});
  World w(c.world_settings());
  const auto scene = build_scene(c, w);
  DrainingProtocol protocol(*scene, c.draining());
  while (!protocol.done() && protocol.phase() != DrainPhase::unclogging) {
    w.step();
    protocol.after_step(w);
  }
  EXPECT_EQ(protocol.phase(), DrainPhase::unclogging) << "the filling did not clog";
  const Particles& p = w.particles();
  const std::vector<Vec2> at_clog = p.position;
  const double energy_at_clog = w.kinetic_energy();
  const double g = -c.world_settings().gravity.y();
  double mass = 0.0;
  for (int i = 0; i < p.size(); ++i) mass += p.mass[i];
  double most = -1e300;
  for (int k = 0; k < 50000 && !protocol.done(); ++k) {  // 0.1 s
    w.step();
    protocol.after_step(w);
    if (k % 100 != 0) continue;
    double fall = 0.0;
    for (int i = 0; i < p.size(); ++i) fall += p.mass[i] * g * (at_clog[i].y() - p.position[i].y());
    most = std::max(most, w.kinetic_energy() - energy_at_clog - fall);
  }
  return most / (mass * g * scene->diameter);
}

TEST(Unclogging, ReleasesTheClogWithLittleMoreThanTheEnergyOfItsFall) {
  EXPECT_LT(gain_beyond_the_fall(0.02), 0.25) << "M g d, k_coh ramped to 0 over 0.02 s";
  EXPECT_GT(gain_beyond_the_fall(0.0), 5.0) << "M g d, k_coh switched off at once";
}

}  // namespace
}  // namespace polygran
