#include "scenes/filling.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "geometry/polygon.h"

namespace polygran {

double max_radius(const ParticleSpec& spec) { return spec.radius * (1.0 + spec.polydispersity); }

std::vector<Vec2> draw_particle(const ParticleSpec& spec, const Vec2& c, SceneRng& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double r = spec.radius * (1.0 + spec.polydispersity * (2.0 * unit(rng) - 1.0));
  const double phase = 2.0 * M_PI * unit(rng);
  std::vector<Vec2> corners = regular_polygon(spec.corners, r, phase);
  for (Vec2& x : corners) x += c;
  return corners;
}

namespace {

// The grid of a filling: its pitch (5% clearance between neighbouring
// bounding circles) and the slots of each row.
struct FillGrid {
  double pitch, half;
  const FillRegion& region;
  FillGrid(const ParticleSpec& spec, const FillRegion& r) : pitch(2.1 * max_radius(spec)), half(0.5 * pitch), region(r) {}
  // Horizontal room a circle of radius `half` needs beside a side inclined
  // with cotangent c: half / sin = half sqrt(1 + c^2), beyond the slot half.
  double extra(double c) const { return half * (std::sqrt(1.0 + c * c) - 1.0); }
  // Row `row` lies at height y; its slots span [lo, hi]. Returns how many
  // particles it holds.
  int slots(int row, double& y, double& lo, double& hi) const {
    y = region.y_min + (row + 0.5) * pitch;
    const double h = y - region.y_min;
    lo = region.x_min - region.cot_left * h + extra(region.cot_left);
    hi = region.x_max + region.cot_right * h - extra(region.cot_right);
    return static_cast<int>(std::floor((hi - lo) / pitch));
  }
};

}  // namespace

int first_row_slots(const ParticleSpec& spec, const FillRegion& region) {
  double y, lo, hi;
  return FillGrid(spec, region).slots(0, y, lo, hi);
}

int fill_rows(World& world, const ParticleSpec& spec, const FillRegion& region, SceneRng& rng,
              int first_layer) {
  const double r_max = max_radius(spec);
  const FillGrid grid(spec, region);
  const double pitch = grid.pitch;
  double y, lo, hi;
  if (grid.slots(0, y, lo, hi) < 1)
    throw std::invalid_argument("filling: a region of width " +
                                message_number(region.x_max - region.x_min) +
                                " m holds no particle of the largest diameter, " + message_number(2 * r_max) +
                                " m; expected a width of at least " + message_number(pitch) + " m");
  // Counted before any is added: a scene too large for the World's limit is
  // refused at once, not after filling the memory.
  std::int64_t count = 0;
  for (int row = 0; row < region.rows; ++row) count += grid.slots(row, y, lo, hi);
  const std::int64_t limit = world.settings().max_particles;
  if (world.particles().size() + count > limit)
    throw std::length_error("filling: " + std::to_string(region.rows) + " rows of particles of largest diameter " +
                            message_number(2 * r_max) + " m would add " + std::to_string(count) +
                            " particles to the " + std::to_string(world.particles().size()) + " there, " +
                            std::to_string(world.particles().size() + count) +
                            " in all, more than max_particles = " + std::to_string(limit) +
                            " (run.max_particles); expected a smaller box or filling, or a larger limit");
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int added = 0;
  for (int row = 0; row < region.rows; ++row) {
    const int per_row = grid.slots(row, y, lo, hi);
    // A random horizontal offset per row keeps the rows from stacking into
    // columns (monodisperse grains order readily, paper Section 3).
    const double offset = (hi - lo - per_row * pitch) * unit(rng);
    const int layer = first_layer + row / region.rows_per_layer;
    for (int k = 0; k < per_row; ++k) {
      const Vec2 c(lo + offset + (k + 0.5) * pitch, y);
      world.add_particle(draw_particle(spec, c, rng), spec.density, Vec2::Zero(), 0.0, layer);
      ++added;
    }
  }
  return added;
}

std::string message_number(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

}  // namespace polygran
