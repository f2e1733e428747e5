// A run killed at random moments: whatever moment the kill hits, the .pvd on
// disk parses and lists only complete frames; resuming from the checkpoint
// each time gives exactly the series and final state of an uninterrupted run.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <random>
#include <thread>

#include "core/world.h"
#include "io/checkpoint.h"
#include "io/vtk_series.h"
#include "io_test_util.h"

#ifndef POLYGRAN_IO_PILE_RUNNER
#error "POLYGRAN_IO_PILE_RUNNER must name the helper program"
#endif

namespace polygran {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr int kFrames = 200, kStepsPerFrame = 8, kCheckpointEvery = 10;
constexpr int kParticles = 36;  // test::PileOptions default 6 x 6

struct Outcome {
  bool finished = false;   // exited by itself
  int status = 0;          // exit code, or the signal that killed it
  double seconds = 0.0;
};

// How a round stops the helper: after `delay` seconds from the start, or (if
// `frames_listed` >= 0) `delay` seconds after series.pvd first lists that many
// frames; `sig` 0 lets it run to the end.
struct Stop {
  int sig = 0;
  double delay = 0.0;
  int frames_listed = -1;
};

// Frames listed in RUN/series.pvd right now (the file is replaced atomically,
// so a read sees one whole version).
int frames_listed_now(const fs::path& run) {
  const std::string text = test::slurp(run / "series.pvd");
  int n = 0;
  for (std::size_t at = text.find("<DataSet"); at != std::string::npos;
       at = text.find("<DataSet", at + 1))
    ++n;
  return n / 3;
}

Outcome run_helper(const fs::path& run, int threads, const Stop& stop) {
  const std::string frames = std::to_string(kFrames), spf = std::to_string(kStepsPerFrame),
                    every = std::to_string(kCheckpointEvery), nt = std::to_string(threads);
  const auto start = Clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    const int devnull = ::open("/dev/null", O_WRONLY);
    if (devnull >= 0) ::dup2(devnull, 1);
    execl(POLYGRAN_IO_PILE_RUNNER, POLYGRAN_IO_PILE_RUNNER, run.c_str(), frames.c_str(),
          spf.c_str(), every.c_str(), nt.c_str(), static_cast<char*>(nullptr));
    std::_Exit(127);
  }
  Outcome out;
  if (pid < 0) {
    ADD_FAILURE() << "fork failed";
    return out;
  }
  int status = 0;
  bool reaped = false;
  if (stop.sig != 0) {
    // The delay counts from the start, or from when enough frames are listed.
    bool armed = stop.frames_listed < 0;
    Clock::time_point armed_at = start;
    for (;;) {
      if (waitpid(pid, &status, WNOHANG) == pid) {
        reaped = true;
        break;
      }
      const auto now = Clock::now();
      if (!armed && frames_listed_now(run) >= stop.frames_listed) {
        armed = true;
        armed_at = now;
      }
      if (armed && now >= armed_at + std::chrono::duration<double>(stop.delay)) break;
      std::this_thread::sleep_for(std::chrono::microseconds(armed ? 100 : 1000));
    }
    if (!reaped) kill(pid, stop.sig);
  }
  if (!reaped) waitpid(pid, &status, 0);
  out.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  if (WIFEXITED(status)) {
    out.finished = true;
    out.status = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    out.status = WTERMSIG(status);
  }
  return out;
}

// What is on disk: series.pvd parses, lists frames 0..n-1 with three parts
// each, and every listed file opens with VTK and is complete. Returns n.
int check_series_on_disk(const fs::path& run) {
  std::vector<test::ListedDataSet> listed;
  if (!test::parse_pvd(run / "series.pvd", listed)) return -1;
  EXPECT_EQ(listed.size() % 3, 0u);
  const int frames = static_cast<int>(listed.size() / 3);
  double previous = -1.0;
  for (int k = 0; k < frames; ++k) {
    SCOPED_TRACE("frame " + std::to_string(k));
    const double t = std::strtod(listed[3 * k].timestep.c_str(), nullptr);
    EXPECT_GT(t, previous) << "timesteps must increase: no duplicate frame";
    previous = t;
    for (int part = 0; part < 3; ++part) {
      const test::ListedDataSet& d = listed[3 * k + part];
      EXPECT_EQ(d.part, part);
      EXPECT_EQ(d.file, VtkSeries::frame_file(part, k)) << "frames must be contiguous";
      EXPECT_EQ(d.timestep, listed[3 * k].timestep);
      const std::string bytes = test::slurp(run / d.file);
      const std::string end = "</VTKFile>\n";
      EXPECT_TRUE(bytes.size() > end.size() &&
                  bytes.compare(bytes.size() - end.size(), end.size(), end) == 0)
          << d.file << " is incomplete";
      vtkSmartPointer<vtkPolyData> pd = test::read_vtp(run / d.file);
      if (!pd) {
        ADD_FAILURE() << d.file << " does not open";
        continue;
      }
      EXPECT_EQ(test::field_value(pd, "TimeValue"), t) << d.file;
      EXPECT_EQ(test::field_value(pd, "frame"), k) << d.file;
      if (part == 0) {
        EXPECT_EQ(pd->GetNumberOfCells(), kParticles) << d.file;
        EXPECT_EQ(pd->GetNumberOfPoints(), 15 * kParticles) << d.file;
        vtkDataArray* region = test::cell_array(pd, "region");
        EXPECT_NE(region, nullptr) << d.file;
        if (region) {
          EXPECT_EQ(region->GetNumberOfTuples(), kParticles);
        }
      } else if (part == 1) {
        EXPECT_NE(test::cell_array(pd, "normal_force"), nullptr) << d.file;
        EXPECT_EQ(pd->GetNumberOfPoints(), 2 * pd->GetNumberOfCells()) << d.file;
      } else {
        EXPECT_EQ(pd->GetNumberOfCells(), 3) << d.file;
      }
    }
  }
  return frames;
}

TEST(KilledRun, SeriesOnDiskStaysCompleteAndResumingGivesTheUninterruptedRun) {
  const fs::path root = test::scratch_dir();
  const fs::path reference = root / "reference", killed = root / "killed";

  const Outcome straight = run_helper(reference, 1, Stop());
  ASSERT_TRUE(straight.finished);
  ASSERT_EQ(straight.status, 0);
  ASSERT_EQ(check_series_on_disk(reference), kFrames);

  // Each round stops the helper at a random moment: a random number of frames
  // (2..25) after the frames already listed, plus a random delay of up to
  // 5 ms, so that the kill lands anywhere in the cycle of steps, temporary
  // files, renames, pvd rewrites and checkpoints; every fifth round kills it
  // within 40 ms of its start (during the resume itself), every fourth sends
  // SIGTERM (a clean stop with a checkpoint) instead of SIGKILL.
  // POLYGRAN_KILL_SEED=N draws the stops of a printed seed again (their
  // moments in wall-clock time then land about where they landed).
  const char* given = std::getenv("POLYGRAN_KILL_SEED");
  unsigned seed = 0;
  if (given) {
    const char* end = given + std::strlen(given);
    const auto [stop, error] = std::from_chars(given, end, seed);
    ASSERT_TRUE(error == std::errc() && stop == end && stop != given)
        << "POLYGRAN_KILL_SEED=" << given << ": expected a seed as printed, an integer 0 .. 4294967295";
  } else {
    seed = std::random_device()();
  }
  std::mt19937 rng(seed);
  std::printf("[          ] reference run %.2f s; stops drawn from seed %u (POLYGRAN_KILL_SEED=%u replays them)\n",
              straight.seconds, seed, seed);
  const int kRounds = 10;
  int kills = 0, terms = 0, caught_mid_write = 0, listed = 0;
  for (int round = 0; round < kRounds; ++round) {
    Stop stop;
    const bool term = round % 4 == 3;
    stop.sig = term ? SIGTERM : SIGKILL;
    if (round % 5 == 4) {
      stop.delay = std::uniform_real_distribution<double>(0.0, 0.04)(rng);
    } else {
      stop.frames_listed =
          std::min(kFrames - 1, listed + std::uniform_int_distribution<int>(2, 25)(rng));
      stop.delay = std::uniform_real_distribution<double>(0.0, 0.005)(rng);
    }
    const int threads = 1 + round % 2;
    const Outcome o = run_helper(killed, threads, stop);
    SCOPED_TRACE("round " + std::to_string(round));
    if (o.finished && o.status == 0) {
      ADD_FAILURE() << "the run finished before it could be stopped";
      break;
    } else if (term) {
      ASSERT_TRUE(o.finished) << "SIGTERM must give a clean stop";
      ASSERT_EQ(o.status, 3) << "exit status after SIGTERM";
      ++terms;
    } else {
      ASSERT_FALSE(o.finished) << "helper failed with exit status " << o.status;
      ASSERT_EQ(o.status, SIGKILL);
      ++kills;
    }
    for (const auto& e : fs::directory_iterator(killed / "frames"))
      if (e.path().extension() == ".tmp") {
        ++caught_mid_write;
        break;
      }
    listed = check_series_on_disk(killed);
    ASSERT_GE(listed, 0);
    std::printf("[          ] round %d: %s after %.3f s, %d frames listed\n", round,
                term ? "SIGTERM" : "SIGKILL", o.seconds, listed);
    if (fs::exists(killed / "checkpoint.pgc")) {
      World w;
      EXPECT_NO_THROW(load_checkpoint(killed / "checkpoint.pgc", w));
    }
  }
  std::printf("[          ] %d kills, %d clean stops, %d left a temporary file\n", kills, terms,
              caught_mid_write);
  EXPECT_GE(kills, 6);
  const Outcome last = run_helper(killed, 2, Stop());
  ASSERT_TRUE(last.finished);
  ASSERT_EQ(last.status, 0);

  ASSERT_EQ(check_series_on_disk(killed), kFrames);
  EXPECT_EQ(test::slurp(killed / "final.txt"), test::slurp(reference / "final.txt"))
      << "the final state hash differs from the uninterrupted run";
  EXPECT_EQ(test::slurp(killed / "series.pvd"), test::slurp(reference / "series.pvd"));
  int differing = 0;
  for (int k = 0; k < kFrames; ++k)
    for (int part = 0; part < 3; ++part) {
      const std::string file = VtkSeries::frame_file(part, k);
      if (test::slurp(killed / file) != test::slurp(reference / file)) ++differing;
    }
  EXPECT_EQ(differing, 0) << "frame files differ from the uninterrupted run";
  for (const auto& e : fs::directory_iterator(killed / "frames"))
    EXPECT_EQ(e.path().extension(), ".vtp") << "stray file " << e.path();
}

}  // namespace
}  // namespace polygran
