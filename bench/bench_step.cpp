// Whole-step throughput (particle-steps per second) on settled piles of
// regular 15-gons of 1 mm (density 5000 kg/m^2, dt = 2e-6 s, g = 9.81): the
// work of the LAMMPS side-by-side (bench/lammps/). Not run by ctest.
//
//   bench_step --benchmark_counters_tabular=true
//
// A pile of 2,000 particles is settled once (0.25 s of simulated time) and
// cached as a checkpoint in $TMPDIR; larger piles are side-by-side copies of
// it in one wide box, so every size has the same contacts per particle.
// BM_NeighbourListBuild and BM_BroadPhase time the broad phase alone on the
// same piles.
//
// BM_Checkpoint steps the state saved in a run's checkpoint instead (a
// settled crater, say), on 1 and 2 threads, when the file is named:
//
//   POLYGRAN_BENCH_CHECKPOINT=runs/x/checkpoint.pgc bench_step --benchmark_filter=BM_Checkpoint
#include <benchmark/benchmark.h>
#include <omp.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "contacts/neighbour_list.h"
#include "core/world.h"
#include "geometry/polygon.h"
#include "io/checkpoint.h"
#include "scenes/filling.h"

namespace {

using namespace polygran;
namespace fs = std::filesystem;

constexpr double kD = 1e-3;
constexpr int kTileWidth = 40;  // diameters
constexpr int kTileRows = 52;   // 40 d x 52 rows: about 2,000 particles

// The settled 2k tile, built once and cached.
const Checkpoint& settled_tile() {
  static const Checkpoint tile = [] {
    // (v4: checkpoint format 4; a build of another format keeps its own file.)
    const fs::path cache = fs::temp_directory_path() / "polygran_bench_tile_v4.pgc";
    if (fs::exists(cache)) {
      try {
        return read_checkpoint(cache);
      } catch (const CheckpointError&) {
      }
    }
    World w;
    const double width = kTileWidth * kD;
    w.add_wall("floor", rectangle(-2 * kD, -2 * kD, width + 2 * kD, 0.0));
    w.add_wall("left", rectangle(-2 * kD, 0.0, 0.0, 80 * kD));
    w.add_wall("right", rectangle(width, 0.0, width + 2 * kD, 80 * kD));
    ParticleSpec spec;
    SceneRng rng(2024);
    fill_rows(w, spec, FillRegion{0.0, width, 0.0, kTileRows, 4}, rng);
    for (int k = 0; k < 125000; ++k) w.step();
    write_checkpoint(cache, w);
    return make_checkpoint(w);
  }();
  return tile;
}

// `copies` tiles side by side in one box, with the given cohesion.
World pile(int copies, int threads, double k_coh) {
  const Checkpoint& tile = settled_tile();
  WorldSettings s;
  s.threads = threads;
  s.law.k_coh = k_coh;
  World w(s);
  const double width = kTileWidth * kD;
  w.add_wall("floor", rectangle(-2 * kD, -2 * kD, copies * width + 2 * kD, 0.0));
  w.add_wall("left", rectangle(-2 * kD, 0.0, 0.0, 80 * kD));
  w.add_wall("right", rectangle(copies * width, 0.0, copies * width + 2 * kD, 80 * kD));
  const Particles& p = tile.particles;
  for (int c = 0; c < copies; ++c) {
    // Adjacent tiles meet where their walls were: a hair of clearance.
    const Vec2 shift(c * (width + 1e-6), 0.0);
    for (int k = 0; k < p.size(); ++k) {
      std::vector<Vec2> corners;
      for (int m = 0; m < p.corner_count[k]; ++m)
        corners.push_back(p.world_corners[p.corner_begin[k] + m] + shift);
      w.add_particle(corners, 5000.0, p.velocity[k], p.angular_velocity[k], 0);
    }
  }
  w.record_contact_details(false);  // as a run between its frames
  for (int k = 0; k < 200; ++k) w.step();  // contacts and springs in place
  return w;
}

// Particle-steps per second and the counters both step benchmarks report.
// `builds`: the neighbour list's builds before the timed steps.
void report_steps(benchmark::State& state, const World& w, int threads, std::int64_t builds) {
  const int n = w.particles().size();
  state.SetItemsProcessed(state.iterations() * n);
  state.counters["list_builds_per_step"] =
      static_cast<double>(w.neighbour_list().builds() - builds) / static_cast<double>(state.iterations());
  state.counters["particles"] = n;
  state.counters["contacts_per_particle"] =
      2.0 * (w.contacts().size()) / n + static_cast<double>(w.wall_contacts().size()) / n;
  state.counters["threads"] = threads;
}

void BM_Step(benchmark::State& state) {
  const int copies = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  const double k_coh = static_cast<double>(state.range(2));
  World w = pile(copies, threads, k_coh);
  w.step();
  const std::int64_t builds = w.neighbour_list().builds();
  for (auto _ : state) w.step();
  report_steps(state, w, threads, builds);
  state.counters["k_coh"] = k_coh;
}

// The broad phase alone, on 1 or 2 threads, in its two costs: a build of the
// neighbour list (linked cells sorted and scanned, the candidates of every
// particle sorted by j), which a settled pile needs once in thousands of
// steps; and what every step does, the check that no particle moved half the
// skin and the overlapping pairs picked from the candidates.
void BM_NeighbourListBuild(benchmark::State& state) {
  const World w = pile(static_cast<int>(state.range(0)), 1, 0.0);
  const int threads = static_cast<int>(state.range(1));
  const Particles& p = w.particles();
  const double fraction = w.settings().neighbour_skin;
  NeighbourList list;
  for (auto _ : state) {
    list.prepare(p.position, p.radius, fraction);
#pragma omp parallel num_threads(threads)
    list.build(p.position, p.radius);
  }
  state.SetItemsProcessed(state.iterations() * p.size());
  state.counters["particles"] = p.size();
  state.counters["threads"] = threads;
  state.counters["candidates_per_particle"] = static_cast<double>(list.candidates()) / p.size();
}

void BM_BroadPhase(benchmark::State& state) {
  const World w = pile(static_cast<int>(state.range(0)), 1, 0.0);
  const int threads = static_cast<int>(state.range(1));
  const Particles& p = w.particles();
  NeighbourList list;
  list.prepare(p.position, p.radius, w.settings().neighbour_skin);
  list.build(p.position, p.radius);
  std::int64_t pairs = 0;
  for (auto _ : state) {
    if (list.stale(p.position)) state.SkipWithError("the list went stale without a move");
#pragma omp parallel num_threads(threads) reduction(+ : pairs)
    {
      int begin, end;
      thread_share(p.size(), omp_get_thread_num(), omp_get_num_threads(), begin, end);
      for (int i = begin; i < end; ++i)
        list.for_each_neighbour(i, p.position, p.radius, [&](int) { ++pairs; });
    }
  }
  benchmark::DoNotOptimize(pairs);
  state.SetItemsProcessed(state.iterations() * p.size());
  state.counters["particles"] = p.size();
  state.counters["threads"] = threads;
  state.counters["candidate_pairs_per_particle"] =
      static_cast<double>(pairs) / (static_cast<double>(state.iterations()) * p.size());
}

// The state of a run's checkpoint, stepped with the run's own settings.
void BM_Checkpoint(benchmark::State& state, const std::string& path) {
  WorldSettings s;
  s.threads = static_cast<int>(state.range(0));
  World w(s);
  load_checkpoint(path, w);  // keeps the thread count, takes every other setting
  w.record_contact_details(false);
  for (int k = 0; k < 20; ++k) w.step();
  const std::int64_t builds = w.neighbour_list().builds();
  for (auto _ : state) w.step();
  report_steps(state, w, s.threads, builds);
}

BENCHMARK(BM_NeighbourListBuild)
    ->ArgNames({"tiles", "threads"})
    ->ArgsProduct({{1, 4, 16, 64}, {1, 2}})
    ->Unit(benchmark::kMicrosecond);

BENCHMARK(BM_BroadPhase)
    ->ArgNames({"tiles", "threads"})
    ->ArgsProduct({{1, 4, 16, 64}, {1, 2}})
    ->Unit(benchmark::kMicrosecond);

BENCHMARK(BM_Step)
    ->ArgNames({"tiles", "threads", "k_coh"})
    ->ArgsProduct({{1, 4, 16, 64}, {1, 2}, {0, 20000}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  if (const char* path = std::getenv("POLYGRAN_BENCH_CHECKPOINT")) {
    try {
      read_checkpoint(path);  // a bad file is reported once, before any timing
    } catch (const CheckpointError& e) {
      std::cerr << "POLYGRAN_BENCH_CHECKPOINT: " << e.what() << "\n";
      return 1;
    }
    benchmark::RegisterBenchmark("BM_Checkpoint", BM_Checkpoint, std::string(path))
        ->ArgName("threads")
        ->Arg(1)
        ->Arg(2)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
