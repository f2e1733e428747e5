// A hash of the dynamic state, for determinism tests and resume checks: the
// same configuration and seed must give the same hash whatever the number
// of threads.
#pragma once

#include <cstdint>

namespace polygran {

class World;

// FNV-1a over the bytes of positions, angles, velocities, angular
// velocities, forces, and every contact's key and tangential spring.
std::uint64_t state_hash(const World& world);

}  // namespace polygran
