// The simulated system and the stages of one time step.
//
// A World owns the particles, the fixed polygons and the contacts, and
// advances them by World::step(): kick, drift, broad phase, contact geometry
// and forces (refusing overlaps too deep or contained), accumulation, kick,
// checks of the motion (docs/ARCHITECTURE.md).
#pragma once

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "contacts/contact.h"
#include "contacts/neighbour_list.h"
#include "core/particles.h"
#include "forces/contact_force.h"

namespace polygran {

// Bounds beyond which a run is stopped as blown up.
struct BlowUpLimits {
  double max_overlap_fraction = 0.05;  // overlap area / area of the smaller particle
  double max_speed = 100.0;            // m/s
};

struct WorldSettings {
  double dt = 2e-6;                    // s (paper)
  Vec2 gravity = Vec2(0.0, -9.81);     // m/s^2
  ContactLaw law;
  BlowUpLimits limits;
  int threads = 0;                     // OpenMP threads; 0: the OpenMP default
  int min_particles_per_thread = 256;  // fewer threads for small systems
  // The broad phase's skin, as a fraction of the largest bounding radius
  // (contacts/neighbour_list.h). It sets how often the neighbour list is
  // built, nothing else: the trajectories are the same for any skin.
  double neighbour_skin = 0.2;
  // A World refuses to hold more particles: a guard against a scene size
  // typed wrong (run.max_particles), which would otherwise allocate until the
  // memory runs out (about 1 kB per 15-gon).
  std::int64_t max_particles = 2'000'000;
};

// The clock of a World is a sum of steps of dt, which falls off the decimal
// grid by its rounding (0.8 s of 2e-6 s steps sums to 0.79999999999243).
// Events every `interval` (frames, the protocol's looks; interval >= dt)
// fall on the step nearest k * interval: after the one at time t, the next
// is due at this time, and due at a step whose time is within dt / 2 of it.
inline double next_grid_time(double t, double interval) {
  return (std::round(t / interval) + 1.0) * interval;
}
// Whether the step whose clock reads t (s) is the one nearest the time `at`,
// or a later one (dt: the time step).
inline bool reached(double t, double at, double dt) { return t >= at - 0.5 * dt; }

// Thrown when a run blows up or meets an impossible configuration; the
// message names the step, the particles and the likely cause.
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class World {
 public:
  explicit World(const WorldSettings& settings = WorldSettings());

  // Adds a particle whose corners are given in the world frame
  // (counter-clockwise, convex): its centre of mass becomes its position and
  // its angle is 0. density in kg/m^2. Returns the particle index.
  int add_particle(const std::vector<Vec2>& corners, double density, const Vec2& velocity,
                   double angular_velocity = 0.0, int layer = 0);

  // Adds a fixed convex polygon (world frame, counter-clockwise).
  int add_wall(const std::string& name, const std::vector<Vec2>& corners);
  void set_wall_active(int w, bool active);

  void step();

  // Whether the force evaluations record each contact's details (geometry,
  // force split) besides what the dynamics needs. On by default; a run turns
  // them on only for the steps it writes or analyses: recording every step
  // costs 7-15% of a step in memory traffic. The dynamics does not depend on
  // it.
  void record_contact_details(bool on) { record_details_ = on; }

  // Replaces the whole state, as a checkpoint restores it: particle arrays
  // (world_corners are recomputed), walls, the contacts of the last force
  // evaluation (which carry the tangential springs; their details if they
  // were recorded), and the clock. The forces
  // in `particles` must be those of that evaluation, so that the next step
  // continues exactly as the saved run would have.
  void restore(Particles particles, ParticleInfo info, std::vector<Wall> walls,
               ContactList contacts, ContactList wall_contacts, double time, std::int64_t step);

  // Recomputes the contacts and forces of the current positions (done
  // automatically before the first step, and before a step whose forces were
  // made invalid). No time passes: the tangential springs keep what the last
  // evaluation left them (each is the integral of v_t dt since its contact
  // began, so it must not depend on how often a state is evaluated), capped
  // by the Coulomb limit of the new normal force.
  void compute_forces() { evaluate_forces(0.0); }

  WorldSettings& settings() { return settings_; }
  const WorldSettings& settings() const { return settings_; }

  Particles& particles() { return particles_; }
  const Particles& particles() const { return particles_; }
  const ParticleInfo& info() const { return info_; }
  ParticleInfo& info() { return info_; }
  const std::vector<Wall>& walls() const { return walls_; }
  const ContactList& contacts() const { return contacts_; }
  const NeighbourList& neighbour_list() const { return neighbours_; }
  const ContactList& wall_contacts() const { return wall_contacts_; }
  ContactList& contacts() { return contacts_; }
  ContactList& wall_contacts() { return wall_contacts_; }

  double time() const { return time_; }
  std::int64_t step_count() const { return step_; }
  void set_clock(double time, std::int64_t step) { time_ = time; step_ = step; }
  // Forces are valid for the current positions and law (false after adding
  // bodies or switching a wall; set it false after changing the law).
  bool forces_valid() const { return forces_valid_; }
  void set_forces_valid(bool v) { forces_valid_ = v; }

  double kinetic_energy() const;

 private:
  // The two contact lists a step builds: particle pairs and particle-wall.
  enum Part { kPairs = 0, kWalls = 1 };
  // One per thread, each on its own cache lines: the threads append to their
  // vectors all through a step, and sharing a line would serialise them.
  struct alignas(64) ThreadScratch {
    std::vector<Contact> list[2];  // this thread's contacts, by Part
    std::vector<ContactDetail> details[2];  // their details, when recorded
    std::vector<int> pair_j;         // the j of each of list[kPairs]
    std::size_t offset[2] = {0, 0};  // where they start in the joined lists
    std::vector<int> cursor;
    std::string error;
  };

  // The contacts and forces of the current positions, `elapsed` (s) after the
  // evaluation whose contacts carry the springs: dt after a drift, 0 for a
  // configuration evaluated again.
  void evaluate_forces(double elapsed);
  int thread_count() const;
  void balance_shares(int nt);
  void find_near_walls(int begin, int end);
  void evaluate_pairs(int begin, int end, double elapsed, ThreadScratch& scratch);
  void gather_begin(ContactList& list, Part part);
  void gather_share(ContactList& list, Part part, int t, int begin, int end);
  void index_incoming();
  void accumulate(int begin, int end);
  void check_motion(int begin, int end, std::string& error) const;

  WorldSettings settings_;
  Particles particles_;
  ParticleInfo info_;
  std::vector<Wall> walls_;
  ContactList contacts_, wall_contacts_;
  ContactList previous_contacts_, previous_wall_contacts_;
  NeighbourList neighbours_;
  // The walls whose bounding box came within the neighbour skin of particle
  // i at the last build of the list, as bits: wall w is bit w % 64 of
  // near_walls_[i * wall_words_ + w / 64]. A step tests only those walls
  // (the same walls in the same order as testing every one: a particle
  // moves less than half the skin between builds, and walls do not move).
  std::vector<std::uint64_t> near_walls_;
  int wall_words_ = 0;
  std::vector<ThreadScratch> scratch_;
  std::vector<int> incoming_first_, incoming_;  // contacts where p is the j side
  std::vector<int> pair_j_;  // the j of each contact of contacts_, in order
  std::vector<int> pair_share_;  // thread t evaluates particles [pair_share_[t], pair_share_[t + 1])
  double time_ = 0.0;
  std::int64_t step_ = 0;
  bool forces_valid_ = false;
  bool record_details_ = true;
  bool initial_evaluation_ = false;  // compute_forces before any step (error messages only)
};

}  // namespace polygran
