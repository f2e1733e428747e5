// Helper program of the io tests: runs the test pile, writes a frame every
// STEPS_PER_FRAME steps and a checkpoint every CHECKPOINT_EVERY frames, and
// resumes from RUN/checkpoint.pgc when it exists. The tests kill it at random
// moments and check what is on disk.
//
//   io_pile_runner RUN FRAMES STEPS_PER_FRAME CHECKPOINT_EVERY [THREADS]
//
// Exit status: 0 once FRAMES frames are written (RUN/final.txt then holds the
// state hash), 3 after a clean stop on SIGINT/SIGTERM (checkpoint written),
// 1 on an error.
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "core/state_hash.h"
#include "io/atomic_file.h"
#include "io/checkpoint.h"
#include "io/interrupt.h"
#include "io/vtk_series.h"
#include "pile_scene.h"

namespace fs = std::filesystem;
using namespace polygran;

int main(int argc, char** argv) {
  if (argc < 5) {
    std::fprintf(stderr, "usage: %s RUN FRAMES STEPS_PER_FRAME CHECKPOINT_EVERY [THREADS]\n",
                 argv[0]);
    return 1;
  }
  try {
    const fs::path run = argv[1];
    const int frames = std::atoi(argv[2]);
    const int steps_per_frame = std::atoi(argv[3]);
    const int checkpoint_every = std::atoi(argv[4]);
    test::PileOptions options;
    options.threads = argc > 5 ? std::atoi(argv[5]) : 1;
    options.k_coh = 2e4;
    install_interrupt_handlers();

    const fs::path checkpoint = run / "checkpoint.pgc";
    World world = test::make_pile(options);
    auto save = [&](const VtkSeries& series) {
      nlohmann::json state = {{"frames", series.frame_count()},
                              {"steps_per_frame", steps_per_frame}};
      write_checkpoint(checkpoint, world, state.dump());
    };
    VtkSeries series = [&] {
      if (fs::exists(checkpoint)) {
        const nlohmann::json state = nlohmann::json::parse(load_checkpoint(checkpoint, world));
        if (state.at("steps_per_frame").get<int>() != steps_per_frame)
          throw std::runtime_error("the checkpoint was written with another frame cadence");
        return VtkSeries::resume(run, state.at("frames").get<int>());
      }
      fs::create_directories(run);
      return VtkSeries::create(run);
    }();

    std::vector<std::int32_t> region;
    auto write_frame = [&] {
      region.resize(world.particles().size());
      for (int k = 0; k < world.particles().size(); ++k) region[k] = world.info().id[k] % 4;
      FrameExtras extras;
      extras.particle_arrays.push_back(ExtraArray::of("region", region));
      series.write_frame(world, extras);
      if (series.frame_count() % checkpoint_every == 0) save(series);
    };
    if (series.frame_count() == 0) {
      world.compute_forces();
      write_frame();
    }
    while (series.frame_count() < frames) {
      world.step();
      if (world.step_count() % steps_per_frame == 0) write_frame();
      if (interrupt_requested()) {
        save(series);
        return 3;
      }
    }
    char hash[32];
    std::snprintf(hash, sizeof hash, "%016" PRIx64 "\n", state_hash(world));
    write_file_atomically(run / "final.txt", hash);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "io_pile_runner: %s\n", e.what());
    return 1;
  }
}
