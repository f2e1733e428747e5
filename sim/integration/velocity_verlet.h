// Time integration: velocity Verlet in kick-drift-kick form.
//
// One step of length dt is
//   kick  (dt/2):  v += F/m dt/2,   omega += tau/I dt/2
//   drift (dt):    x += v dt,       theta += omega dt
//   forces at the new positions (with the half-step velocities for the
//   velocity-dependent terms: damping and the tangential spring)
//   kick  (dt/2):  with the new forces.
// It is second order, time reversible and symplectic for conservative forces.
// The paper's elastic force has no potential, so only a collision that keeps
// the contact length constant (faces head on, the energy test in
// tests/sim/forces) keeps its energy to O(dt^2); an oblique one changes it by
// a few per cent whatever dt (docs/ARCHITECTURE.md). The velocity-dependent
// terms see the half-step velocities at the new positions, an error of order
// dt in those forces: with them the scheme is first order
// (tests/sim/integration measures both orders). Matuttis' codes
// use a Gear predictor-corrector; velocity Verlet needs only the last force as
// history, which keeps checkpoints small and resumes exact.
#pragma once

#include <cmath>

#include "core/particles.h"

namespace polygran {

inline void kick(Particles& p, int begin, int end, double h) {
  for (int k = begin; k < end; ++k) {
    p.velocity[k] += (h * p.inv_mass[k]) * p.force[k];
    p.angular_velocity[k] += h * p.inv_inertia[k] * p.torque[k];
  }
}

// Moves the particles and recomputes their world corners.
inline void drift(Particles& p, int begin, int end, double dt) {
  for (int k = begin; k < end; ++k) {
    p.position[k] += dt * p.velocity[k];
    p.angle[k] += dt * p.angular_velocity[k];
  }
}

inline void place_corners(Particles& p, int begin, int end) {
  for (int k = begin; k < end; ++k) {
    const double c = std::cos(p.angle[k]), s = std::sin(p.angle[k]);
    const int b = p.corner_begin[k], n = p.corner_count[k];
    for (int m = 0; m < n; ++m)
      p.world_corners[b + m] = p.position[k] + rotate(p.body_corners[b + m], c, s);
  }
}

}  // namespace polygran
