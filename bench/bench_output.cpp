// How much of a run goes into writing its VTK time series.
//
// Builds a pile of N 15-gons (default 10,000: 100 x 100 on a triangular grid
// in a box, the paper's sizes and dt), lets it collide for a while, then
// alternates S time steps and one frame (VtkSeries::write_frame, with a
// `region` array) for F frames, timing the steps and the writes separately
// in the same process. Prints the mean step time, the mean frame time and
// size, the measured fraction of time spent writing, and its extrapolation
// to 1,000 frames at several output cadences (steps per frame); also the
// time of one checkpoint.
//
//   bench_output [--particles N] [--frames F] [--steps-per-frame S]
//                [--settle STEPS] [--threads T] [--level L] [--rle 0|1] [--out DIR]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "core/world.h"
#include "geometry/polygon.h"
#include "io/checkpoint.h"
#include "io/vtk_series.h"

namespace fs = std::filesystem;
using namespace polygran;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

World make_pile(int particles, int threads) {
  WorldSettings s;
  s.dt = 2e-6;
  s.law.k_coh = 5e4;
  s.threads = threads;
  World world(s);
  const int columns = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(particles))));
  const int rows = (particles + columns - 1) / columns;
  const double r = 0.5e-3, pitch = 1.005e-3, row_pitch = pitch * std::sqrt(3.0) / 2;
  const double width = (columns + 0.5) * pitch + 0.2e-3, height = (rows + 2) * pitch, t = 2e-3;
  world.add_wall("floor", {{-t, -t}, {width + t, -t}, {width + t, 0.0}, {-t, 0.0}});
  world.add_wall("left", {{-t, 0.0}, {0.0, 0.0}, {0.0, height}, {-t, height}});
  world.add_wall("right", {{width, 0.0}, {width + t, 0.0}, {width + t, height}, {width, height}});
  for (int k = 0; k < particles; ++k) {
    const int row = k / columns, col = k % columns;
    const Vec2 at(0.6e-3 + col * pitch + (row % 2) * 0.5 * pitch, r + 1e-6 + row * row_pitch);
    std::vector<Vec2> corners = regular_polygon(15, r, 0.37 * k);
    for (Vec2& c : corners) c += at;
    world.add_particle(corners, 5000.0,
                       Vec2(0.01 * std::sin(1.3 * k), -0.02 * std::cos(0.7 * k)),
                       5.0 * std::sin(2.1 * k), row / 10);
  }
  return world;
}

}  // namespace

int main(int argc, char** argv) {
  int particles = 10000, frames = 100, steps_per_frame = 10, settle = 300, threads = 0;
  VtkSeriesOptions options;
  fs::path out = fs::temp_directory_path() / "polygran_bench_output";
  for (int a = 1; a + 1 < argc; a += 2) {
    const std::string k = argv[a];
    const char* v = argv[a + 1];
    if (k == "--particles") particles = std::atoi(v);
    else if (k == "--frames") frames = std::atoi(v);
    else if (k == "--steps-per-frame") steps_per_frame = std::atoi(v);
    else if (k == "--settle") settle = std::atoi(v);
    else if (k == "--threads") threads = std::atoi(v);
    else if (k == "--level") options.compression_level = std::atoi(v);
    else if (k == "--rle") options.run_length = std::atoi(v) != 0;
    else if (k == "--out") out = v;
    else {
      std::fprintf(stderr, "unknown option %s\n", k.c_str());
      return 1;
    }
  }
  World world = make_pile(particles, threads);
  for (int s = 0; s < settle; ++s) world.step();

  fs::remove_all(out);
  VtkSeries series = VtkSeries::create(out, options);
  std::vector<std::int32_t> region(world.particles().size());
  for (int k = 0; k < world.particles().size(); ++k) region[k] = k % 4;
  FrameExtras extras;
  extras.particle_arrays.push_back(ExtraArray::of("region", region));

  double step_time = 0.0, write_time = 0.0;
  long steps = 0;
  const auto run0 = Clock::now();
  for (int f = 0; f < frames; ++f) {
    const auto t0 = Clock::now();
    for (int s = 0; s < steps_per_frame; ++s) world.step();
    step_time += seconds_since(t0);
    steps += steps_per_frame;
    const auto t1 = Clock::now();
    series.write_frame(world, extras);
    write_time += seconds_since(t1);
  }
  const double run_time = seconds_since(run0);

  std::uintmax_t bytes = 0;
  for (const auto& e : fs::directory_iterator(out / "frames")) bytes += e.file_size();
  const auto c0 = Clock::now();
  write_checkpoint(out / "checkpoint.pgc", world, "{}");
  const double checkpoint_time = seconds_since(c0);

  const double per_step = step_time / steps, per_frame = write_time / frames;
  std::printf("particles %d, contacts %d + %d wall, threads %d, zlib level %d%s\n",
              world.particles().size(), world.contacts().size(), world.wall_contacts().size(),
              threads, options.compression_level, options.run_length ? " (Z_RLE)" : "");
  std::printf("measured: %d frames, %ld steps in %.2f s: step %.3f ms, frame write %.2f ms "
              "(%.2f MB per frame, three files + pvd)\n",
              frames, steps, run_time, 1e3 * per_step, 1e3 * per_frame,
              bytes / 1e6 / frames);
  std::printf("measured fraction writing at %d steps per frame: %.1f %%\n", steps_per_frame,
              100.0 * write_time / (write_time + step_time));
  std::printf("extrapolated to 1,000 frames (writing %.1f s in all):\n", 1000 * per_frame);
  for (int spf : {10, 100, 500, 1000, 5000}) {
    const double w = 1000 * per_frame, s = 1000.0 * spf * per_step;
    std::printf("  %5d steps per frame (a frame every %6.2f ms simulated at dt 2e-6): run %9.1f s, "
                "writing %5.2f %%\n",
                spf, spf * 2e-3, w + s, 100.0 * w / (w + s));
  }
  std::printf("one checkpoint: %.1f ms, %.2f MB\n", 1e3 * checkpoint_time,
              fs::file_size(out / "checkpoint.pgc") / 1e6);
  return 0;
}
