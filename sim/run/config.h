// Run configurations: TOML files (toml++), validated against one registry of
// keys, which is also the source of docs/configuration.md.
//
// Every key has a type, a default, an allowed range or set of choices, a unit
// and a description. Parsing rejects, with the file, line and key named:
// syntax errors, unknown keys (with the nearest valid key), wrong types and
// out-of-range values. The resolved configuration (defaults included) is
// written back as TOML into the run folder.
#pragma once

#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "core/world.h"
#include "scenes/crater.h"
#include "scenes/draining.h"
#include "scenes/hopper.h"
#include "scenes/particle_spec.h"

namespace polygran {

// A configuration that cannot be used. The message names the source (file or
// --set), the line where known, the key, what was found and what was expected.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

using ConfigValue = std::variant<bool, std::int64_t, double, std::string>;

enum class KeyType { boolean, integer, real, text };

struct KeySpec {
  std::string key;  // dotted: table.key
  KeyType type;
  ConfigValue default_value;
  double min = -1e300, max = 1e300;  // inclusive bounds for numbers
  bool min_exclusive = false;
  std::vector<std::string> choices;  // for text keys with a fixed set of values
  std::string unit;
  std::string doc;
};

// The registry: every key the code accepts.
const std::vector<KeySpec>& config_keys();

// A hand-placed body of a free scene (arrays of tables free.particle / free.wall).
struct FreeBody {
  std::vector<Vec2> corners;  // world frame, counter-clockwise
  Vec2 velocity = Vec2::Zero();
  double angular_velocity = 0.0;
  double density = 0.0;  // 0: particles.density
  std::string name;      // walls
  int layer = 0;
};

struct Config {
  std::map<std::string, ConfigValue> values;  // every registry key, resolved
  std::vector<FreeBody> free_particles, free_walls;
  std::string source;                          // file name, for messages
  std::map<std::string, std::string> origin;   // where a key was set: "file:line" or "--set k=v"

  // Where `key` was set, for messages: its line or its --set, else the file
  // (a default).
  std::string where(const std::string& key) const {
    const auto it = origin.find(key);
    return it != origin.end() ? it->second : source;
  }

  double real(const std::string& key) const;
  std::int64_t integer(const std::string& key) const;
  bool boolean(const std::string& key) const;
  const std::string& text(const std::string& key) const;

  // Typed views of the configuration.
  WorldSettings world_settings() const;
  ParticleSpec particle_spec() const;
  CraterConfig crater() const;
  HopperConfig hopper() const;
  DrainingCriteria draining() const;
};

// Parses TOML text. `source` names the file in messages. Each override is
// "key=value" with a TOML value (e.g. law.k_coh=2e5, scene="pile"), named
// "--set key=value" in messages; `varied` are applied after them, named
// "--vary key=value" (a sweep's value for one run).
Config parse_config(const std::string& text, const std::string& source,
                    const std::vector<std::string>& overrides = {},
                    const std::vector<std::string>& varied = {});
Config load_config(const std::string& path, const std::vector<std::string>& overrides = {},
                   const std::vector<std::string>& varied = {});

// The resolved configuration as TOML (every key, defaults included), which
// parse_config reads back to the same values.
std::string to_toml(const Config& config);

// A value as TOML writes it (for messages and config.toml).
std::string value_text(const ConfigValue& v);

// The key reference in Markdown (docs/configuration.md is this text).
std::string config_reference_markdown();

// The registry key nearest to `key` (edit distance), for "did you mean".
std::string nearest_key(const std::string& key);

}  // namespace polygran
