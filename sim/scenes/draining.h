// The protocol of the draining-crater experiment (paper Sections 3 and 5):
// settle with the stopper closed, remove the stopper, drain until the system
// is static, clogged, or a time limit is reached; optionally the paper's
// unclogging test (Fig. 8): from a clogged state, take k_coh to 0 and go on.
//
// The protocol looks at the World every `check_interval` of simulated time
// (an O(N) pass), never inside the step.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "core/world.h"
#include "scenes/crater.h"

namespace polygran {

struct DrainingCriteria {
  double check_interval = 1e-3;     // s of simulated time between looks
  // Mean kinetic energy per particle (J) below which the system counts as
  // at rest (1e-9 J: a 1 mm 15-gon moving at about 0.7 mm/s).
  double rest_kinetic_energy = 1e-9;
  double settle_hold = 0.02;        // s at rest before the stopper is removed
  double max_settle_time = 1.0;     // s; the stopper is removed then in any case
  double static_hold = 0.05;        // s at rest after opening: the run is static
  double clog_time = 0.1;           // s without outflow, material over the outlet: clogged
  bool unclog = false;              // on a clog, take k_coh to 0 and go on (Fig. 8)
  // s over which k_coh falls linearly to 0, a step at each look: switched off
  // at once, contacts that cohesion held deep spring apart and throw grains.
  double unclog_ramp = 0.02;
  int unclog_particles = 3;         // outflow after the clog that counts as flow resumed
  double max_time = 5.0;            // s, limit of the whole run
  // The run ends once every particle has left through the outlet (a hopper,
  // whose measurements are the outflow and clogging), without waiting for the
  // discharged grains to come to rest on the collecting floor. A crater waits:
  // heap C is measured at rest.
  bool end_when_discharged = false;
};

enum class DrainPhase { settling, draining, unclogging, done };
enum class DrainOutcome { running, drained, clogged, unclogged, still_clogged, time_limit };

const char* to_string(DrainPhase p);
const char* to_string(DrainOutcome o);

class DrainingProtocol {
 public:
  DrainingProtocol(const CraterScene& scene, const DrainingCriteria& criteria);

  // Called after every step; acts every check_interval.
  void after_step(World& world);
  // Whether after_step at simulated time `time` acts (and may end the run):
  // on the step nearest each look's time (dt: the time step, s).
  bool looks_at(double time, double dt) const {
    return phase_ != DrainPhase::done && reached(time, next_check_, dt);
  }
  bool done() const { return phase_ == DrainPhase::done; }

  DrainPhase phase() const { return phase_; }
  DrainOutcome outcome() const { return outcome_; }
  // Ended by run.max_time (time_limit, or an unclogging test decided there).
  bool ended_at_time_limit() const { return ended_at_time_limit_; }
  double opening_time() const { return opening_time_; }
  bool settled_by_criterion() const { return settled_by_criterion_; }
  double clog_detected_time() const { return clog_time_; }
  // When the unclogging test set k_coh to 0: the first look at or after
  // unclog_ramp past the clog; before then (and -1 before a clog is
  // detected) the time it will, clog + unclog_ramp.
  double cohesion_off_time() const {
    return cohesion_off_at_ >= 0.0 ? cohesion_off_at_ : clog_time_ < 0.0 ? -1.0 : clog_time_ + criteria_.unclog_ramp;
  }
  // Whether the unclogging test has k_coh at 0 yet.
  bool cohesion_off() const { return cohesion_off_at_ >= 0.0; }
  // Since the clog, in the unclogging test: at least unclog_particles more
  // particles have left.
  bool flow_resumed() const { return flow_resumed_; }
  // Particle pairs (i < j) in contact when the stopper was removed.
  const std::vector<std::pair<int, int>>& opening_pairs() const { return opening_pairs_; }
  // Outflow series: time, particles below the box floor, particles over the outlet.
  const std::vector<double>& series_time() const { return t_; }
  const std::vector<double>& series_below() const { return below_; }
  const std::vector<double>& series_above() const { return above_; }
  // Counts of the last look.
  int below() const { return below_.empty() ? 0 : static_cast<int>(below_.back()); }
  int above_outlet() const { return above_.empty() ? 0 : static_cast<int>(above_.back()); }

  // The protocol's state as JSON, for checkpoints, and back.
  std::string state_json() const;
  void restore_state(const std::string& json);

 private:
  void count(const World& world, int& below, int& above) const;
  void finish(DrainOutcome outcome);
  // In the unclogging test: k_coh at time t on its ramp from k_coh_at_clog_
  // to 0, set in the World if it changed; true once it is 0.
  bool ramp_cohesion(World& world, double t) const;

  CraterScene scene_;
  DrainingCriteria criteria_;
  DrainPhase phase_ = DrainPhase::settling;
  DrainOutcome outcome_ = DrainOutcome::running;
  double next_check_ = 0.0;
  double rest_since_ = -1.0;      // start of the current stretch at rest, or -1
  double last_outflow_time_ = 0.0;
  int last_below_ = 0;
  double opening_time_ = -1.0;
  bool settled_by_criterion_ = false;
  double clog_time_ = -1.0;
  int below_at_clog_ = 0;
  double k_coh_at_clog_ = 0.0;    // N/m, the value the unclogging ramp starts from
  double cohesion_off_at_ = -1.0; // s, the look that set k_coh to 0, or -1
  bool flow_resumed_ = false;
  bool ended_at_time_limit_ = false;
  std::vector<std::pair<int, int>> opening_pairs_;
  std::vector<double> t_, below_, above_;
};

}  // namespace polygran
