#include "run/config.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include <toml++/toml.h>

#include "geometry/polygon.h"

namespace polygran {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

KeySpec real(std::string key, double def, double lo, double hi, std::string unit, std::string doc,
             bool lo_exclusive = false) {
  KeySpec k{std::move(key), KeyType::real, def, lo, hi, lo_exclusive, {}, std::move(unit), std::move(doc)};
  return k;
}
KeySpec integer(std::string key, std::int64_t def, double lo, double hi, std::string doc) {
  return KeySpec{std::move(key), KeyType::integer, def, lo, hi, false, {}, "", std::move(doc)};
}
KeySpec boolean(std::string key, bool def, std::string doc) {
  return KeySpec{std::move(key), KeyType::boolean, def, 0, 0, false, {}, "", std::move(doc)};
}
KeySpec choice(std::string key, std::string def, std::vector<std::string> choices, std::string doc) {
  return KeySpec{std::move(key), KeyType::text, std::move(def), 0, 0, false, std::move(choices), "",
                 std::move(doc)};
}

std::vector<KeySpec> make_registry() {
  return {
      choice("run.scene", "crater", {"crater", "hopper", "pile", "free"},
             "The experiment: the draining crater, a hopper, a pile settling in a box, or a free "
             "scene of bodies listed in [[free.particle]] and [[free.wall]]."),
      integer("run.seed", 1, 0, 9.2e18, "Seed of the scene's random numbers (sizes, orientations, positions)."),
      integer("run.threads", 0, 0, 1024,
              "OpenMP threads; 0 uses OMP_NUM_THREADS or all cores. Results do not depend on it."),
      integer("run.max_particles", 2000000, 1, 1e9,
              "A scene that would hold more particles is refused before it is filled: a guard against a "
              "size typed wrong (a 15-gon takes about 1 kB; the paper's runs hold 10,000-20,000)."),
      real("run.max_time", 5.0, 0.0, kInf, "s", "Simulated time after which the run stops in any case: at the protocol's first look at or "
           "after it (looks come every protocol.check_interval), i.e. at most one check interval "
           "and a step later.", true),

      real("output.frame_interval", 0.02, 0.0, kInf, "s",
           "Simulated time between two frames of the VTK time series.", true),
      real("output.checkpoint_interval", 60.0, 0.1, kInf, "s",
           "Wall-clock time between two checkpoints (a checkpoint is also written at the start, on "
           "SIGINT/SIGTERM and at the end)."),
      real("output.progress_interval", 2.0, 0.05, kInf, "s", "Wall-clock time between two progress reports."),
      integer("output.compression_level", 0, 0, 9,
              "zlib compression of the .vtp frames: 0 the run-length strategy (fastest, about 15% "
              "larger), 1 (fast) to 9 (smallest)."),
      boolean("output.analysis", true,
              "Analyse the final state (metrics.json and CSV files). A sweep needs it (its table is made of the metrics)."),
      boolean("output.figures", true,
              "Render the figures of the final state (figures/*.png); for a sweep, the plots of its table."),

      // How a run is measured, not how it runs: may differ on resume, and
      // `polygran analyze` measures with config.toml's values.
      real("analysis.bin_width", 0.5, 0.0, 5.0, "d",
           "Largest width of the bins of the heap outlines (paper Fig. 1: narrower than a particle); "
           "each range is cut into equal bins no wider.", true),
      real("analysis.floor_threshold", 0.0, 0.0, 5.0, "d",
           "Height up to which a bin of an outline is bare floor (the foot of a slope or heap); 1 "
           "leaves a layer of single grains at the feet out of the base (docs/metrics.md, The heap)."),
      choice("analysis.slope_reference", "equal_area", {"equal_area", "least_squares"},
             "The straight slope the raggedness residual of A and B is taken about: equal_area, the "
             "line of Eq. 0.2 through the toe (the paper's); least_squares, the line fitted to the bin "
             "tops, which a straight slope ending above the floor leaves no residual (docs/metrics.md, "
             "Raggedness)."),

      real("law.youngs_modulus", 1e7, 0.0, kInf, "N/m",
           "Young's modulus Y of the 2D elastic force Y A / l_c (paper: 1e7).", true),
      real("law.normal_damping", 1.0, 0.0, 1e3, "",
           "gamma_n of the normal damping gamma_n sqrt(Y m_red) dA/dt / l_c (dimensionless)."),
      boolean("law.damping_couple", false,
              "Spread the normal damping along the contact line: besides its resultant, the couple "
              "-gamma_n sqrt(Y m_red) l^3 (omega_j - omega_i) / (12 l_c), which damps a polygon rocking on "
              "one of its faces (with the resultant only, the paper's form, such a polygon rocks on); it "
              "does not damp a particle rocking from corner to corner (docs/ARCHITECTURE.md)."),
      real("law.k_coh", 0.0, 0.0, 1e12, "N/m", "Cohesion strength: F_coh = k_coh l (paper Eq. 0.1)."),
      real("law.mu", 0.6, 0.0, 100.0, "",
           "Coulomb friction coefficient, static = dynamic (paper: 0.6). The limit is mu times the repulsive "
           "part of the normal force (elastic + damping), not the net force: cohesion presses a contact "
           "at zero load with Y A / l_c, and that holds it against sliding."),
      real("law.tangential_stiffness_ratio", 0.5, 0.0, 100.0, "",
           "Tangential spring stiffness as a fraction of the normal contact stiffness Y l / l_c."),
      real("law.tangential_damping", 1.0, 0.0, 1e3, "",
           "gamma_t of the tangential damping gamma_t sqrt(m_red k_t) v_t (dimensionless)."),
      choice("law.force_point", "crossing_midpoint", {"crossing_midpoint", "overlap_centroid"},
             "Where the contact forces act: the midpoint of the crossing points S1 S2 (paper) or the "
             "centroid of the overlap polygon. At the midpoint a face pressed flat and tilted is turned "
             "further, at the centroid back; a grain glued on one contact can rock with growing swings at "
             "the midpoint, and the crater's angles differ (docs/ARCHITECTURE.md, \"The force point\")."),

      real("integration.dt", 2e-6, 0.0, 1e-2, "s", "Time step (paper: 2e-6).", true),
      real("integration.gravity", 9.81, 0.0, 1e4, "m/s^2", "Gravitational acceleration, along -y."),
      real("integration.max_overlap_fraction", 0.05, 0.0, 1.0, "",
           "An overlap larger than this fraction of the smaller particle's area stops the run as "
           "blown up.", true),
      real("integration.max_speed", 100.0, 0.0, kInf, "m/s",
           "A particle faster than this stops the run as blown up.", true),

      integer("particles.corners", 15, 3, kMaxCorners, "Corners of the regular polygons (paper: 15 or 63)."),
      real("particles.diameter", 1e-3, 0.0, 10.0, "m",
           "Particle diameter d = 2 r, r the circumradius (paper: 1 mm).", true),
      real("particles.polydispersity", 0.0, 0.0, 0.9, "",
           "Radii uniform in [(1 - p) r, (1 + p) r] (paper's polydisperse series: 0.25)."),
      real("particles.density", 5000.0, 0.0, kInf, "kg/m^2", "Areal density (paper: 5000).", true),

      real("crater.box_width", 40.0, 0.0, 1e5, "d", "Inner width W of the box, in particle diameters (paper: 160-200).", true),
      real("crater.fill_height", 30.0, 0.0, 1e5, "d", "Height of the loose initial filling, in particle diameters.", true),
      real("crater.outlet_width", 10.0, 0.0, 1e5, "d", "Width of the outlet, in particle diameters (paper: 12-40).", true),
      real("crater.collect_depth", 30.0, 0.0, 1e5, "d",
           "Depth of the collecting floor (region C) below the box floor, in particle diameters.", true),
      real("crater.collect_width", 3.0, 1.0, 1e3, "W", "Length of the collecting floor, in box widths."),
      integer("crater.rows_per_layer", 4, 1, 1e6, "Rows of particles per filling layer (the shaded layers of Figs. 4, 5)."),
      real("crater.wall_thickness", 2.0, 0.0, 1e3, "d", "Thickness of walls and floors, in particle diameters.", true),

      real("protocol.check_interval", 1e-3, 0.0, kInf, "s",
           "Simulated time between two looks of the protocol (rest, outflow, clogging).", true),
      real("protocol.rest_kinetic_energy", 1e-9, 0.0, kInf, "J",
           "Mean kinetic energy per particle below which the system counts as at rest.", true),
      real("protocol.settle_hold", 0.02, 0.0, kInf, "s", "Time at rest before the stopper is removed."),
      real("protocol.max_settle_time", 1.0, 0.0, kInf, "s", "The stopper is removed at the latest then."),
      real("protocol.static_hold", 0.05, 0.0, kInf, "s", "Time at rest after which a run is static and ends."),
      real("protocol.clog_time", 0.1, 0.0, kInf, "s",
           "Time without outflow (no new largest count of particles below the floor: a grain rocking across the floor line is no flow), with material over the outlet, "
           "after which the outlet counts as clogged (at rest for protocol.static_hold with material over "
           "the outlet is a clog too). With protocol.unclog the flow must resume within twice this time "
           "after k_coh reached 0, else the outcome is still_clogged.", true),
      boolean("protocol.unclog", false,
              "On a clog, take k_coh to 0 (over protocol.unclog_ramp) and go on, reporting whether the flow "
              "resumes (paper Fig. 8)."),
      real("protocol.unclog_ramp", 0.02, 0.0, kInf, "s",
           "Time over which the unclogging test takes k_coh linearly to 0, a step at each look of the protocol. "
           "Cohesion holds its contacts Y A / l_c = k_coh l deep; switched off at once (0) they spring apart with "
           "that elastic energy, and at k_coh = 2e5 N/m threw grains out of the clog at 0.85 m/s."),
      integer("protocol.unclog_particles", 3, 1, 1e9,
              "Particles that must leave after the clog, in the unclogging test, for the flow to count as resumed."),

      real("hopper.outlet_width", 8.0, 0.0, 1e5, "d", "Width of the hopper's outlet, in particle diameters.", true),
      real("hopper.wall_angle", 60.0, 0.0, 90.0, "deg", "Inclination of the hopper's walls from the horizontal.", true),
      real("hopper.fill_height", 30.0, 0.0, 1e5, "d", "Height of the loose filling above the outlet, in particle diameters.", true),
      real("hopper.collect_depth", 20.0, 0.0, 1e5, "d", "Depth of the collecting floor below the outlet, in particle diameters.", true),
      integer("hopper.rows_per_layer", 4, 1, 1e6, "Rows of particles per filling layer."),
      real("hopper.wall_thickness", 2.0, 0.0, 1e3, "d", "Thickness of the walls, in particle diameters.", true),

      real("pile.width", 20.0, 0.0, 1e5, "d", "Inner width of the pile's box, in particle diameters.", true),
      integer("pile.rows", 10, 1, 1e6, "Rows of particles dropped into the box."),
      integer("pile.rows_per_layer", 2, 1, 1e6, "Rows per filling layer."),
  };
}

const KeySpec* find_key(const std::string& key) {
  for (const KeySpec& k : config_keys())
    if (k.key == key) return &k;
  return nullptr;
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1])});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string type_name(KeyType t) {
  switch (t) {
    case KeyType::boolean: return "a boolean (true or false)";
    case KeyType::integer: return "an integer";
    case KeyType::real: return "a number";
    case KeyType::text: return "a string";
  }
  return "?";
}

std::string node_type_name(const toml::node& n) {
  if (n.is_string()) return "a string";
  if (n.is_integer()) return "an integer";
  if (n.is_floating_point()) return "a number";
  if (n.is_boolean()) return "a boolean";
  if (n.is_array()) return "an array";
  if (n.is_table()) return "a table";
  return "a date or time";
}

// The shortest text that reads back as exactly v ("0.6", not
// "0.59999999999999998"), so config.toml round-trips and messages echo what
// the user wrote.
std::string format_number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  // Plain digits in the usual range (100000.0, 0.002), exponents outside it.
  const double a = std::fabs(v);
  const bool plain = a == 0.0 || (a >= 1e-4 && a < 1e15);
  char buf[64];
  const auto end =
      std::to_chars(buf, buf + sizeof buf, v, plain ? std::chars_format::fixed : std::chars_format::scientific).ptr;
  std::string s(buf, end);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // keep it a TOML float
  return s;
}

}  // namespace

std::string value_text(const ConfigValue& v) {
  if (std::holds_alternative<bool>(v)) return std::get<bool>(v) ? "true" : "false";
  if (std::holds_alternative<std::int64_t>(v)) return std::to_string(std::get<std::int64_t>(v));
  if (std::holds_alternative<double>(v)) return format_number(std::get<double>(v));
  std::ostringstream os;
  os << toml::value<std::string>(std::get<std::string>(v));
  return os.str();
}

namespace {

std::string range_text(const KeySpec& k) {
  if (!k.choices.empty()) {
    std::string s = "one of";
    for (const auto& c : k.choices) s += " \"" + c + "\"";
    return s;
  }
  if (k.type == KeyType::boolean) return "true or false";
  std::ostringstream os;
  const bool lo = k.min > -1e300, hi = k.max < 1e300 && std::isfinite(k.max);
  if (lo && hi) os << (k.min_exclusive ? "(" : "[") << k.min << ", " << k.max << "]";
  else if (lo) os << (k.min_exclusive ? "> " : ">= ") << k.min;
  else if (hi) os << "<= " << k.max;
  return os.str();
}

std::string where(const std::string& source, const toml::node& n) {
  std::ostringstream os;
  os << source;
  if (n.source().begin.line > 0) os << ":" << n.source().begin.line;
  return os.str();
}

// Converts and checks one value against its key.
ConfigValue convert(const KeySpec& k, const toml::node& n, const std::string& at) {
  auto fail = [&](const std::string& what) {
    throw ConfigError(at + ": key '" + k.key + "' " + what);
  };
  ConfigValue v;
  switch (k.type) {
    case KeyType::boolean:
      if (!n.is_boolean()) fail("is " + node_type_name(n) + "; expected " + type_name(k.type));
      v = n.as_boolean()->get();
      break;
    case KeyType::integer:
      if (!n.is_integer()) fail("is " + node_type_name(n) + "; expected " + type_name(k.type));
      v = n.as_integer()->get();
      break;
    case KeyType::real:
      if (n.is_integer()) v = static_cast<double>(n.as_integer()->get());
      else if (n.is_floating_point()) v = n.as_floating_point()->get();
      else fail("is " + node_type_name(n) + "; expected " + type_name(k.type));
      break;
    case KeyType::text:
      if (!n.is_string()) fail("is " + node_type_name(n) + "; expected " + type_name(k.type));
      v = n.as_string()->get();
      break;
  }
  if (k.type == KeyType::integer || k.type == KeyType::real) {
    const double x = k.type == KeyType::integer ? static_cast<double>(std::get<std::int64_t>(v))
                                                 : std::get<double>(v);
    const bool below = k.min_exclusive ? !(x > k.min) : !(x >= k.min);
    if (!std::isfinite(x) || below || x > k.max) {
      std::ostringstream os;
      os << "= " << value_text(v) << (std::isfinite(x) ? " is out of range" : " is not a finite number")
         << "; expected " << range_text(k);
      if (!k.unit.empty()) os << " (" << k.unit << ")";
      fail(os.str());
    }
  }
  if (!k.choices.empty() &&
      std::find(k.choices.begin(), k.choices.end(), std::get<std::string>(v)) == k.choices.end())
    fail("= " + value_text(v) + " is not allowed; expected " + range_text(k));
  return v;
}

Vec2 read_pair(const toml::node& n, const std::string& at, const std::string& key) {
  const toml::array* a = n.as_array();
  if (!a || a->size() != 2 || !(*a)[0].is_number() || !(*a)[1].is_number())
    throw ConfigError(at + ": key '" + key + "' must be an array of two numbers [x, y]");
  const Vec2 x((*a)[0].value<double>().value(), (*a)[1].value<double>().value());
  if (!std::isfinite(x.x()) || !std::isfinite(x.y()))
    throw ConfigError(at + ": key '" + key + "' must be an array of two finite numbers [x, y]");
  return x;
}

FreeBody read_body(const toml::table& t, const std::string& source, const std::string& table,
                   bool is_wall) {
  FreeBody b;
  const std::string at = where(source, t);
  bool has_points = false, has_polygon = false, has_centre = false;
  std::string regular_key, regular_at;  // the first of centre, radius, angle given, and where
  int corners = 0;
  double radius = 0.0, angle = 0.0;
  Vec2 centre = Vec2::Zero();
  const std::vector<std::string> allowed =
      is_wall ? std::vector<std::string>{"points", "name"}
              : std::vector<std::string>{"points", "corners", "radius", "centre", "angle", "velocity",
                                         "angular_velocity", "density", "layer"};
  for (auto&& [key, node] : t) {
    const std::string k(key.str());
    const std::string here = where(source, node);
    const std::string full = table + "." + k;
    if (std::find(allowed.begin(), allowed.end(), k) == allowed.end()) {
      std::string options;
      for (const auto& a : allowed) options += " " + a;
      throw ConfigError(here + ": unknown key '" + full + "'; expected one of:" + options);
    }
    if ((k == "centre" || k == "radius" || k == "angle") && regular_key.empty()) {
      regular_key = full;
      regular_at = here;
    }
    if (k == "points") {
      const toml::array* a = node.as_array();
      if (!a) throw ConfigError(here + ": key '" + full + "' must be an array of [x, y] points");
      for (const toml::node& p : *a) b.corners.push_back(read_pair(p, here, full));
      has_points = true;
    } else if (k == "name") {
      if (!node.is_string()) throw ConfigError(here + ": key '" + full + "' must be a string");
      b.name = node.as_string()->get();
    } else if (k == "corners" || k == "layer") {
      if (!node.is_integer()) throw ConfigError(here + ": key '" + full + "' must be an integer");
      const std::int64_t v = node.as_integer()->get();
      if (k == "corners" && (v < 3 || v > kMaxCorners))
        throw ConfigError(here + ": key '" + full + "' = " + std::to_string(v) + "; expected [3, " +
                          std::to_string(kMaxCorners) + "]");
      if (k == "layer" && (v < 0 || v > 1000000))
        throw ConfigError(here + ": key '" + full + "' = " + std::to_string(v) +
                          "; expected a filling layer in [0, 1000000]");
      (k == "corners" ? corners : b.layer) = static_cast<int>(v);
      has_polygon = has_polygon || k == "corners";
    } else if (k == "centre" || k == "velocity") {
      (k == "centre" ? centre : b.velocity) = read_pair(node, here, full);
      has_centre = has_centre || k == "centre";
    } else {
      if (!node.is_number()) throw ConfigError(here + ": key '" + full + "' must be a number");
      const double x = node.value<double>().value();
      if (!std::isfinite(x))
        throw ConfigError(here + ": key '" + full + "' = " + value_text(x) + "; expected a finite number");
      if (k == "density" && !(x > 0.0))
        throw ConfigError(here + ": key '" + full + "' = " + value_text(x) +
                          "; expected a density > 0 (kg/m^2), or no key for particles.density");
      if (k == "radius") radius = x;
      else if (k == "angle") angle = x;
      else if (k == "angular_velocity") b.angular_velocity = x;
      else if (k == "density") b.density = x;
    }
  }
  if (has_points == has_polygon)
    throw ConfigError(at + ": a " + table +
                      " needs either points = [[x, y], ...] or corners, radius and centre");
  // Given with points, they would be dropped unseen: points are the corners.
  if (has_points && !regular_key.empty())
    throw ConfigError(regular_at + ": key '" + regular_key + "' belongs to a " + table +
                      " given by corners, radius and centre (angle); this one is given by points, its corners "
                      "in the world frame; expected one form");
  if (has_polygon && !has_centre)
    throw ConfigError(at + ": a " + table + " given by corners and radius needs centre = [x, y] (m)");
  if (has_polygon) {
    if (corners < 3 || corners > kMaxCorners || !(radius > 0.0))
      throw ConfigError(at + ": " + table + " needs corners in [3, " + std::to_string(kMaxCorners) +
                        "] and radius > 0, got corners = " + std::to_string(corners) +
                        ", radius = " + std::to_string(radius));
    for (int m = 0; m < corners; ++m) {
      const double a = angle + 2.0 * M_PI * m / corners;
      b.corners.push_back(centre + radius * Vec2(std::cos(a), std::sin(a)));
    }
  }
  return b;
}

void overlay(Config& c, const toml::table& root, const std::string& source) {
  for (auto&& [tkey, tnode] : root) {
    const std::string table(tkey.str());
    if (table == "free") {
      const toml::table* ft = tnode.as_table();
      if (!ft) throw ConfigError(where(source, tnode) + ": 'free' must be a table");
      for (auto&& [k, n] : *ft) {
        const std::string key(k.str());
        const toml::array* arr = n.as_array();
        if ((key != "particle" && key != "wall") || !arr || !arr->is_array_of_tables())
          throw ConfigError(where(source, n) + ": unknown key 'free." + key +
                            "'; expected [[free.particle]] or [[free.wall]] tables");
        for (const toml::node& body : *arr)
          (key == "wall" ? c.free_walls : c.free_particles)
              .push_back(read_body(*body.as_table(), source, "free." + key, key == "wall"));
      }
      continue;
    }
    const toml::table* t = tnode.as_table();
    if (!t) {
      throw ConfigError(where(source, tnode) + ": unknown key '" + table +
                        "' at the top level; expected a table such as [" +
                        nearest_key(table).substr(0, nearest_key(table).find('.')) + "]");
    }
    for (auto&& [k, n] : *t) {
      const std::string key = table + "." + std::string(k.str());
      const KeySpec* spec = find_key(key);
      if (!spec)
        throw ConfigError(where(source, n) + ": unknown key '" + key + "'; did you mean '" +
                          nearest_key(key) + "'?");
      c.values[key] = convert(*spec, n, where(source, n));
      c.origin[key] = where(source, n);
    }
  }
}

// `option` names where the assignment came from in messages: --set, or --vary
// for a sweep's value.
void apply_override(Config& c, const std::string& assignment, const std::string& option) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError(option + " " + assignment + ": expected key=value, e.g. law.k_coh=2e5");
  const std::string key = assignment.substr(0, eq);
  const KeySpec* spec = find_key(key);
  if (!spec) {
    for (const KeySpec& k : config_keys())
      if (k.key.rfind(key + ".", 0) == 0)
        throw ConfigError(option + " " + assignment + ": '" + key + "' is a table, not a key; expected one of "
                          "its keys, e.g. '" + k.key + "' (polygran keys lists them)");
    throw ConfigError(option + " " + assignment + ": unknown key '" + key + "'; did you mean '" +
                      nearest_key(key) + "'?");
  }
  std::string value = assignment.substr(eq + 1);
  // A bare word for a text key is taken as that string.
  if (spec->type == KeyType::text && (value.empty() || value.front() != '"')) value = "\"" + value + "\"";
  toml::table t;
  try {
    t = toml::parse("v = " + value);
  } catch (const toml::parse_error& e) {
    throw ConfigError(option + " " + assignment + ": the value is not valid TOML (" +
                      std::string(e.description()) + "); expected " + type_name(spec->type));
  }
  if (t.size() != 1)  // e.g. "5\nrun.seed=3": a second assignment after a line break
    throw ConfigError(option + " " + assignment + ": the value holds more than one TOML assignment; expected one " +
                      type_name(spec->type));
  c.values[key] = convert(*spec, *t.get("v"), option + " " + assignment);
  c.origin[key] = option + " " + assignment;
}

// Where a key's value came from, for a message about two keys: its file and
// line, its --set, or the default.
std::string value_origin(const Config& c, const std::string& key) {
  const auto it = c.origin.find(key);
  return it != c.origin.end() ? it->second : "the default";
}

// The place a message about keys a and b leads with: where a was given, else
// where b was, else the configuration file.
std::string where_either(const Config& c, const std::string& a, const std::string& b) {
  return c.origin.count(a) ? c.where(a) : c.where(b);
}

void check_consistency(const Config& c) {
  // Impossible crater geometry is refused before anything is written.
  if (c.text("run.scene") == "crater") {
    const double box = c.real("crater.box_width"), outlet = c.real("crater.outlet_width");
    const double largest = 1.0 + c.real("particles.polydispersity");
    if (outlet > box - 2.0 * largest)
      throw ConfigError(c.where("crater.outlet_width") + ": key 'crater.outlet_width' = " + format_number(outlet) +
                        " leaves no floor in a box of crater.box_width = " + format_number(box) +
                        "; expected at most " + format_number(box - 2.0 * largest));
    if (c.real("crater.fill_height") < 2.1 * largest)
      throw ConfigError(c.where("crater.fill_height") + ": key 'crater.fill_height' = " +
                        format_number(c.real("crater.fill_height")) +
                        " holds no row of particles; expected at least " + format_number(2.1 * largest));
    if (box < 2.1 * largest)
      throw ConfigError(c.where("crater.box_width") + ": key 'crater.box_width' = " + format_number(box) +
                        " holds no particle; expected at least " + format_number(2.1 * largest));
  }
  if (c.text("run.scene") == "pile" && c.real("pile.width") < 2.1 * (1.0 + c.real("particles.polydispersity")))
    throw ConfigError(c.where("pile.width") + ": key 'pile.width' = " + format_number(c.real("pile.width")) +
                      " holds no particle; expected at least " +
                      format_number(2.1 * (1.0 + c.real("particles.polydispersity"))));
  // A frame or a look more often than every step would repeat the same state
  // (a frame every step of a long run fills the disk).
  const double dt = c.real("integration.dt");
  for (const char* key : {"output.frame_interval", "protocol.check_interval"})
    if (c.real(key) < dt)
      throw ConfigError(where_either(c, key, "integration.dt") + ": key '" + key + "' = " +
                        format_number(c.real(key)) + " (" + value_origin(c, key) +
                        ") is shorter than the time step integration.dt = " + format_number(dt) + " (" +
                        value_origin(c, "integration.dt") + "); expected at least " + format_number(dt) + " s");
  // The protocol ends the run at its first look at or after run.max_time, at
  // most a check interval late: an interval longer than the run would let it
  // go on far past it (with 1e300 it never stopped).
  if (c.real("protocol.check_interval") > c.real("run.max_time"))
    throw ConfigError(where_either(c, "protocol.check_interval", "run.max_time") +
                      ": key 'protocol.check_interval' = " + format_number(c.real("protocol.check_interval")) +
                      " (" + value_origin(c, "protocol.check_interval") + ") is longer than run.max_time = " +
                      format_number(c.real("run.max_time")) + " (" + value_origin(c, "run.max_time") +
                      "); expected at most " + format_number(c.real("run.max_time")) + " s");
  if (c.text("run.scene") != "free" && (!c.free_particles.empty() || !c.free_walls.empty()))
    throw ConfigError(c.source + ": [[free.particle]] and [[free.wall]] tables are read by run.scene = "
                      "\"free\" only, and run.scene is \"" + c.text("run.scene") +
                      "\"; expected them removed, or run.scene = \"free\"");
  // Bodies the World would refuse, named by their table (the World numbers
  // them from 0).
  for (const auto* bodies : {&c.free_particles, &c.free_walls})
    for (std::size_t k = 0; k < bodies->size(); ++k) {
      const std::string what = std::string(bodies == &c.free_walls ? "[[free.wall]]" : "[[free.particle]]") +
                               " number " + std::to_string(k + 1);
      try {
        check_convex_ccw((*bodies)[k].corners, what);
      } catch (const std::invalid_argument& e) {
        throw ConfigError(c.source + ": " + e.what());
      }
    }
  // A particle launched faster than the blow-up limit would stop the run at
  // its first step, after its folder was written.
  for (std::size_t k = 0; k < c.free_particles.size(); ++k) {
    const Vec2& v = c.free_particles[k].velocity;
    const double speed = std::hypot(v.x(), v.y()), limit = c.real("integration.max_speed");
    if (!(speed <= limit))
      throw ConfigError(c.source + ": [[free.particle]] number " + std::to_string(k + 1) + " has a speed of " +
                        format_number(speed) + " m/s, above integration.max_speed = " + format_number(limit) +
                        " m/s; expected at most that");
  }
  if (c.text("run.scene") == "free" && c.free_particles.empty())
    throw ConfigError(c.source + ": run.scene = \"free\" needs at least one [[free.particle]]");
}

}  // namespace

const std::vector<KeySpec>& config_keys() {
  static const std::vector<KeySpec> registry = make_registry();
  return registry;
}

std::string nearest_key(const std::string& key) {
  std::string best;
  std::size_t best_d = std::string::npos;
  const auto dot = key.find('.');
  const std::string table = dot == std::string::npos ? "" : key.substr(0, dot);
  const std::string leaf = dot == std::string::npos ? key : key.substr(dot + 1);
  for (const KeySpec& k : config_keys()) {
    // Compare with the full key, with its last part (a key put in the wrong
    // table still finds its home), and count a key that starts with what was
    // typed as nearly equal (an abbreviation).
    const std::string k_table = k.key.substr(0, k.key.find('.'));
    const std::string k_leaf = k.key.substr(k_table.size() + 1);
    std::size_t d = std::min(edit_distance(key, k.key),
                             edit_distance(leaf, k_leaf) + (k_table == table ? 0 : 2));
    if (k_table == table && k_leaf.rfind(leaf, 0) == 0) d = std::min<std::size_t>(d, 1);
    if (d < best_d) {
      best_d = d;
      best = k.key;
    }
  }
  return best;
}

double Config::real(const std::string& key) const { return std::get<double>(values.at(key)); }
std::int64_t Config::integer(const std::string& key) const {
  return std::get<std::int64_t>(values.at(key));
}
bool Config::boolean(const std::string& key) const { return std::get<bool>(values.at(key)); }
const std::string& Config::text(const std::string& key) const {
  return std::get<std::string>(values.at(key));
}

Config parse_config(const std::string& text, const std::string& source,
                    const std::vector<std::string>& overrides, const std::vector<std::string>& varied) {
  Config c;
  c.source = source;
  for (const KeySpec& k : config_keys()) c.values[k.key] = k.default_value;
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << source << ":" << e.source().begin.line << ":" << e.source().begin.column
       << ": TOML syntax error: " << e.description();
    throw ConfigError(os.str());
  }
  overlay(c, root, source);
  for (const std::string& o : overrides) apply_override(c, o, "--set");
  for (const std::string& o : varied) apply_override(c, o, "--vary");
  check_consistency(c);
  return c;
}

Config load_config(const std::string& path, const std::vector<std::string>& overrides,
                   const std::vector<std::string>& varied) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot open the configuration file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_config(text.str(), path, overrides, varied);
}

std::string to_toml(const Config& c) {
  std::ostringstream os;
  os << "# Resolved polygran configuration: every key, defaults included.\n";
  std::string table;
  for (const KeySpec& k : config_keys()) {
    const std::string t = k.key.substr(0, k.key.find('.'));
    if (t != table) {
      os << "\n[" << t << "]\n";
      table = t;
    }
    os << k.key.substr(t.size() + 1) << " = " << value_text(c.values.at(k.key)) << "\n";
  }
  auto points = [&](const FreeBody& b) {
    os << "points = [";
    for (std::size_t m = 0; m < b.corners.size(); ++m)
      os << (m ? ", " : "") << "[" << format_number(b.corners[m].x()) << ", "
         << format_number(b.corners[m].y()) << "]";
    os << "]\n";
  };
  for (const FreeBody& b : c.free_particles) {
    os << "\n[[free.particle]]\n";
    points(b);
    os << "velocity = [" << format_number(b.velocity.x()) << ", " << format_number(b.velocity.y())
       << "]\nangular_velocity = " << format_number(b.angular_velocity) << "\n";
    if (b.density > 0) os << "density = " << format_number(b.density) << "\n";
    os << "layer = " << b.layer << "\n";
  }
  for (const FreeBody& b : c.free_walls) {
    os << "\n[[free.wall]]\n";
    points(b);
    if (!b.name.empty()) os << "name = " << value_text(b.name) << "\n";
  }
  return os.str();
}

std::string config_reference_markdown() {
  std::ostringstream os;
  os << "# Configuration reference\n\n"
        "Every key polygran accepts, with its default. Generated from the registry in\n"
        "`sim/run/config.cpp` (`polygran keys --markdown`); a test keeps this file and the\n"
        "registry equal. Lengths marked `d` are in particle diameters.\n";
  std::string table;
  for (const KeySpec& k : config_keys()) {
    const std::string t = k.key.substr(0, k.key.find('.'));
    if (t != table) {
      os << "\n## [" << t << "]\n\n| key | type | default | allowed | unit | meaning |\n|---|---|---|---|---|---|\n";
      table = t;
    }
    const char* type = k.type == KeyType::boolean ? "bool"
                       : k.type == KeyType::integer ? "integer"
                       : k.type == KeyType::real    ? "number"
                                                    : "string";
    std::string range = range_text(k);
    os << "| `" << k.key << "` | " << type << " | `" << value_text(k.default_value) << "` | " << range
       << " | " << k.unit << " | " << k.doc << " |\n";
  }
  os << "\n## [[free.particle]] and [[free.wall]]\n\n"
        "A free scene (`run.scene = \"free\"`) lists its bodies as arrays of tables. A particle is\n"
        "either `points = [[x, y], ...]` (counter-clockwise, convex, m) or a regular polygon\n"
        "`corners`, `radius` (circumradius, m), `centre = [x, y]` and `angle` (rad, of corner 0),\n"
        "not both (points with any of `corners`, `radius`, `centre`, `angle` is refused);\n"
        "optional `velocity = [vx, vy]` (m/s), `angular_velocity` (rad/s), `density` (kg/m^2,\n"
        "default `particles.density`) and `layer`. A wall has `points` and an optional `name`.\n";
  return os.str();
}

WorldSettings Config::world_settings() const {
  WorldSettings s;
  s.dt = real("integration.dt");
  s.gravity = Vec2(0.0, -real("integration.gravity"));
  s.threads = static_cast<int>(integer("run.threads"));
  s.max_particles = integer("run.max_particles");
  s.limits.max_overlap_fraction = real("integration.max_overlap_fraction");
  s.limits.max_speed = real("integration.max_speed");
  ContactLaw& law = s.law;
  law.youngs_modulus = real("law.youngs_modulus");
  law.normal_damping = real("law.normal_damping");
  law.k_coh = real("law.k_coh");
  law.mu = real("law.mu");
  law.tangential_stiffness_ratio = real("law.tangential_stiffness_ratio");
  law.tangential_damping = real("law.tangential_damping");
  law.damping_couple = boolean("law.damping_couple");
  law.force_point = text("law.force_point") == "overlap_centroid" ? ForcePoint::overlap_centroid
                                                                  : ForcePoint::crossing_midpoint;
  return s;
}

ParticleSpec Config::particle_spec() const {
  ParticleSpec p;
  p.corners = static_cast<int>(integer("particles.corners"));
  p.radius = 0.5 * real("particles.diameter");
  p.polydispersity = real("particles.polydispersity");
  p.density = real("particles.density");
  return p;
}

CraterConfig Config::crater() const {
  CraterConfig c;
  c.particles = particle_spec();
  c.box_width = real("crater.box_width");
  c.fill_height = real("crater.fill_height");
  c.outlet_width = real("crater.outlet_width");
  c.collect_depth = real("crater.collect_depth");
  c.collect_width = real("crater.collect_width");
  c.rows_per_layer = static_cast<int>(integer("crater.rows_per_layer"));
  c.wall_thickness = real("crater.wall_thickness");
  return c;
}

HopperConfig Config::hopper() const {
  HopperConfig h;
  h.particles = particle_spec();
  h.outlet_width = real("hopper.outlet_width");
  h.wall_angle = real("hopper.wall_angle");
  h.fill_height = real("hopper.fill_height");
  h.collect_depth = real("hopper.collect_depth");
  h.rows_per_layer = static_cast<int>(integer("hopper.rows_per_layer"));
  h.wall_thickness = real("hopper.wall_thickness");
  return h;
}

DrainingCriteria Config::draining() const {
  DrainingCriteria d;
  d.check_interval = real("protocol.check_interval");
  d.rest_kinetic_energy = real("protocol.rest_kinetic_energy");
  d.settle_hold = real("protocol.settle_hold");
  d.max_settle_time = real("protocol.max_settle_time");
  d.static_hold = real("protocol.static_hold");
  d.clog_time = real("protocol.clog_time");
  d.unclog = boolean("protocol.unclog");
  d.unclog_ramp = real("protocol.unclog_ramp");
  d.unclog_particles = static_cast<int>(integer("protocol.unclog_particles"));
  d.max_time = real("run.max_time");
  d.end_when_discharged = text("run.scene") == "hopper";
  return d;
}

}  // namespace polygran
