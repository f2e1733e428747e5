#include "core/world.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "geometry/overlap.h"
#include "geometry/polygon.h"
#include "integration/velocity_verlet.h"

namespace polygran {

void derive_angle_steps(Particles& particles, std::vector<Wall>& walls) {
  particles.angle_step.resize(particles.size());
  for (int k = 0; k < particles.size(); ++k)
    particles.angle_step[k] = uniform_angle_step(particles.polar_angle.data() + particles.corner_begin[k],
                                                 particles.corner_count[k]);
  for (Wall& w : walls)
    w.angle_step = uniform_angle_step(w.polar_angle.data(), static_cast<int>(w.corners.size()));
}

World::World(const WorldSettings& settings) : settings_(settings) {}

int World::add_particle(const std::vector<Vec2>& corners, double density, const Vec2& velocity,
                        double angular_velocity, int layer) {
  const int index = particles_.size();
  if (index >= settings_.max_particles)
    throw std::length_error("particle " + std::to_string(index + 1) + ": more than max_particles = " +
                                std::to_string(settings_.max_particles) +
                                " (run.max_particles); expected a smaller scene or a larger limit");
  if (static_cast<int>(corners.size()) > kMaxCorners)
    throw std::invalid_argument("particle " + std::to_string(index) + ": " +
                                std::to_string(corners.size()) + " corners, at most " +
                                std::to_string(kMaxCorners) + " are supported");
  check_convex_ccw(corners, "particle " + std::to_string(index));
  if (!(density > 0.0))
    throw std::invalid_argument("particle " + std::to_string(index) + ": density " + std::to_string(density) +
                                " kg/m^2; expected a positive density");
  const MassProperties m = mass_properties(corners, density);
  Particles& p = particles_;
  p.position.push_back(m.centroid);
  p.angle.push_back(0.0);
  p.velocity.push_back(velocity);
  p.angular_velocity.push_back(angular_velocity);
  p.force.push_back(Vec2::Zero());
  p.torque.push_back(0.0);
  p.mass.push_back(m.mass);
  p.inv_mass.push_back(1.0 / m.mass);
  p.inertia.push_back(m.inertia);
  p.inv_inertia.push_back(1.0 / m.inertia);
  p.area.push_back(m.area);
  p.corner_begin.push_back(static_cast<int>(p.body_corners.size()));
  p.corner_count.push_back(static_cast<int>(corners.size()));
  double radius = 0.0;
  for (const Vec2& c : corners) {
    p.body_corners.push_back(c - m.centroid);
    p.world_corners.push_back(c);
    radius = std::max(radius, (c - m.centroid).norm());
  }
  p.radius.push_back(radius);
  p.polar_angle.resize(p.body_corners.size());
  polar_angles(p.body_corners.data() + p.corner_begin.back(), p.corner_count.back(),
               Vec2::Zero(), p.polar_angle.data() + p.corner_begin.back());
  p.angle_step.push_back(uniform_angle_step(p.polar_angle.data() + p.corner_begin.back(),
                                            p.corner_count.back()));
  info_.id.push_back(index);
  info_.layer.push_back(layer);
  neighbours_.invalidate();
  forces_valid_ = false;
  return index;
}

int World::add_wall(const std::string& name, const std::vector<Vec2>& corners) {
  if (static_cast<int>(corners.size()) > kMaxCorners)
    throw std::invalid_argument("wall '" + name + "': " + std::to_string(corners.size()) +
                                " corners; expected at most " + std::to_string(kMaxCorners));
  check_convex_ccw(corners, "wall '" + name + "'");
  Wall w;
  w.name = name;
  w.corners = corners;
  w.centre = mass_properties(corners, 1.0).centroid;
  w.box_min = w.box_max = corners[0];
  for (const Vec2& c : corners) {
    w.radius = std::max(w.radius, (c - w.centre).norm());
    w.box_min = w.box_min.cwiseMin(c);
    w.box_max = w.box_max.cwiseMax(c);
  }
  w.polar_angle.resize(corners.size());
  polar_angles(corners.data(), static_cast<int>(corners.size()), w.centre, w.polar_angle.data());
  w.angle_step = uniform_angle_step(w.polar_angle.data(), static_cast<int>(corners.size()));
  walls_.push_back(std::move(w));
  neighbours_.invalidate();  // the next build finds which particles are near it
  forces_valid_ = false;
  return static_cast<int>(walls_.size()) - 1;
}

void World::restore(Particles particles, ParticleInfo info, std::vector<Wall> walls,
                    ContactList contacts, ContactList wall_contacts, double time,
                    std::int64_t step) {
  particles_ = std::move(particles);
  info_ = std::move(info);
  walls_ = std::move(walls);
  contacts_ = std::move(contacts);
  wall_contacts_ = std::move(wall_contacts);
  time_ = time;
  step_ = step;
  derive_angle_steps(particles_, walls_);
  particles_.world_corners.resize(particles_.body_corners.size());
  place_corners(particles_, 0, particles_.size());
  neighbours_.invalidate();
  forces_valid_ = true;
}

void World::set_wall_active(int w, bool active) {
  walls_.at(w).active = active;
  forces_valid_ = false;
}

// The work of a step is cut into thread_count() shares, and the result
// depends on the shares only, never on who does them. OpenMP may give a
// parallel region fewer threads than num_threads asks for (OMP_DYNAMIC,
// OMP_THREAD_LIMIT, a step inside another parallel region), so in each region
// thread t takes the shares t, t + team size, ...: every share is done, by
// whatever team there is.
int World::thread_count() const {
  const int requested = settings_.threads > 0 ? settings_.threads : omp_get_max_threads();
  // Below a few hundred particles a step is shorter than the cost of waking
  // and joining threads; the result does not depend on the count anyway.
  const int by_size = particles_.size() / std::max(1, settings_.min_particles_per_thread);
  return std::max(1, std::min(requested, by_size));
}

namespace {

// Runs `region` as the parallel region of a step, on nt threads. One thread
// outside any parallel region runs it directly: libgomp ends every barrier of
// a team with a futex system call, even in a team of one (7 a step, 10-15% of
// a 126-grain crater's time), and outside a region the barriers and singles
// inside `region` (and in the broad phase it calls) bind to no team and cost
// nothing. Inside another region a team of its own keeps them bound to it.
template <class Region>
void run_region(int nt, Region&& region) {
  if (nt == 1 && !omp_in_parallel()) {
    region();
    return;
  }
#pragma omp parallel num_threads(nt)
  region();
}

std::string describe_particle(const Particles& p, int k) {
  std::ostringstream os;
  os << "particle " << k << " at (" << p.position[k].x() << ", " << p.position[k].y()
     << ") m, radius " << p.radius[k] << " m";
  return os.str();
}

// The likely cause of an impossible contact or motion. Before any step the
// bodies overlap as they were placed. Later, a time step too large for the
// contact stiffness is the usual cause: the stiffest contact (l = l_c, the
// force law's stiffness Y) of two bodies of mass m oscillates at
// omega = sqrt(2 Y / m); velocity Verlet follows it to a few per cent for
// omega dt <= 0.3, dt <= 0.2 sqrt(m / Y) (the paper's dt has omega dt = 0.15),
// and is unstable beyond omega dt = 2. A cohesion k_coh above Y pulls harder
// than the overlap pushes back, which no time step mends.
std::string likely_cause(const WorldSettings& s, double mass, bool before_any_step) {
  if (before_any_step) return "the bodies overlap as they were placed (the initial configuration)";
  const double Y = s.law.youngs_modulus;
  const double suggested = 0.2 * std::sqrt(mass / Y);
  std::ostringstream os;
  if (s.law.k_coh >= Y)
    os << "the cohesion k_coh = " << s.law.k_coh << " N/m is not below Y = " << Y
       << " N/m: the attraction outgrows the repulsion of the overlap (the paper's k_coh is at most 3.5e5 N/m, "
       << "with Y = 1e7 N/m)";
  else if (s.dt > suggested)
    os << "the time step dt = " << s.dt << " s is likely too large for Y = " << Y << " N/m and mass " << mass
       << " kg (suggested dt <= " << suggested << " s)";
  else
    os << "the time step dt = " << s.dt << " s is within the suggested dt <= " << suggested << " s for Y = " << Y
       << " N/m and mass " << mass << " kg: look for bodies given too high a speed or pushed into each other";
  return os.str();
}

// Whether the square of half-side r about x meets the wall's bounding box
// (the cheap test before the exact overlap).
bool reaches_box(const Vec2& x, double r, const Wall& wall) {
  return !(x.x() + r < wall.box_min.x() || x.x() - r > wall.box_max.x() ||
           x.y() + r < wall.box_min.y() || x.y() - r > wall.box_max.y());
}

}  // namespace

void World::find_near_walls(int begin, int end) {
  const Particles& p = particles_;
  const double skin = neighbours_.skin();
  for (int i = begin; i < end; ++i) {
    std::uint64_t* near_walls = near_walls_.data() + std::size_t(i) * wall_words_;
    const Vec2& x = p.position[i];
    const double r = p.radius[i] + skin;
    for (int w = 0; w < static_cast<int>(walls_.size()); ++w) {
      if (reaches_box(x, r, walls_[w])) near_walls[w / 64] |= std::uint64_t{1} << (w % 64);
    }
  }
}

void World::evaluate_pairs(int begin, int end, double elapsed, ThreadScratch& scratch) {
  const Particles& p = particles_;
  const ContactLaw& law = settings_.law;
  const double now = time_ + elapsed;  // the time of these positions: a new contact's start
  auto motion = [&](int k) {
    BodyMotion b;
    b.centre = p.position[k];
    b.velocity = p.velocity[k];
    b.angular_velocity = p.angular_velocity[k];
    b.mass = p.mass[k];
    return b;
  };
  auto record = [&](Part part, int i, int j, const Overlap& g, const ContactForces& f,
                    const Contact* old) {
    Contact& c = scratch.list[part].emplace_back();
    c.i = i;
    c.j = j;
    c.contact_point = f.point;
    c.force_on_j = f.force_on_j;
    c.couple_on_j = f.couple_on_j;
    c.spring = f.spring;
    c.start_time = old ? old->start_time : now;
    if (!record_details_) return;
    ContactDetail& d = scratch.details[part].emplace_back();
    d.overlap_area = g.overlap_area;
    d.contact_length = g.contact_length;
    d.normal = g.normal;
    d.s1 = g.s1;
    d.s2 = g.s2;
    d.normal_force = f.normal_force;
    d.cohesive_force = f.cohesive_force;
    d.tangential_force = f.tangential_force;
    d.sliding = f.sliding;
  };
  auto too_deep = [&](const Overlap& g, double smaller_area) {
    return g.overlap_area > settings_.limits.max_overlap_fraction * smaller_area;
  };
  std::vector<Contact>& pairs = scratch.list[kPairs];
  std::vector<Contact>& on_walls = scratch.list[kWalls];
  // Particle i's contacts in this thread's lists: [before, size) of each.
  auto index = [&](ContactList& list, int i, std::size_t before, std::size_t size) {
    list.count[i] = static_cast<int>(size - before);
    list.first[i] = size > before ? static_cast<int>(before) : 0;  // 0 where count is 0
  };
  for (int i = begin; i < end && scratch.error.empty(); ++i) {
    const std::size_t pairs_before = pairs.size(), walls_before = on_walls.size();
    const PolygonView vi = p.view(i);
    const BodyMotion mi = motion(i);
    neighbours_.for_each_neighbour(i, p.position, p.radius, [&](int j) {
      const Overlap g = overlap(vi, p.view(j));
      if (g.status == OverlapStatus::separate) return;
      if (g.status == OverlapStatus::contained) {
        if (scratch.error.empty())
          scratch.error = "step " + std::to_string(step_) + ": " + describe_particle(p, i) +
                          " and " + describe_particle(p, j) +
                          ": one lies entirely inside the other; expected crossing outlines (" +
                          likely_cause(settings_, std::min(p.mass[i], p.mass[j]), initial_evaluation_) + ")";
        return;
      }
      if (too_deep(g, std::min(p.area[i], p.area[j])) && scratch.error.empty())
        scratch.error = "step " + std::to_string(step_) + ": the overlap of " +
                        describe_particle(p, i) + " and " + describe_particle(p, j) + " is " +
                        std::to_string(g.overlap_area / std::min(p.area[i], p.area[j])) +
                        " of the smaller particle's area, above the limit " +
                        std::to_string(settings_.limits.max_overlap_fraction) + "; " +
                        likely_cause(settings_, std::min(p.mass[i], p.mass[j]), initial_evaluation_);
      const Contact* old = previous_contacts_.find(i, j);
      const ContactForces f =
          contact_forces(g, mi, motion(j), old ? old->spring : 0.0, elapsed, law);
      record(kPairs, i, j, g, f, old);
      scratch.pair_j.push_back(j);
    });
    const std::uint64_t* near_walls = near_walls_.data() + std::size_t(i) * wall_words_;
    for (int word = 0; word < wall_words_; ++word) {
      for (std::uint64_t bits = near_walls[word]; bits != 0; bits &= bits - 1) {
        const int w = 64 * word + __builtin_ctzll(bits);
        const Wall& wall = walls_[w];
        if (!wall.active) continue;
        if (!reaches_box(p.position[i], p.radius[i], wall)) continue;
        const Overlap g = overlap(vi, wall.view());
        if (g.status == OverlapStatus::separate) continue;
        if (g.status == OverlapStatus::contained) {
          if (scratch.error.empty())
            scratch.error = "step " + std::to_string(step_) + ": " + describe_particle(p, i) +
                            " lies entirely inside wall '" + wall.name + "'; expected crossing outlines (" +
                            likely_cause(settings_, p.mass[i], initial_evaluation_) + ")";
          continue;
        }
        if (too_deep(g, p.area[i]) && scratch.error.empty())
          scratch.error = "step " + std::to_string(step_) + ": the overlap of " +
                          describe_particle(p, i) + " with wall '" + wall.name + "' is " +
                          std::to_string(g.overlap_area / p.area[i]) +
                          " of the particle's area, above the limit " +
                          std::to_string(settings_.limits.max_overlap_fraction) + "; " +
                          likely_cause(settings_, p.mass[i], initial_evaluation_);
        BodyMotion fixed;
        fixed.centre = wall.centre;
        const Contact* old = previous_wall_contacts_.find(i, w);
        const ContactForces f = contact_forces(g, mi, fixed, old ? old->spring : 0.0, elapsed, law);
        record(kWalls, i, w, g, f, old);
      }
    }
    index(contacts_, i, pairs_before, pairs.size());
    index(wall_contacts_, i, walls_before, on_walls.size());
  }
}

// The per-thread contact lists joined into one list sorted by i, in two
// halves; evaluate_pairs has already indexed each particle's contacts within
// its thread's list. gather_begin (one thread) places each thread's share and
// sizes the list: on one thread by taking the thread's list (a swap, nothing
// copied); on several, the joined list's buffer is the one of two steps ago,
// about as long, so resizing constructs few records (few details too, unless
// the steps before recorded none). gather_share (every
// thread, for its own particles) copies its contacts to their place and
// shifts their index by the share's offset, so each thread's contacts stay in
// the cache of the core that found them and will read them as history next
// step.
void World::gather_begin(ContactList& list, Part part) {
  std::size_t total = 0;
  for (ThreadScratch& s : scratch_) {
    s.offset[part] = total;
    total += s.list[part].size();
  }
  const bool pairs = part == kPairs;
  if (scratch_.size() == 1) {
    list.items.swap(scratch_[0].list[part]);
    list.details.swap(scratch_[0].details[part]);
    if (pairs) pair_j_.swap(scratch_[0].pair_j);
  } else {
    list.items.resize(total);
    list.details.resize(record_details_ ? total : 0);
    if (pairs) pair_j_.resize(total);
  }
}

void World::gather_share(ContactList& list, Part part, int t, int begin, int end) {
  const ThreadScratch& s = scratch_[t];
  const std::size_t offset = s.offset[part];
  if (scratch_.size() > 1) {
    std::copy(s.list[part].begin(), s.list[part].end(), list.items.begin() + offset);
    if (!s.details[part].empty())
      std::copy(s.details[part].begin(), s.details[part].end(), list.details.begin() + offset);
    if (part == kPairs) std::copy(s.pair_j.begin(), s.pair_j.end(), pair_j_.begin() + offset);
  }
  if (offset > 0)
    for (int k = begin; k < end; ++k)
      if (list.count[k] > 0) list.first[k] += static_cast<int>(offset);
}

void World::accumulate(int begin, int end) {
  Particles& p = particles_;
  for (int k = begin; k < end; ++k) {
    Vec2 f = p.mass[k] * settings_.gravity;
    double tau = 0.0;
    const Vec2& x = p.position[k];
    // Fixed order: own contacts (k as i), wall contacts, contacts with k as j.
    for (int c = contacts_.first[k]; c < contacts_.first[k] + contacts_.count[k]; ++c) {
      const Contact& ct = contacts_.items[c];
      f -= ct.force_on_j;
      tau -= cross(Vec2(ct.contact_point - x), ct.force_on_j) + ct.couple_on_j;
    }
    for (int c = wall_contacts_.first[k]; c < wall_contacts_.first[k] + wall_contacts_.count[k]; ++c) {
      const Contact& ct = wall_contacts_.items[c];
      f -= ct.force_on_j;
      tau -= cross(Vec2(ct.contact_point - x), ct.force_on_j) + ct.couple_on_j;
    }
    for (int m = incoming_first_[k]; m < incoming_first_[k + 1]; ++m) {
      const Contact& ct = contacts_.items[incoming_[m]];
      f += ct.force_on_j;
      tau += cross(Vec2(ct.contact_point - x), ct.force_on_j) + ct.couple_on_j;
    }
    p.force[k] = f;
    p.torque[k] = tau;
  }
}

// The particles' shares of the pair evaluation: contiguous ranges of equal
// work rather than equal length, the work of particle i taken as 1 plus its
// contacts (as i, with particles and walls) of the last step. A pile that is
// filled or drains has its contacts at the bottom, i.e. in the low indices
// of its filling order: equal lengths left one thread waiting for the other
// (11% of a run's time at the barrier while the layers landed). Any split
// gives the same contacts in the same order.
void World::balance_shares(int nt) {
  const int n = particles_.size();
  pair_share_.assign(nt + 1, n);
  pair_share_[0] = 0;
  const ContactList& a = previous_contacts_;
  const ContactList& b = previous_wall_contacts_;
  if (nt == 1 || static_cast<int>(a.count.size()) != n || static_cast<int>(b.count.size()) != n) {
    for (int t = 1; t < nt; ++t) thread_share(n, t, nt, pair_share_[t], pair_share_[t + 1]);
    return;
  }
  const std::int64_t total = n + static_cast<std::int64_t>(a.items.size() + b.items.size());
  std::int64_t done = 0;
  int t = 1;
  for (int k = 0; k < n && t < nt; ++k) {
    done += 1 + a.count[k] + b.count[k];
    while (t < nt && done * nt >= total * t) pair_share_[t++] = k + 1;
  }
}

// Contacts where each particle is the j side, in contact order (counting
// sort), from the j of each contact in a compact copy (the records are 64
// bytes).
void World::index_incoming() {
  const int n = particles_.size();
  incoming_first_.assign(n + 1, 0);
  for (const int j : pair_j_) ++incoming_first_[j + 1];
  for (int k = 0; k < n; ++k) incoming_first_[k + 1] += incoming_first_[k];
  incoming_.resize(pair_j_.size());
  std::vector<int>& cursor = scratch_[0].cursor;
  cursor.assign(incoming_first_.begin(), incoming_first_.end() - 1);
  for (int c = 0; c < static_cast<int>(pair_j_.size()); ++c) incoming_[cursor[pair_j_[c]]++] = c;
}

void World::evaluate_forces(double elapsed) {
  const int n = particles_.size();
  const int nt = thread_count();
  if (static_cast<int>(scratch_.size()) != nt) scratch_.resize(nt);
  // The first evaluation of a new world: its bodies have not moved yet.
  initial_evaluation_ = step_ == 0 && !forces_valid_;
  std::swap(previous_contacts_, contacts_);
  std::swap(previous_wall_contacts_, wall_contacts_);
  const bool rebuild = neighbours_.stale(particles_.position);
  if (rebuild) {
    neighbours_.prepare(particles_.position, particles_.radius, settings_.neighbour_skin);
    wall_words_ = (static_cast<int>(walls_.size()) + 63) / 64;
    near_walls_.assign(std::size_t(n) * wall_words_, 0);
  }
  for (ContactList* list : {&contacts_, &wall_contacts_}) {
    list->first.resize(n);
    list->count.resize(n);
  }

  balance_shares(nt);

  bool failed = false;
  run_region(nt, [&] {
    if (rebuild) neighbours_.build(particles_.position, particles_.radius);
    for (int t = omp_get_thread_num(); t < nt; t += omp_get_num_threads()) {
      const int begin = pair_share_[t], end = pair_share_[t + 1];
      if (rebuild) find_near_walls(begin, end);  // the particles this share evaluates below
      ThreadScratch& s = scratch_[t];
      for (const Part part : {kPairs, kWalls}) {
        s.list[part].clear();
        s.details[part].clear();
      }
      s.pair_j.clear();
      s.error.clear();
      evaluate_pairs(begin, end, elapsed, s);
    }
#pragma omp barrier
#pragma omp single
    {
      for (const ThreadScratch& x : scratch_) failed = failed || !x.error.empty();
      if (!failed) {
        gather_begin(contacts_, kPairs);
        gather_begin(wall_contacts_, kWalls);
      }
    }
    // (`failed` is the same for every thread: all or none meet the barriers.)
    if (!failed) {
      for (int t = omp_get_thread_num(); t < nt; t += omp_get_num_threads()) {
        gather_share(contacts_, kPairs, t, pair_share_[t], pair_share_[t + 1]);
        gather_share(wall_contacts_, kWalls, t, pair_share_[t], pair_share_[t + 1]);
      }
#pragma omp barrier
#pragma omp single
      index_incoming();
      for (int t = omp_get_thread_num(); t < nt; t += omp_get_num_threads()) {
        int first, last;
        thread_share(n, t, nt, first, last);
        accumulate(first, last);
      }
    }
  });
  for (const ThreadScratch& s : scratch_)
    if (!s.error.empty()) throw SimulationError(s.error);
  forces_valid_ = true;
}

void World::check_motion(int begin, int end, std::string& error) const {
  const Particles& p = particles_;
  const double vmax = settings_.limits.max_speed;
  for (int k = begin; k < end; ++k) {
    const double speed = p.velocity[k].norm();
    const bool finite = std::isfinite(speed) && std::isfinite(p.position[k].x()) &&
                        std::isfinite(p.position[k].y()) && std::isfinite(p.angular_velocity[k]);
    if (finite && speed <= vmax) continue;
    std::ostringstream os;
    os << "step " << step_ << ": " << describe_particle(p, k) << " has ";
    if (finite) os << "speed " << speed << " m/s, above the limit " << vmax << " m/s";
    else os << "a non-finite position or velocity";
    os << "; " << likely_cause(settings_, p.mass[k], false);
    error = os.str();
    return;
  }
}

void World::step() {
  if (!forces_valid_) compute_forces();
  const int n = particles_.size();
  const int nt = thread_count();
  const double dt = settings_.dt;
  run_region(nt, [&] {
    for (int t = omp_get_thread_num(); t < nt; t += omp_get_num_threads()) {
      int begin, end;
      thread_share(n, t, nt, begin, end);
      kick(particles_, begin, end, 0.5 * dt);
      drift(particles_, begin, end, dt);
      place_corners(particles_, begin, end);
    }
  });
  evaluate_forces(dt);  // leaves every scratch error empty, or throws
  run_region(nt, [&] {
    for (int t = omp_get_thread_num(); t < nt; t += omp_get_num_threads()) {
      int begin, end;
      thread_share(n, t, nt, begin, end);
      kick(particles_, begin, end, 0.5 * dt);
      check_motion(begin, end, scratch_[t].error);
    }
  });
  time_ += dt;
  ++step_;
  for (const ThreadScratch& s : scratch_)
    if (!s.error.empty()) throw SimulationError(s.error);
}

double World::kinetic_energy() const {
  const Particles& p = particles_;
  double e = 0.0;
  for (int k = 0; k < p.size(); ++k)
    e += 0.5 * p.mass[k] * p.velocity[k].squaredNorm() +
         0.5 * p.inertia[k] * p.angular_velocity[k] * p.angular_velocity[k];
  return e;
}

}  // namespace polygran
