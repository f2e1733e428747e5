// Plain inputs of the draining-crater measurements (issue 4, "Measurements").
//
// Every measurement in sim/analysis works on plain arrays (spans of corners,
// positions, radii and contact records), never on a World, so that the same
// code measures a live simulation and a run read back from its files. The
// thin adapters at the end of this header build the spans from a World's
// arrays; they copy nothing but the contact records.
//
// Units: SI (m, s). Results that the paper states "in particle diameters"
// are lengths divided by the particle diameter d of the run (see
// mean_diameter()), areas divided by d^2.
#pragma once

#include <cmath>
#include <cstddef>
#include <limits>
#include <utility>
#include <vector>

#include "geometry/vec2.h"

namespace polygran {
struct Particles;
struct Wall;
struct ContactList;
}  // namespace polygran

namespace polygran::analysis {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A read-only view of contiguous elements (std::span is C++20).
template <class T>
class Span {
 public:
  Span() = default;
  Span(const T* data, std::size_t size) : data_(data), size_(size) {}
  template <class A>
  Span(const std::vector<T, A>& v) : data_(v.data()), size_(v.size()) {}  // NOLINT: implicit
  const T* data() const { return data_; }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  const T& operator[](std::size_t k) const { return data_[k]; }
  const T* begin() const { return data_; }
  const T* end() const { return data_ + size_; }

 private:
  const T* data_ = nullptr;
  std::size_t size_ = 0;
};

// The particles as the measurements see them: polygon p has the world-frame
// corners corners[corner_begin[p] .. corner_begin[p] + corner_count[p]),
// counter-clockwise (the layout of Particles::world_corners); position[p] is
// its centre of mass and radius[p] its circumradius about it. velocity is
// optional (empty, or one entry per particle) and only used to leave moving
// particles out of the regions (CraterAnalysisOptions::max_speed).
struct GrainsView {
  Span<Vec2> corners;
  Span<int> corner_begin;
  Span<int> corner_count;
  Span<Vec2> position;
  Span<double> radius;
  Span<Vec2> velocity;

  int size() const { return static_cast<int>(position.size()); }
  const Vec2* polygon(int p) const { return corners.data() + corner_begin[p]; }
  int polygon_size(int p) const { return corner_count[p]; }
};

// One contact as the measurements need it. i is a particle index (into the
// GrainsView arrays); j >= 0 is the other particle's index, j < 0 marks a
// contact with fixed polygon (wall, floor, stopper) number -1 - j: the
// encoding of the `j` array of the contacts frames (docs/output-format.md).
// A reader of files maps the ids of the frame to indices (in a run built by
// World::add_particle, id == index).
struct ContactSample {
  int i = 0;
  int j = 0;
  double contact_length = 0.0;  // m
  double overlap_area = 0.0;    // m^2

  bool with_wall() const { return j < 0; }
};

// A pair of particles (indices), stored with first < second.
using Pair = std::pair<int, int>;

// The geometry of the draining crater (paper Fig. 1), as the scene builds it.
//
//        x_left                                            x_right
//          |                                                  |
//          |   region A            (outlet)        region B   |
//  y_floor +=================+----------------+================+
//                            x_outlet_left    x_outlet_right
//                       region C: the heap below the outlet
//  y_collect  ---------------------------------------------   (collecting floor,
//             x_collect_left                 x_collect_right    from .. to)
//
// All coordinates in m: x_left / x_right are the inner faces of the side
// walls, y_floor the top face of the crater floor, y_collect the top face of
// the collecting floor (y_collect < y_floor). x_collect_left/right bound the
// part of the collecting floor that is profiled for heap C; leave them NaN to
// use [x_left, x_right].
struct CraterGeometry {
  double x_left = 0.0;
  double x_right = 0.0;
  double y_floor = 0.0;
  double x_outlet_left = 0.0;
  double x_outlet_right = 0.0;
  double y_collect = 0.0;
  double x_collect_left = std::numeric_limits<double>::quiet_NaN();
  double x_collect_right = std::numeric_limits<double>::quiet_NaN();

  double collect_left() const { return std::isnan(x_collect_left) ? x_left : x_collect_left; }
  double collect_right() const { return std::isnan(x_collect_right) ? x_right : x_collect_right; }
  // Throws std::invalid_argument unless x_left < x_outlet_left <=
  // x_outlet_right < x_right, y_collect < y_floor and the collecting range is
  // not empty.
  void validate() const;
};

// The particle diameter d of the paper's "particle diameters": the mean of
// 2 * circumradius over the particles (for the paper's regular 15- and
// 63-gons, 2r is the diameter quoted as 1 mm). 0 when there is no particle.
double mean_diameter(const GrainsView& grains);

// --- Adapters from the simulation's arrays -----------------------------------

// A view of a Particles' arrays (valid while `particles` is not resized).
GrainsView grains_view(const Particles& particles, bool with_velocity = true);

// The contacts of a World's last force evaluation: the particle-particle
// list (j = particle index) followed by the particle-wall list (j = wall
// index, encoded as -1 - wall), with their contact lengths and overlap areas.
// Those are the details the step recorded, or, for a state saved between
// frames (a checkpoint written while a run goes on usually has none), the
// geometry recomputed by overlap() from the same corners: the same function
// of the same numbers, so the same bits.
std::vector<ContactSample> contact_samples(const Particles& particles, const std::vector<Wall>& walls,
                                           const ContactList& particle_contacts,
                                           const ContactList& wall_contacts);

// The particle-particle pairs of a contact list (first < second), sorted and
// without repeats: the input of the persistence measurement.
std::vector<Pair> contact_pairs(const ContactList& particle_contacts);
// The same from contact samples; wall contacts are left out.
std::vector<Pair> contact_pairs(Span<ContactSample> contacts);

}  // namespace polygran::analysis
