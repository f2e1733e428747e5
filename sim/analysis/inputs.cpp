#include "analysis/inputs.h"

#include <algorithm>
#include <stdexcept>

#include "contacts/contact.h"
#include "core/particles.h"
#include "geometry/overlap.h"

namespace polygran::analysis {

void CraterGeometry::validate() const {
  const bool ok = x_left < x_outlet_left && x_outlet_left <= x_outlet_right &&
                  x_outlet_right < x_right && y_collect < y_floor &&
                  collect_left() < collect_right();
  if (!ok)
    throw std::invalid_argument(
        "CraterGeometry: need x_left < x_outlet_left <= x_outlet_right < x_right, "
        "y_collect < y_floor and collect_left < collect_right");
}

double mean_diameter(const GrainsView& grains) {
  if (grains.radius.empty()) return 0.0;
  double sum = 0.0;
  for (double r : grains.radius) sum += 2.0 * r;
  return sum / static_cast<double>(grains.radius.size());
}

GrainsView grains_view(const Particles& particles, bool with_velocity) {
  GrainsView g;
  g.corners = Span<Vec2>(particles.world_corners);
  g.corner_begin = Span<int>(particles.corner_begin);
  g.corner_count = Span<int>(particles.corner_count);
  g.position = Span<Vec2>(particles.position);
  g.radius = Span<double>(particles.radius);
  if (with_velocity) g.velocity = Span<Vec2>(particles.velocity);
  return g;
}

std::vector<ContactSample> contact_samples(const Particles& particles, const std::vector<Wall>& walls,
                                           const ContactList& particle_contacts,
                                           const ContactList& wall_contacts) {
  std::vector<ContactSample> out;
  out.reserve(particle_contacts.items.size() + wall_contacts.items.size());
  auto add = [&](const ContactList& list, bool with_walls) {
    const bool recorded = list.has_details();
    for (std::size_t k = 0; k < list.items.size(); ++k) {
      const Contact& c = list.items[k];
      const int j = with_walls ? -1 - c.j : c.j;
      if (recorded) {
        out.push_back({c.i, j, list.details[k].contact_length, list.details[k].overlap_area});
        continue;
      }
      const Overlap g = overlap(particles.view(c.i),
                               with_walls ? walls.at(c.j).view() : particles.view(c.j));
      if (g.status != OverlapStatus::overlapping)
        throw std::logic_error("contact_samples: contact (" + std::to_string(c.i) + ", " +
                               std::to_string(c.j) + ") no longer overlaps; expected the "
                               "positions of the force evaluation that found it");
      out.push_back({c.i, j, g.contact_length, g.overlap_area});
    }
  };
  add(particle_contacts, false);
  add(wall_contacts, true);
  return out;
}

namespace {
std::vector<Pair> sorted_unique(std::vector<Pair> pairs) {
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  return pairs;
}
}  // namespace

std::vector<Pair> contact_pairs(const ContactList& particle_contacts) {
  std::vector<Pair> pairs;
  pairs.reserve(particle_contacts.items.size());
  for (const Contact& c : particle_contacts.items)
    if (c.i != c.j) pairs.emplace_back(std::min(c.i, c.j), std::max(c.i, c.j));
  return sorted_unique(std::move(pairs));
}

std::vector<Pair> contact_pairs(Span<ContactSample> contacts) {
  std::vector<Pair> pairs;
  pairs.reserve(contacts.size());
  for (const ContactSample& c : contacts)
    if (c.j >= 0 && c.i != c.j) pairs.emplace_back(std::min(c.i, c.j), std::max(c.i, c.j));
  return sorted_unique(std::move(pairs));
}

}  // namespace polygran::analysis
