// The force law of one contact, one term per physical effect.
//
// Input: the exact geometry of the overlap (geometry/overlap.h) and the
// motion of the two bodies at the contact point. Output: the forces on
// body j (body i receives the opposite force at the same point).
//
// Sources: the paper (Matuttis & Schinner) for the cohesion and the force
// point; H.-G. Matuttis, Granular Matter 1 (1998) 83, and Matuttis & Chen,
// "Understanding the Discrete Element Method" (Wiley 2014), for the elastic
// force proportional to the overlap area, its characteristic length and the
// damping of the rate of change of that area; Cundall & Strack,
// Geotechnique 29 (1979) 47, for the incremental tangential spring.
#pragma once

#include <cmath>

#include "geometry/vec2.h"

namespace polygran {

enum class ForcePoint {
  crossing_midpoint,  // the midpoint of S1 S2 (the paper's choice)
  overlap_centroid,   // the centroid of the overlap polygon (paper: no significant difference)
};

struct ContactLaw {
  double youngs_modulus = 1e7;  // Y, N/m (2D)
  // gamma_n, dimensionless: F_damp = gamma_n sqrt(Y m_red) dA/dt / l_c.
  double normal_damping = 1.0;
  double k_coh = 0.0;           // N/m: F_coh = k_coh * l
  double mu = 0.6;              // Coulomb coefficient, static = dynamic (paper)
  // Tangential stiffness as a fraction of the normal contact stiffness Y l / l_c.
  double tangential_stiffness_ratio = 0.5;
  // gamma_t, dimensionless: F_t,damp = -gamma_t sqrt(m_red k_t) v_t.
  double tangential_damping = 1.0;
  ForcePoint force_point = ForcePoint::crossing_midpoint;
  // The normal damping read as acting along the contact line: besides its
  // resultant at the force point, the couple that opposes the relative
  // rotation (normal_damping_couple). Off by default: the paper's damping is
  // the resultant (docs/ARCHITECTURE.md, "The work of the contact forces").
  bool damping_couple = false;
};

// The characteristic length of Matuttis' polygon codes, 4 r_i r_j / (r_i + r_j),
// with r_i, r_j the distances from each centre of mass to the force point. For
// two equal particles touching it is about one diameter. A fixed polygon enters
// as the mirror image of the particle (r_j = r_i, so l_c = 2 r_i): its stiffness
// then does not depend on how long the wall is.
inline double characteristic_length(double r_i, double r_j) {
  return 4.0 * r_i * r_j / (r_i + r_j);
}

// Elastic repulsion, proportional to Young's modulus and the overlap area.
inline double elastic_normal_force(double youngs_modulus, double overlap_area, double l_c) {
  return youngs_modulus * overlap_area / l_c;
}

// Normal damping from the rate of change of the overlap area dA/dt (m^2/s);
// positive (repulsive) while the overlap grows. m_red is the reduced mass (kg).
inline double normal_damping_force(double gamma_n, double youngs_modulus, double m_red,
                                   double area_rate, double l_c) {
  return gamma_n * std::sqrt(youngs_modulus * m_red) * area_rate / l_c;
}

// The normal damping spread along the contact line. The damping above is
// gamma_n sqrt(Y m_red) / l_c times the rate dA/dt = l v_n(m), i.e. the
// resultant of a damping c v_n(s) per unit length of the line, c = gamma_n
// sqrt(Y m_red) / l_c, at the point s of the line (s from -l/2 to l/2 about
// its midpoint m). The relative normal velocity varies along the line as
// v_n(s) = v_n(m) - (omega_j - omega_i) s, so the spread damping also exerts,
// about m, the couple
//   M_j = -c (omega_j - omega_i) l^3 / 12
// on j (on i: -M_j). It opposes the relative rotation (its power
// -c l^3 (omega_j - omega_i)^2 / 12 is never positive), and it is what damps a
// polygon rocking on one of its faces: there the area hardly changes as the
// polygon turns, so the resultant alone leaves the rocking undamped and the
// polygon rocks on for ever (the paper: "the normal dissipation dampens away
// rotations anyway, depending on the number of corners used"; the couple
// grows as l^3, the length of the faces). A pressure that never pulls, of
// resultant N (the repulsive normal force, >= 0), can exert at most N l / 2
// about the midpoint: the couple is bounded by that, as the damping's
// resultant is by the elastic force. Units: N m.
inline double normal_damping_couple(double gamma_n, double youngs_modulus, double m_red,
                                    double contact_length, double l_c, double relative_angular_velocity,
                                    double normal_force) {
  const double c = gamma_n * std::sqrt(youngs_modulus * m_red) / l_c;
  const double l = contact_length;
  const double couple = -c * l * l * l / 12.0 * relative_angular_velocity;
  const double bound = 0.5 * normal_force * l;
  return std::fmax(-bound, std::fmin(bound, couple));
}

// The paper's Eq. (0.1): attraction proportional to the contact length.
inline double cohesive_force(double k_coh, double contact_length) {
  return k_coh * contact_length;
}

// Cundall-Strack friction. The tangential spring (N) is loaded incrementally
// by the relative tangential displacement v_t dt, with stiffness k_t (N/m),
// plus a viscous part -gamma_t sqrt(m_red k_t) v_t that is not stored. The sum
// is capped at Coulomb's limit mu N (N the repulsive part of the normal
// force: a cohesive contact at zero net load is still pressed by Y A / l_c);
// at the limit the contact slides and the spring is reset to the sliding
// force. dt is the time since the spring was last loaded (0 for a
// re-evaluation of an unchanged configuration).
struct TangentialForce {
  double force;   // N along perp(normal), as applied
  double spring;  // N, carried to the next step
  bool sliding;
};

inline TangentialForce tangential_force(double spring, double k_t, double gamma_t, double m_red, double v_t,
                                        double dt, double coulomb_limit) {
  const double loaded = spring - k_t * v_t * dt;
  const double viscous = -gamma_t * std::sqrt(m_red * k_t) * v_t;
  const double total = loaded + viscous;
  if (std::abs(total) > coulomb_limit) {
    const double sliding = std::copysign(coulomb_limit, total);
    return {sliding, sliding, true};
  }
  return {total, loaded, false};
}

// The tangential stiffness: a fraction of the normal contact stiffness Y l / l_c.
inline double tangential_stiffness(double ratio, double youngs_modulus, double contact_length, double l_c) {
  return ratio * youngs_modulus * contact_length / l_c;
}

// Motion of a body as the law sees it: velocity, angular velocity, centre of
// mass, reduced-mass inputs.
struct BodyMotion {
  Vec2 centre = Vec2::Zero();
  Vec2 velocity = Vec2::Zero();
  double angular_velocity = 0.0;
  double mass = 0.0;  // kg; 0 marks a fixed body (infinite mass)
};

struct ContactForces {
  double normal_force;      // repulsive part (elastic + damping), >= 0, N
  double cohesive_force;    // N, attractive
  double tangential_force;  // N along perp(normal), spring + viscous, as applied
  double spring;            // N, the tangential spring carried to the next step
  bool sliding;
  Vec2 force_on_j;          // total, N
  double couple_on_j;       // N m, the damping couple on j (on i: the opposite)
  Vec2 point;               // where it acts
};

struct Overlap;

// The forces of one contact. `spring` is the tangential force the pair carried
// at the end of the previous evaluation (0 for a new contact); dt is the time
// since then (s): the time step after a drift, 0 when an unchanged
// configuration is evaluated again (a wall switched off, the law changed).
ContactForces contact_forces(const Overlap& g, const BodyMotion& i, const BodyMotion& j,
                             double spring, double dt, const ContactLaw& law);

}  // namespace polygran
