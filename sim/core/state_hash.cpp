#include "core/state_hash.h"

#include <vector>

#include "core/world.h"

namespace polygran {

namespace {

struct Fnv1a {
  std::uint64_t h = 1469598103934665603ull;
  void bytes(const void* data, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(data);
    for (std::size_t k = 0; k < n; ++k) {
      h ^= b[k];
      h *= 1099511628211ull;
    }
  }
  template <class T>
  void array(const std::vector<T>& v) { bytes(v.data(), v.size() * sizeof(T)); }
};

void hash_contacts(Fnv1a& f, const ContactList& list) {
  for (const Contact& c : list.items) {
    f.bytes(&c.i, sizeof c.i);
    f.bytes(&c.j, sizeof c.j);
    f.bytes(&c.spring, sizeof c.spring);
    f.bytes(&c.start_time, sizeof c.start_time);
  }
}

}  // namespace

std::uint64_t state_hash(const World& world) {
  Fnv1a f;
  const Particles& p = world.particles();
  f.array(p.position);
  f.array(p.angle);
  f.array(p.velocity);
  f.array(p.angular_velocity);
  f.array(p.force);
  f.array(p.torque);
  hash_contacts(f, world.contacts());
  hash_contacts(f, world.wall_contacts());
  return f.h;
}

}  // namespace polygran
