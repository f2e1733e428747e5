// What a scene does between time steps: the experiment's protocol.
//
// The run loop calls after_step() once per step (outside the step itself, so
// the one virtual call per step never touches the contact loop) and stops
// when done() is true. The state round-trips through JSON for checkpoints.
#pragma once

#include <string>

#include "core/world.h"
#include "scenes/crater.h"
#include "scenes/draining.h"

namespace polygran {

class Experiment {
 public:
  virtual ~Experiment() = default;
  virtual void after_step(World& world) = 0;
  virtual bool done() const = 0;
  // Done because run.max_time was reached (not by the experiment's own end:
  // at rest, drained, clogged).
  virtual bool ended_at_time_limit() const = 0;
  // Whether after_step at simulated time `time` looks at the world, i.e.
  // whether the run may end after that step (the run records the contact
  // details of such steps for the final frame and analysis). A look falls on
  // the step nearest its time: the clock is a sum of steps of dt (s), off
  // the decimal grid by the rounding of that sum.
  virtual bool looks_at(double time, double dt) const = 0;
  // One short phrase for progress lines ("draining, 120 over the outlet").
  virtual std::string status() const = 0;
  // Particles still over the outlet (the progress line shows it), or -1.
  virtual int remaining() const { return -1; }
  virtual std::string state_json() const = 0;
  virtual void restore_state(const std::string& json) = 0;
};

// The draining crater.
class CraterExperiment : public Experiment {
 public:
  CraterExperiment(const CraterScene& scene, const DrainingCriteria& criteria)
      : scene_(scene), protocol_(scene, criteria) {}
  void after_step(World& world) override { protocol_.after_step(world); }
  bool done() const override { return protocol_.done(); }
  bool ended_at_time_limit() const override { return protocol_.ended_at_time_limit(); }
  bool looks_at(double time, double dt) const override { return protocol_.looks_at(time, dt); }
  std::string status() const override;
  int remaining() const override { return protocol_.above_outlet(); }
  std::string state_json() const override { return protocol_.state_json(); }
  void restore_state(const std::string& json) override { protocol_.restore_state(json); }

  const CraterScene& scene() const { return scene_; }
  const DrainingProtocol& protocol() const { return protocol_; }

 private:
  CraterScene scene_;
  DrainingProtocol protocol_;
};

// A pile or a free scene: runs until the system has been at rest for
// `static_hold`, or until max_time.
class SettlingExperiment : public Experiment {
 public:
  SettlingExperiment(double check_interval, double rest_kinetic_energy, double static_hold,
                     double max_time)
      : check_interval_(check_interval), rest_energy_(rest_kinetic_energy),
        static_hold_(static_hold), max_time_(max_time) {}
  void after_step(World& world) override;
  bool done() const override { return done_; }
  bool ended_at_time_limit() const override { return time_limit_; }
  bool looks_at(double time, double dt) const override { return !done_ && reached(time, next_check_, dt); }
  std::string status() const override;
  std::string state_json() const override;
  void restore_state(const std::string& json) override;
  bool at_rest() const { return at_rest_; }

 private:
  double check_interval_, rest_energy_, static_hold_, max_time_;
  double next_check_ = 0.0, rest_since_ = -1.0;
  bool at_rest_ = false, done_ = false, time_limit_ = false;
};

}  // namespace polygran
