#include "run/experiment.h"

#include <algorithm>
#include <nlohmann/json.hpp>

namespace polygran {

std::string CraterExperiment::status() const {
  std::string s = to_string(protocol_.phase());
  if (protocol_.phase() == DrainPhase::done) {
    // Printed as words, as the pile's "done (time limit)".
    std::string outcome = to_string(protocol_.outcome());
    std::replace(outcome.begin(), outcome.end(), '_', ' ');
    // A crater whose stopper was never removed has no crater to measure
    // (its state metrics are null): said where a sweep's table and the
    // finish line show the status.
    if (protocol_.opening_time() < 0.0) outcome += ", before the stopper was removed";
    s += " (" + outcome + ")";
  }
  return s;
}

void SettlingExperiment::after_step(World& world) {
  const double dt = world.settings().dt;
  if (!looks_at(world.time(), dt)) return;
  next_check_ = next_grid_time(world.time(), check_interval_);
  const int n = world.particles().size();
  at_rest_ = n == 0 || world.kinetic_energy() / n < rest_energy_;
  if (!at_rest_) rest_since_ = -1.0;
  else if (rest_since_ < 0) rest_since_ = world.time();
  const bool held = at_rest_ && world.time() - rest_since_ >= static_hold_;
  time_limit_ = !held && reached(world.time(), max_time_, dt);
  done_ = held || time_limit_;
}

std::string SettlingExperiment::status() const {
  return done_ ? (time_limit_ ? "done (time limit)" : "done (at rest)") : (at_rest_ ? "at rest" : "settling");
}

std::string SettlingExperiment::state_json() const {
  return nlohmann::json{{"next_check", next_check_}, {"rest_since", rest_since_},
                        {"at_rest", at_rest_}, {"done", done_}, {"time_limit", time_limit_}}
      .dump();
}

void SettlingExperiment::restore_state(const std::string& text) {
  const nlohmann::json j = nlohmann::json::parse(text);
  next_check_ = j.at("next_check").get<double>();
  rest_since_ = j.at("rest_since").get<double>();
  at_rest_ = j.at("at_rest").get<bool>();
  done_ = j.at("done").get<bool>();
  time_limit_ = j.at("time_limit").get<bool>();
}

}  // namespace polygran
