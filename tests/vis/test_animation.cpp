// Run folders: reading series.pvd and its frames, and animations of a run.
#include <cmath>

#include <gtest/gtest.h>

#include <vtkCellData.h>
#include <vtkPNGReader.h>

#include "fixtures.h"
#include "vis/animation.h"
#include "vis/frame.h"
#include "vis/scenes.h"

namespace polygran::vis {
namespace {

namespace fs = std::filesystem;
using test::Particle;

// Three frames of a small heap draining through the outlet.
fs::path falling_run(const std::string& name) {
  std::vector<FrameData> frames;
  for (int k = 0; k < 3; ++k) {
    std::vector<Particle> ps = test::heap(12, 4, 2, 0.5e-3);
    for (Particle& p : ps) {
      if (std::fabs(p.x) < 3e-3) p.y -= 3e-3 * k;
      p.vy = -0.1 * k;
      p.contacts = k + 1;
    }
    FrameData f;
    f.particles = test::make_particles(ps);
    f.walls = test::make_walls(test::crater_box(16e-3, 8e-3, 6e-3, 1e-3, -12e-3));
    f.contacts = test::make_contacts({{0, 1, -2.5e-3, 0.4e-3, -2.5e-3, 0.6e-3, 1.0 + k}});
    f.time = 0.1 * k;
    f.k_coh = 2e5;
    frames.push_back(f);
  }
  return test::write_run(test::scratch_dir(name) / "mono15_k2e5", frames);
}

TEST(RunFolder, ReadsSeriesInTimeOrder) {
  const fs::path run = falling_run("series");
  const std::vector<SeriesEntry> s = read_series(run);
  ASSERT_EQ(s.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_DOUBLE_EQ(s[static_cast<std::size_t>(k)].time, 0.1 * k);
    EXPECT_EQ(s[static_cast<std::size_t>(k)].frame, k);
    EXPECT_TRUE(fs::exists(s[static_cast<std::size_t>(k)].particles));
    EXPECT_TRUE(fs::exists(s[static_cast<std::size_t>(k)].contacts));
    EXPECT_TRUE(fs::exists(s[static_cast<std::size_t>(k)].walls));
  }
  EXPECT_THROW(read_series(run / "nope"), std::runtime_error);
}

TEST(RunFolder, LoadsAFrameWithItsFieldData) {
  const fs::path run = falling_run("load");
  const FrameData last = load_frame(run, -1);
  EXPECT_NEAR(last.time, 0.2, 1e-12);
  EXPECT_DOUBLE_EQ(last.k_coh, 2e5);
  EXPECT_EQ(last.frame, 2);
  EXPECT_EQ(last.series, "mono15_k2e5");
  ASSERT_NE(last.particles, nullptr);
  EXPECT_EQ(last.particles->GetNumberOfCells(), 12 + 10 + 8 + 6);
  EXPECT_NE(last.particles->GetCellData()->GetArray("layer"), nullptr);
  EXPECT_EQ(last.contacts->GetNumberOfCells(), 1);
  EXPECT_EQ(last.walls->GetNumberOfCells(), 6);
  EXPECT_NEAR(mean_diameter(last), 1e-3, 1e-12);
  const FrameData first = load_frame(run, 0);
  EXPECT_NEAR(first.time, 0.0, 1e-12);
  EXPECT_THROW(load_frame(run, 3), std::out_of_range);
  // What was read renders like what was built.
  EXPECT_NO_THROW(render_layers(last, FigureOptions{}));
}

// The clogging figure's panels: the last frame after the opening and before
// the clog was detected, and the first at least half a clog_time after k_coh
// reached 0 (the last frame of a run that ended sooner, if k_coh was 0
// there); -1 where none is.
struct ClogPanelCase {
  const char* name;
  int frames;            // at t = 0, 0.01, ... s
  double opening;        // s
  double detected;       // s
  double ramp;           // s from the detection to k_coh = 0
  double clog_time;      // s
  bool ended;            // the run ended (else it was interrupted)
  int clogged, released; // expected indices
};

class ClogPanelChoice : public ::testing::TestWithParam<ClogPanelCase> {};

TEST_P(ClogPanelChoice, LastFrameBeforeTheClogAndFirstHalfAClogTimeAfter) {
  const ClogPanelCase& c = GetParam();
  std::vector<SeriesEntry> series(static_cast<std::size_t>(c.frames));
  for (int k = 0; k < c.frames; ++k) {
    series[static_cast<std::size_t>(k)].time = 0.01 * k;
    series[static_cast<std::size_t>(k)].frame = k;
  }
  const ClogPanels p = clogging_panels(series, c.opening, c.detected, c.detected + c.ramp, c.clog_time, c.ended);
  EXPECT_EQ(p.clogged, c.clogged);
  EXPECT_EQ(p.released, c.released);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, ClogPanelChoice,
    ::testing::Values(
        ClogPanelCase{"BetweenFrames", 51, 0.1, 0.2347, 0.0, 0.05, true, 23, 26},
        // The frame of the detecting step is written after k_coh = 0: not a clogged one.
        ClogPanelCase{"OnAFrame", 51, 0.1, 0.24, 0.0, 0.05, true, 23, 27},
        ClogPanelCase{"RunEndedBeforeTheRelease", 26, 0.1, 0.2347, 0.0, 0.05, true, 23, 25},
        ClogPanelCase{"DetectedAtTheLastFrame", 25, 0.1, 0.24, 0.0, 0.05, true, 23, 24},
        // The frame of the opening step shows the outlet open: a clogged one.
        ClogPanelCase{"OpenedAtTheLastFrameBeforeTheClog", 51, 0.23, 0.2347, 0.0, 0.05, true, 23, 26},
        // The frames before the opening show the stopper, not a clog.
        ClogPanelCase{"NoFrameBetweenTheOpeningAndTheClog", 51, 0.231, 0.2347, 0.0, 0.05, true, -1, 26},
        // Ended before a frame after the clog: no released outlet to show.
        ClogPanelCase{"NoFrameAfterTheClog", 24, 0.1, 0.2347, 0.0, 0.05, true, 23, -1},
        // Interrupted in its unclogging test before half a clog_time: its last
        // frame is not the released outlet (the resumed run goes on).
        ClogPanelCase{"InterruptedBeforeTheRelease", 26, 0.1, 0.2347, 0.0, 0.05, false, 23, -1},
        // Half a clog_time after the end of a 0.02 s ramp: 0.2797 s.
        ClogPanelCase{"AfterTheRamp", 51, 0.1, 0.2347, 0.02, 0.05, true, 23, 28},
        ClogPanelCase{"InterruptedInTheRamp", 27, 0.1, 0.2347, 0.02, 0.05, false, 23, -1},
        // Ended (at its time limit) with k_coh still on its ramp: no frame shows it 0.
        ClogPanelCase{"EndedInTheRamp", 26, 0.1, 0.2347, 0.02, 0.05, true, 23, -1},
        ClogPanelCase{"EndedSoonAfterTheRamp", 27, 0.1, 0.2347, 0.02, 0.05, true, 23, 26}),
    [](const ::testing::TestParamInfo<ClogPanelCase>& i) { return std::string(i.param.name); });

TEST(ClogPanelChoice, AnEmptySeriesIsAnError) {
  EXPECT_THROW(clogging_panels({}, 0.0, 0.1, 0.1, 0.05, true), std::invalid_argument);
}

// Options the run cannot have are errors naming the option and the range, not
// frames silently clamped into it.
struct BadAnimation {
  const char* name;
  int first, last, every;
  const char* named;  // the option the message names
};

class AnimationOptionsOutOfRange : public ::testing::TestWithParam<BadAnimation> {};

TEST_P(AnimationOptionsOutOfRange, AreAnErrorNamingTheOption) {
  const BadAnimation& c = GetParam();
  const fs::path run = falling_run(std::string("bad_animation_") + c.name);
  AnimationOptions a;
  a.first = c.first;
  a.last = c.last;
  a.every = c.every;
  try {
    render_animation(run, run / "figures" / "frames", a);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(c.named), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(run / "figures" / "frames"));
}

INSTANTIATE_TEST_SUITE_P(Cases, AnimationOptionsOutOfRange,
                         ::testing::Values(BadAnimation{"FirstBeyondTheEnd", 3, -1, 1, "first = 3"},
                                           BadAnimation{"LastBeforeTheStart", 0, -4, 1, "last = -4"},
                                           BadAnimation{"EveryZero", 0, -1, 0, "every = 0"}),
                         [](const ::testing::TestParamInfo<BadAnimation>& i) { return std::string(i.param.name); });

TEST(Animation, WritesOneFramePerEntryOfEqualSize) {
  const fs::path run = falling_run("anim");
  const fs::path out = run / "figures" / "anim";
  AnimationOptions o;
  o.kind = AnimationOptions::Kind::Field;
  o.field = "speed";
  o.figure.width = 320;
  const std::vector<fs::path> frames = render_animation(run, out, o);
  ASSERT_EQ(frames.size(), 3u);
  int w = -1, h = -1;
  for (const fs::path& p : frames) {
    ASSERT_TRUE(fs::exists(p)) << p;
    vtkNew<vtkPNGReader> r;
    r->SetFileName(p.string().c_str());
    r->Update();
    const int* d = r->GetOutput()->GetDimensions();
    if (w < 0) w = d[0], h = d[1];
    EXPECT_EQ(d[0], w);
    EXPECT_EQ(d[1], h);
  }
  EXPECT_EQ(frames.front().filename(), "frame_000000.png");
  o.kind = AnimationOptions::Kind::ForceChains;
  o.every = 2;
  EXPECT_EQ(render_animation(run, out / "chains", o).size(), 2u);
  o.kind = AnimationOptions::Kind::Layers;
  o.first = -1;
  EXPECT_EQ(render_animation(run, out / "last", o).size(), 1u);
}

TEST(Animation, EncodesMp4WhenFfmpegIsInstalled) {
  if (!ffmpeg_available()) GTEST_SKIP() << "ffmpeg is not installed (Debian package ffmpeg): no mp4";
  const fs::path run = falling_run("mp4");
  AnimationOptions o;
  o.figure.width = 321;  // odd: the encoder pads to even sizes
  render_animation(run, run / "frames_png", o);
  const fs::path mp4 = run / "figures" / "run.mp4";
  ASSERT_TRUE(encode_mp4(run / "frames_png", mp4, 5));
  EXPECT_GT(fs::file_size(mp4), 1000u);
}

}  // namespace
}  // namespace polygran::vis
