#include "analysis/contacts.h"

#include <algorithm>
#include <stdexcept>

namespace polygran::analysis {

namespace {

bool selected(Span<unsigned char> include, int p) {
  if (include.empty()) return true;
  return p >= 0 && static_cast<std::size_t>(p) < include.size() && include[p];
}

}  // namespace

ContactStatistics contact_statistics(Span<ContactSample> contacts, double diameter,
                                     const ContactStatsOptions& options) {
  if (!(diameter > 0.0))
    throw std::invalid_argument("contact_statistics: the particle diameter must be positive");
  ContactStatistics s;
  s.diameter = diameter;
  std::vector<double> length, area;
  length.reserve(contacts.size());
  area.reserve(contacts.size());
  for (const ContactSample& c : contacts) {
    if (c.with_wall() && !options.include_wall_contacts) continue;
    if (!selected(options.include, c.i)) continue;
    if (!c.with_wall() && !selected(options.include, c.j)) continue;
    length.push_back(c.contact_length / diameter);
    area.push_back(c.overlap_area / (diameter * diameter));
  }
  s.length = summarize(length);
  s.area = summarize(area);
  s.length_histogram = histogram_from_zero(length, options.bins);
  s.area_histogram = histogram_from_zero(area, options.bins);
  return s;
}

std::vector<int> contacts_per_particle(int particle_count, Span<ContactSample> contacts,
                                       bool count_wall_contacts) {
  std::vector<int> z(std::max(0, particle_count), 0);
  auto add = [&](int p) {
    if (p < 0 || p >= particle_count)
      throw std::invalid_argument("contacts_per_particle: a contact names particle " + std::to_string(p) +
                                  "; expected an index below the " + std::to_string(particle_count) +
                                  " particles");
    ++z[p];
  };
  for (const ContactSample& c : contacts) {
    if (c.with_wall()) {
      if (count_wall_contacts) add(c.i);
    } else {
      add(c.i);
      add(c.j);
    }
  }
  return z;
}

CoordinationStatistics coordination_statistics(Span<int> labels, Span<ContactSample> contacts,
                                               bool count_wall_contacts) {
  const int n = static_cast<int>(labels.size());
  const std::vector<int> z = contacts_per_particle(n, contacts, count_wall_contacts);
  CoordinationStatistics out;
  auto fill = [&](Coordination& c, auto in_region) {
    long long sum = 0, zero = 0;
    for (int p = 0; p < n; ++p) {
      if (!in_region(labels[p])) continue;
      ++c.particles;
      sum += z[p];
      zero += z[p] == 0;
      if (static_cast<int>(c.distribution.size()) <= z[p]) c.distribution.resize(z[p] + 1, 0);
      ++c.distribution[z[p]];
    }
    if (c.particles > 0) {
      c.mean = static_cast<double>(sum) / c.particles;
      c.rattler_fraction = static_cast<double>(zero) / c.particles;
    }
  };
  fill(out.A, [](int l) { return l == 1; });
  fill(out.B, [](int l) { return l == 2; });
  fill(out.C, [](int l) { return l == 3; });
  fill(out.all, [](int l) { return l >= 1 && l <= 3; });
  return out;
}

}  // namespace polygran::analysis
