// The draining crater end to end (issue 4): without cohesion both side
// angles are those of a dry granulate and equal on average; strong cohesion
// steepens them; a narrow outlet with strong cohesion clogs and flows again once
// k_coh is set to zero (paper Section 5, Fig. 8).
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <thread>
#include <vector>

#include "run/analyze.h"
#include "run/config.h"
#include "run/runner.h"

namespace polygran {
namespace {

namespace fs = std::filesystem;

struct CraterOutcome {
  double angle_A = 0, angle_B = 0, angle_C = 0;
  bool clog = false, resumed = false, clogged = false;
  double discharged = 0;
  double contact_length = 0, contacts_per_particle = 0, outflow_rate = 0;
  double raggedness = 0;  // raggedness_rms_AB (d)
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
  o.clogged = value(m, "clogged") != 0;
  o.contact_length = value(m, "contact_length_mean");
  o.contacts_per_particle = value(m, "contacts_per_particle_ABC");
  o.outflow_rate = value(m, "outflow_rate");
  o.raggedness = value(m, "raggedness_rms_AB");
  fs::remove_all(dir);
  return o;
}

// The same crater for `seeds` seeds (1, 2, ...), run side by side with one
// thread each (as `polygran sweep` does).
std::vector<CraterOutcome> ensemble(const std::string& name, const std::vector<std::string>& extra,
                                    int seeds) {
  std::vector<CraterOutcome> out(seeds);
  std::atomic<int> next{0};
  const int workers = std::clamp(static_cast<int>(std::thread::hardware_concurrency()), 1, seeds);
  std::vector<std::thread> pool;
  for (int w = 0; w < workers; ++w)
    pool.emplace_back([&] {
      for (int s = next++; s < seeds; s = next++) {
        std::vector<std::string> sets = extra;
        sets.push_back("run.seed=" + std::to_string(s + 1));
        sets.push_back("run.threads=1");
        out[s] = run_crater(name + "_seed" + std::to_string(s + 1), sets);
      }
    });
  for (std::thread& t : pool) t.join();
  return out;
}

struct Sample {
  double mean = 0, standard_error = 0;
};

Sample sample(const std::vector<double>& x) {
  Sample s;
  for (double v : x) s.mean += v;
  s.mean /= x.size();
  double var = 0;
  for (double v : x) var += (v - s.mean) * (v - s.mean);
  s.standard_error = std::sqrt(var / (x.size() - 1) / x.size());
  return s;
}

// One realisation of a 24-diameter crater scatters by about 8 degrees per
// side (a 7-diameter slope: one particle of height over its base is ~8
// degrees), so the laws are checked on the means of six seeds, against
// their standard errors.
constexpr int kSeeds = 6;

TEST(CraterEnsemble, CohesionSteepensSidesThatAreMirrorImagesWhenDry) {
  // (The raggedness about the least-squares line: about the equal-area slope
  // it carries the ramp of docs/metrics.md, which does not follow cohesion.)
  const std::vector<CraterOutcome> dry =
      ensemble("dry", {"law.k_coh=0", "analysis.slope_reference=least_squares"}, kSeeds);
  // 3e4 N/m in a 24-diameter box: cohesion strong against the weight of the
  // slope (the paper's strong regime is reached at larger k_coh in its
  // 160-diameter box, since cohesive slopes "fail in depth").
  const std::vector<CraterOutcome> wet =
      ensemble("wet", {"law.k_coh=3e4", "analysis.slope_reference=least_squares"}, kSeeds);
  std::vector<double> dry_sides, wet_sides, dry_a_minus_b, dry_c, wet_c;
  std::vector<double> dry_ragged, wet_ragged, dry_length, wet_length;
  for (const CraterOutcome& o : dry) {
    EXPECT_FALSE(o.clog);
    dry_sides.insert(dry_sides.end(), {o.angle_A, o.angle_B});
    dry_a_minus_b.push_back(o.angle_A - o.angle_B);
    dry_c.push_back(o.angle_C);
    dry_ragged.push_back(o.raggedness);
    dry_length.push_back(o.contact_length);
  }
  for (const CraterOutcome& o : wet) {
    wet_sides.insert(wet_sides.end(), {o.angle_A, o.angle_B});
    wet_c.push_back(o.angle_C);
    wet_ragged.push_back(o.raggedness);
    wet_length.push_back(o.contact_length);
  }
  const Sample sides = sample(dry_sides), asymmetry = sample(dry_a_minus_b), below = sample(dry_c),
               cohesive = sample(wet_sides);
  // Dry frictional polygons: the paper and experiments give 20-23 degrees for
  // large systems; the walls of a small box steepen the heaps. Sensible: 15-45.
  EXPECT_GT(sides.mean, 15.0);
  EXPECT_LT(sides.mean, 45.0);
  // Mirror-symmetric set-up: A - B vanishes within three standard errors.
  EXPECT_LT(std::abs(asymmetry.mean), 3.0 * asymmetry.standard_error)
      << "A - B = " << asymmetry.mean << " +- " << asymmetry.standard_error << " deg";
  // Region C lies below the side angles (paper Fig. 7).
  EXPECT_LT(below.mean, sides.mean);
  // Cohesion: steeper by more than two standard errors of the difference.
  const double difference = cohesive.mean - sides.mean;
  const double error = std::hypot(cohesive.standard_error, sides.standard_error);
  EXPECT_GT(difference, 2.0 * error) << "dry " << sides.mean << " +- " << sides.standard_error
                                     << " deg, cohesive " << cohesive.mean << " +- "
                                     << cohesive.standard_error << " deg";
  EXPECT_LT(sample(wet_c).mean, cohesive.mean) << "region C below the cohesive sides too";
  // Cohesion makes the slopes ragged (Fig. 10): above the dry ones by more
  // than two standard errors of the difference. (It keeps more neighbours in
  // contact too, Fig. 11, but region C of this small box holds few grains:
  // contact_persistence_particles_C rose from 0.16 +- 0.045 to 0.26 +- 0.027,
  // 1.8 standard errors, too few seeds to assert.)
  const Sample ragged_dry = sample(dry_ragged), ragged_wet = sample(wet_ragged);
  EXPECT_GT(ragged_wet.mean - ragged_dry.mean, 2.0 * std::hypot(ragged_dry.standard_error, ragged_wet.standard_error))
      << "raggedness_rms_AB: dry " << ragged_dry.mean << " +- " << ragged_dry.standard_error << " d, cohesive "
      << ragged_wet.mean << " +- " << ragged_wet.standard_error << " d";
  // Cohesion lengthens the contacts (Fig. 3): at rest a cohesive contact
  // sinks until Y A / l_c = k_coh l. Measured (2026-12-22): 0.016-0.029 d dry,
  // 0.079-0.084 d at 3e4 N/m over the six seeds. (It raises the contacts per
  // particle too, Fig. 9, from 2.10 +- 0.40 to 2.82 +- 0.02: 1.8 standard
  // errors, too few seeds to assert. Two dry seeds, z = 0.7 and 1.0, were
  // still in motion at the time limit: in seed 3, 59 of the 95 grains of C
  // and 9 of the 28 of A and B touched nothing, rolling and bouncing at a
  // median 3 cm/s, as the law has no rolling resistance.)
  const Sample length_dry = sample(dry_length), length_wet = sample(wet_length);
  EXPECT_GT(length_wet.mean - length_dry.mean, 2.0 * std::hypot(length_dry.standard_error, length_wet.standard_error))
      << "contact_length_mean: dry " << length_dry.mean << " +- " << length_dry.standard_error << " d, cohesive "
      << length_wet.mean << " +- " << length_wet.standard_error << " d";
}

TEST(CraterEndToEnd, NarrowCohesiveOutletClogsAndFlowsAgainWithoutCohesion) {
  // An outlet of 6 diameters, above the dry clogging width of 5-6 (paper
  // Section 5), glued shut by strong cohesion.
  const CraterOutcome o = run_crater("clog", {"law.k_coh=5e4", "crater.box_width=20",
                                              "crater.outlet_width=6", "protocol.unclog=true"});
  EXPECT_TRUE(o.clog);
  EXPECT_TRUE(o.resumed);
  EXPECT_GT(o.discharged, 20.0);
  // The series shows the clog too: its stop is looked for before k_coh = 0.
  EXPECT_TRUE(o.clogged);
  // What is left is the heap of a dry material: nothing is measured of it
  // that a table would put under k_coh = 5e4 N/m.
  EXPECT_TRUE(std::isnan(o.angle_A));
  EXPECT_TRUE(std::isnan(o.angle_B));
  EXPECT_TRUE(std::isnan(o.angle_C));
  EXPECT_TRUE(std::isnan(o.contact_length));
  EXPECT_TRUE(std::isnan(o.contacts_per_particle));
  // The control: the same outlet, dry, does not clog; a clog there would be
  // the geometry's, not the cohesion's.
  const CraterOutcome dry = run_crater("clog_dry_control", {"law.k_coh=0", "crater.box_width=20",
                                                            "crater.outlet_width=6", "protocol.unclog=true"});
  EXPECT_FALSE(dry.clog);
  EXPECT_GT(dry.discharged, 20.0);
}

}  // namespace
}  // namespace polygran
