#include "forces/contact_force.h"

#include <algorithm>

#include "geometry/overlap.h"

namespace polygran {

namespace {

Vec2 point_velocity(const BodyMotion& b, const Vec2& x) {
  return b.velocity + cross(b.angular_velocity, Vec2(x - b.centre));
}

double reduced_mass(double m_i, double m_j) {
  if (m_j == 0.0) return m_i;  // fixed body
  if (m_i == 0.0) return m_j;
  return m_i * m_j / (m_i + m_j);
}

}  // namespace

ContactForces contact_forces(const Overlap& g, const BodyMotion& i, const BodyMotion& j,
                             double spring, double dt, const ContactLaw& law) {
  ContactForces f;
  f.point = law.force_point == ForcePoint::crossing_midpoint ? g.contact_point : g.overlap_centroid;
  const Vec2& n = g.normal;
  const Vec2 t = perp(n);

  const double r_i = (f.point - i.centre).norm();
  const double r_j = j.mass == 0.0 ? r_i : (f.point - j.centre).norm();
  const double l_c = characteristic_length(r_i, r_j);
  const double m_red = reduced_mass(i.mass, j.mass);

  // Velocity of j relative to i at the force point.
  const Vec2 v_rel = point_velocity(j, f.point) - point_velocity(i, f.point);
  const double approach_speed = -v_rel.dot(n);
  // Moving the outlines together by dx along the normal grows the overlap by
  // l dx to first order, so dA/dt = l * approach speed.
  const double area_rate = g.contact_length * approach_speed;

  const double elastic = elastic_normal_force(law.youngs_modulus, g.overlap_area, l_c);
  const double damping =
      normal_damping_force(law.normal_damping, law.youngs_modulus, m_red, area_rate, l_c);
  // Damping may cancel the elastic repulsion while the pair separates but may
  // never pull on its own: the net attraction of a contact is the cohesion's.
  f.normal_force = std::max(elastic + damping, 0.0);
  f.cohesive_force = cohesive_force(law.k_coh, g.contact_length);

  const double k_t = tangential_stiffness(law.tangential_stiffness_ratio, law.youngs_modulus, g.contact_length, l_c);
  const TangentialForce tangential =
      tangential_force(spring, k_t, law.tangential_damping, m_red, v_rel.dot(t), dt, law.mu * f.normal_force);
  f.tangential_force = tangential.force;
  f.spring = tangential.spring;
  f.sliding = tangential.sliding;
  f.force_on_j = (f.normal_force - f.cohesive_force) * n + tangential.force * t;
  f.couple_on_j = law.damping_couple
                      ? normal_damping_couple(law.normal_damping, law.youngs_modulus, m_red, g.contact_length,
                                              l_c, j.angular_velocity - i.angular_velocity, f.normal_force)
                      : 0.0;
  return f;
}

}  // namespace polygran
