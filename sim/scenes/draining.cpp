#include "scenes/draining.h"

#include <algorithm>

#include "analysis/outflow.h"

#include <nlohmann/json.hpp>

namespace polygran {

const char* to_string(DrainPhase p) {
  switch (p) {
    case DrainPhase::settling: return "settling";
    case DrainPhase::draining: return "draining";
    case DrainPhase::unclogging: return "unclogging";
    case DrainPhase::done: return "done";
  }
  return "?";
}

const char* to_string(DrainOutcome o) {
  switch (o) {
    case DrainOutcome::running: return "running";
    case DrainOutcome::drained: return "drained";
    case DrainOutcome::clogged: return "clogged";
    case DrainOutcome::unclogged: return "unclogged";
    case DrainOutcome::still_clogged: return "still_clogged";
    case DrainOutcome::time_limit: return "time_limit";
  }
  return "?";
}

DrainingProtocol::DrainingProtocol(const CraterScene& scene, const DrainingCriteria& criteria)
    : scene_(scene), criteria_(criteria) {}

void DrainingProtocol::count(const World& world, int& below, int& above) const {
  const analysis::Span<Vec2> centres(world.particles().position);
  below = analysis::count_below_floor(centres, scene_.geometry);
  above = analysis::count_above_outlet(centres, scene_.geometry,
                                       analysis::outlet_column_inset(scene_.geometry, scene_.diameter));
}

void DrainingProtocol::finish(DrainOutcome outcome) {
  outcome_ = outcome;
  phase_ = DrainPhase::done;
}

void DrainingProtocol::after_step(World& world) {
  const double dt = world.settings().dt;
  if (!looks_at(world.time(), dt)) return;
  next_check_ = next_grid_time(world.time(), criteria_.check_interval);
  const double t = world.time();
  const int n = world.particles().size();
  const bool at_rest = n == 0 || world.kinetic_energy() / n < criteria_.rest_kinetic_energy;
  if (at_rest && rest_since_ < 0) rest_since_ = t;
  if (!at_rest) rest_since_ = -1.0;
  const double rest_for = rest_since_ < 0 ? 0.0 : t - rest_since_;
  int below, above;
  count(world, below, above);
  t_.push_back(t);
  below_.push_back(below);
  above_.push_back(above);
  // Outflow is a new largest count below the floor. A grain glued to an edge
  // of the outlet, rocking across the floor line, moves the count up and down
  // and is no flow: counted as one, it hid a clog for as long as it rocked.
  if (below > last_below_) {
    last_below_ = below;
    last_outflow_time_ = t;
  }

  if (phase_ == DrainPhase::unclogging && below - below_at_clog_ >= criteria_.unclog_particles)
    flow_resumed_ = true;
  if (reached(t, criteria_.max_time, dt)) {
    ended_at_time_limit_ = true;
    // An unclogging test cut short before k_coh reached 0 without the flow
    // resuming has no verdict: the time limit ended it.
    if (phase_ == DrainPhase::unclogging && (flow_resumed_ || cohesion_off_at_ >= 0.0))
      finish(flow_resumed_ ? DrainOutcome::unclogged : DrainOutcome::still_clogged);
    else
      finish(DrainOutcome::time_limit);
    return;
  }
  if (criteria_.end_when_discharged && phase_ != DrainPhase::settling && below == n) {
    // Everything has left: drained, or unclogged if the flow resumed after
    // k_coh = 0 (every grain above the outlet at the clog has left since).
    finish(phase_ == DrainPhase::unclogging ? (flow_resumed_ ? DrainOutcome::unclogged : DrainOutcome::still_clogged)
                                            : DrainOutcome::drained);
    return;
  }
  switch (phase_) {
    case DrainPhase::settling:
      if (rest_for >= criteria_.settle_hold || t >= criteria_.max_settle_time) {
        settled_by_criterion_ = rest_for >= criteria_.settle_hold;
        world.set_wall_active(scene_.stopper, false);
        opening_time_ = t;
        last_outflow_time_ = t;
        opening_pairs_.clear();
        for (const Contact& c : world.contacts().items) opening_pairs_.emplace_back(c.i, c.j);
        phase_ = DrainPhase::draining;
        rest_since_ = -1.0;
      }
      break;
    case DrainPhase::draining: {
      const bool no_flow = t - last_outflow_time_ >= criteria_.clog_time;
      if (above > 0 && (no_flow || rest_for >= criteria_.static_hold)) {
        clog_time_ = t;
        below_at_clog_ = last_below_;  // the most that had left (a rocking grain may be back up)
        if (!criteria_.unclog) {
          finish(DrainOutcome::clogged);
        } else {
          k_coh_at_clog_ = world.settings().law.k_coh;
          phase_ = DrainPhase::unclogging;
          rest_since_ = -1.0;
          if (ramp_cohesion(world, t)) cohesion_off_at_ = t;  // no ramp: off at once
        }
      } else if (above == 0 && rest_for >= criteria_.static_hold) {
        finish(DrainOutcome::drained);
      }
      break;
    }
    case DrainPhase::unclogging: {
      // The verdict waits for k_coh = 0, and its rest and its time count
      // from there: a clog at rest while cohesion still weakens has not been
      // given its chance.
      if (cohesion_off_at_ < 0.0 && ramp_cohesion(world, t)) {
        cohesion_off_at_ = t;
        rest_since_ = at_rest ? t : -1.0;
      }
      if (cohesion_off_at_ < 0.0) break;
      const double rest_since_off = rest_since_ < 0 ? 0.0 : t - rest_since_;
      if (flow_resumed_) {
        // Flow resumed; keep draining until static, then report "unclogged".
        if (rest_since_off >= criteria_.static_hold) finish(DrainOutcome::unclogged);
      } else if (rest_since_off >= criteria_.static_hold ||
                 reached(t, cohesion_off_at_ + 2.0 * criteria_.clog_time, dt)) {
        finish(DrainOutcome::still_clogged);
      }
      break;
    }
    case DrainPhase::done:
      break;
  }
}

bool DrainingProtocol::ramp_cohesion(World& world, double t) const {
  // At the first look at or after the ramp's end (or at once, without a
  // ramp) exactly 0.
  const bool ended = reached(t, clog_time_ + criteria_.unclog_ramp, world.settings().dt);
  const double k_coh = ended ? 0.0 : k_coh_at_clog_ * (1.0 - (t - clog_time_) / criteria_.unclog_ramp);
  if (k_coh != world.settings().law.k_coh) {
    world.settings().law.k_coh = k_coh;
    world.set_forces_valid(false);  // the next step starts from the forces of the new k_coh
  }
  return ended;
}

std::string DrainingProtocol::state_json() const {
  nlohmann::json j;
  j["phase"] = static_cast<int>(phase_);
  j["outcome"] = static_cast<int>(outcome_);
  j["next_check"] = next_check_;
  j["rest_since"] = rest_since_;
  j["opening_time"] = opening_time_;
  j["settled_by_criterion"] = settled_by_criterion_;
  j["clog_time"] = clog_time_;
  j["k_coh_at_clog"] = k_coh_at_clog_;
  j["cohesion_off_at"] = cohesion_off_at_;
  j["flow_resumed"] = flow_resumed_;
  j["ended_at_time_limit"] = ended_at_time_limit_;
  j["opening_pairs"] = opening_pairs_;
  j["t"] = t_;
  j["below"] = below_;
  j["above"] = above_;
  return j.dump();
}

void DrainingProtocol::restore_state(const std::string& text) {
  const nlohmann::json j = nlohmann::json::parse(text);
  phase_ = static_cast<DrainPhase>(j.at("phase").get<int>());
  outcome_ = static_cast<DrainOutcome>(j.at("outcome").get<int>());
  next_check_ = j.at("next_check").get<double>();
  rest_since_ = j.at("rest_since").get<double>();
  opening_time_ = j.at("opening_time").get<double>();
  settled_by_criterion_ = j.at("settled_by_criterion").get<bool>();
  clog_time_ = j.at("clog_time").get<double>();
  // A checkpoint of a run made before the ramp set k_coh to 0 at the clog
  // (-1 before one): ramping from 0 keeps it there.
  k_coh_at_clog_ = j.value("k_coh_at_clog", 0.0);
  cohesion_off_at_ = j.value("cohesion_off_at", clog_time_);
  flow_resumed_ = j.at("flow_resumed").get<bool>();
  ended_at_time_limit_ = j.at("ended_at_time_limit").get<bool>();
  opening_pairs_ = j.at("opening_pairs").get<std::vector<std::pair<int, int>>>();
  t_ = j.at("t").get<std::vector<double>>();
  below_ = j.at("below").get<std::vector<double>>();
  above_ = j.at("above").get<std::vector<double>>();
  // The outflow bookkeeping follows from the looks' series (outflow is a new
  // largest count; the opening restarts the clock): derived, not stored, so
  // that a checkpoint of a run made when every change of the count was
  // outflow resumes by the rule of today.
  last_below_ = 0;
  last_outflow_time_ = 0.0;
  below_at_clog_ = 0;
  for (std::size_t k = 0; k < t_.size(); ++k) {
    if (below_[k] > last_below_) {
      last_below_ = static_cast<int>(below_[k]);
      last_outflow_time_ = t_[k];
    }
    if (clog_time_ >= 0.0 && t_[k] <= clog_time_) below_at_clog_ = last_below_;
  }
  if (opening_time_ >= 0.0) last_outflow_time_ = std::max(last_outflow_time_, opening_time_);
}

}  // namespace polygran
