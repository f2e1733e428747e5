// The data model: particles and fixed polygons (walls, floor, stopper).
//
// Hot data, read and written every step, is kept as plain contiguous arrays
// indexed by the particle index (structure of arrays). Bookkeeping that the
// step never touches (ids, filling layers) lives apart in ParticleInfo.
#pragma once

#include <string>
#include <vector>

#include "geometry/overlap.h"
#include "geometry/vec2.h"

namespace polygran {

struct Particles {
  // Kinematic state.
  std::vector<Vec2> position;             // centre of mass (m)
  std::vector<double> angle;              // body-to-world rotation (rad)
  std::vector<Vec2> velocity;             // m/s
  std::vector<double> angular_velocity;   // rad/s
  // The last force evaluation (the velocity-Verlet half kick needs it).
  std::vector<Vec2> force;                // N
  std::vector<double> torque;             // N m
  // Constants of each particle.
  std::vector<double> mass, inv_mass;     // kg
  std::vector<double> inertia, inv_inertia;  // kg m^2
  std::vector<double> radius;             // bounding circle about the centre of mass (m)
  std::vector<double> area;               // m^2
  // Shape: corners [corner_begin[p], corner_begin[p] + corner_count[p]) of the
  // flat arrays below; body frame (centre of mass at the origin).
  std::vector<int> corner_begin, corner_count;
  std::vector<Vec2> body_corners;
  std::vector<double> polar_angle;        // body-frame polar angles, see PolygonView
  std::vector<double> angle_step;         // per particle: 2 pi / n if regular, else 0 (rad)
  std::vector<Vec2> world_corners;        // updated after every drift

  int size() const { return static_cast<int>(position.size()); }

  PolygonView view(int p) const {
    PolygonView v;
    v.corners = world_corners.data() + corner_begin[p];
    v.n = corner_count[p];
    v.centre = position[p];
    v.radius = radius[p];
    v.polar_angle = polar_angle.data() + corner_begin[p];
    v.rotation = angle[p];
    v.angle_step = angle_step[p];
    return v;
  }
};

// Cold per-particle bookkeeping, indexed like Particles.
struct ParticleInfo {
  std::vector<int> id;     // stable identifier
  std::vector<int> layer;  // filling layer (for the paper's shaded figures)
};

// A fixed convex polygon: wall, floor, or the stopper of an outlet. It takes
// part in contacts with the same law as a particle of infinite mass.
struct Wall {
  std::string name;
  std::vector<Vec2> corners;       // world frame, counter-clockwise
  std::vector<double> polar_angle;
  double angle_step = 0.0;         // 2 pi / n if the corners are regular, else 0 (rad)
  Vec2 centre = Vec2::Zero();      // centroid
  double radius = 0.0;             // bounding circle about the centroid
  Vec2 box_min = Vec2::Zero(), box_max = Vec2::Zero();  // bounding box
  bool active = true;              // a removed stopper is inactive

  PolygonView view() const {
    PolygonView v;
    v.corners = corners.data();
    v.n = static_cast<int>(corners.size());
    v.centre = centre;
    v.radius = radius;
    v.polar_angle = polar_angle.data();
    v.rotation = 0.0;
    v.angle_step = angle_step;
    return v;
  }
};

// Fills Particles::angle_step and Wall::angle_step from the polar-angle
// tables (after the tables were read, e.g. from a checkpoint).
void derive_angle_steps(Particles& particles, std::vector<Wall>& walls);

}  // namespace polygran
