#include "io/checkpoint.h"

#include <zlib.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <type_traits>

#include "io/atomic_file.h"

namespace polygran {

namespace {

constexpr std::uint32_t kByteOrderMark = 0x01020304u;
constexpr std::size_t kHeaderSize = 32;

static_assert(sizeof(Vec2) == 2 * sizeof(double), "Vec2 must be two packed doubles");

std::uint32_t crc32_of(const char* data, std::size_t n) {
  uLong crc = crc32_z(0L, Z_NULL, 0);
  crc = crc32_z(crc, reinterpret_cast<const Bytef*>(data), n);
  return static_cast<std::uint32_t>(crc);
}

std::string hex(std::uint64_t v, int width = 8) {
  std::ostringstream os;
  os << "0x" << std::hex;
  os.width(width);
  os.fill('0');
  os << v;
  return os.str();
}

// ---- writing ---------------------------------------------------------------

class Out {
 public:
  std::string bytes;

  template <class T>
  void pod(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void tag(const char (&t)[5]) { bytes.append(t, 4); }
  void vec2(const Vec2& v) {
    pod(v.x());
    pod(v.y());
  }
  void str(const std::string& s) {
    pod(static_cast<std::uint64_t>(s.size()));
    bytes.append(s);
  }
  template <class T>
  void array(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    pod(static_cast<std::uint64_t>(v.size()));
    bytes.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void array(const std::vector<Vec2>& v) {
    pod(static_cast<std::uint64_t>(v.size()));
    for (const Vec2& x : v) vec2(x);
  }
};

void put_contacts(Out& out, const ContactList& list) {
  out.pod(static_cast<std::uint64_t>(list.items.size()));
  for (const Contact& c : list.items) {
    out.pod(static_cast<std::int32_t>(c.i));
    out.pod(static_cast<std::int32_t>(c.j));
    out.vec2(c.contact_point);
    out.vec2(c.force_on_j);
    out.pod(c.spring);
    out.pod(c.start_time);
    out.pod(c.couple_on_j);
  }
  out.array(list.first);
  out.array(list.count);
  // The details are saved when the step had them (the checkpoint at the end
  // of a run, written with its last frame), so the saved state is the state.
  const bool details = !list.items.empty() && list.has_details();
  out.pod(static_cast<std::uint8_t>(details ? 1 : 0));
  if (!details) return;
  for (const ContactDetail& d : list.details) {
    out.pod(d.overlap_area);
    out.pod(d.contact_length);
    out.vec2(d.normal);
    out.vec2(d.s1);
    out.vec2(d.s2);
    out.pod(d.normal_force);
    out.pod(d.cohesive_force);
    out.pod(d.tangential_force);
    out.pod(static_cast<std::uint8_t>(d.sliding ? 1 : 0));
  }
}

// ---- reading ---------------------------------------------------------------

class In {
 public:
  In(const char* data, std::size_t size, const std::string& source)
      : data_(data), size_(size), source_(source) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw CheckpointError("checkpoint '" + source_ + "': " + what);
  }
  void need(std::size_t n, const char* what) {
    if (n > size_ - pos_)
      fail(std::string("payload ends at byte ") + std::to_string(size_) + " while reading " +
           what + " at byte " + std::to_string(pos_) + " (" + std::to_string(n) +
           " bytes expected)");
  }
  template <class T>
  T pod(const char* what) {
    need(sizeof(T), what);
    T v;
    std::memcpy(&v, data_ + pos_, sizeof v);
    pos_ += sizeof v;
    return v;
  }
  void tag(const char (&t)[5]) {
    need(4, t);
    if (std::memcmp(data_ + pos_, t, 4) != 0)
      fail("found section tag '" + std::string(data_ + pos_, 4) + "' at byte " +
           std::to_string(pos_) + ", expected '" + t + "'");
    pos_ += 4;
  }
  Vec2 vec2(const char* what) {
    const double x = pod<double>(what);
    const double y = pod<double>(what);
    return Vec2(x, y);
  }
  std::uint64_t count(std::size_t element_size, const char* what) {
    const auto n = pod<std::uint64_t>(what);
    if (element_size > 0 && n > (size_ - pos_) / element_size)
      fail(std::string(what) + ": " + std::to_string(n) + " elements announced, only " +
           std::to_string(size_ - pos_) + " bytes left");
    return n;
  }
  std::string str(const char* what) {
    const std::uint64_t n = count(1, what);
    std::string s(data_ + pos_, n);
    pos_ += n;
    return s;
  }
  template <class T>
  void array(std::vector<T>& v, const char* what) {
    const std::uint64_t n = count(sizeof(T), what);
    v.resize(n);
    if (n) std::memcpy(v.data(), data_ + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
  }
  void array(std::vector<Vec2>& v, const char* what) {
    const std::uint64_t n = count(2 * sizeof(double), what);
    v.resize(n);
    for (Vec2& x : v) x = vec2(what);
  }
  bool at_end() const { return pos_ == size_; }
  std::size_t position() const { return pos_; }

 private:
  const char* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
  const std::string& source_;
};

// Sizes of one serialised contact and of its details.
constexpr std::size_t kContactBytes = 2 * 4 + 2 * 16 + 3 * 8;
constexpr std::size_t kDetailBytes = 2 * 8 + 3 * 16 + 3 * 8 + 1;

void get_contacts(In& in, ContactList& list) {
  const std::uint64_t n = in.count(kContactBytes, "contacts");
  list.items.resize(n);
  for (Contact& c : list.items) {
    c.i = in.pod<std::int32_t>("contact i");
    c.j = in.pod<std::int32_t>("contact j");
    c.contact_point = in.vec2("contact");
    c.force_on_j = in.vec2("contact");
    c.spring = in.pod<double>("contact");
    c.start_time = in.pod<double>("contact");
    c.couple_on_j = in.pod<double>("contact");
  }
  in.array(list.first, "contact index");
  in.array(list.count, "contact index");
  const auto has_details = in.pod<std::uint8_t>("contact details flag");
  if (has_details > 1)
    in.fail("contact details flag " + std::to_string(has_details) + ", expected 0 or 1");
  list.details.clear();
  if (has_details == 0) return;
  in.need(n * kDetailBytes, "contact details");
  list.details.resize(n);
  for (ContactDetail& d : list.details) {
    d.overlap_area = in.pod<double>("contact details");
    d.contact_length = in.pod<double>("contact details");
    d.normal = in.vec2("contact details");
    d.s1 = in.vec2("contact details");
    d.s2 = in.vec2("contact details");
    d.normal_force = in.pod<double>("contact details");
    d.cohesive_force = in.pod<double>("contact details");
    d.tangential_force = in.pod<double>("contact details");
    const auto sliding = in.pod<std::uint8_t>("contact details");
    if (sliding > 1) in.fail("contact sliding flag " + std::to_string(sliding) + ", expected 0 or 1");
    d.sliding = sliding == 1;
  }
}

// Consistency of the parsed state (a checksum-valid file written by a buggy
// or foreign writer must not become a silently wrong World).
void validate(const Checkpoint& c, In& in) {
  const Particles& p = c.particles;
  const std::size_t n = p.position.size();
  auto same = [&](std::size_t size, const char* name) {
    if (size != n)
      in.fail(std::string("inconsistent contents: particle array '") + name + "' has " +
              std::to_string(size) + " entries, expected " + std::to_string(n));
  };
  same(p.angle.size(), "angle");
  same(p.velocity.size(), "velocity");
  same(p.angular_velocity.size(), "angular_velocity");
  same(p.force.size(), "force");
  same(p.torque.size(), "torque");
  same(p.mass.size(), "mass");
  same(p.inv_mass.size(), "inv_mass");
  same(p.inertia.size(), "inertia");
  same(p.inv_inertia.size(), "inv_inertia");
  same(p.radius.size(), "radius");
  same(p.area.size(), "area");
  same(p.corner_begin.size(), "corner_begin");
  same(p.corner_count.size(), "corner_count");
  same(c.info.id.size(), "info.id");
  same(c.info.layer.size(), "info.layer");
  const std::size_t m = p.body_corners.size();
  if (p.polar_angle.size() != m || p.world_corners.size() != m)
    in.fail("inconsistent contents: " + std::to_string(m) + " body corners but " +
            std::to_string(p.polar_angle.size()) + " polar angles and " +
            std::to_string(p.world_corners.size()) + " world corners, expected equal counts");
  for (std::size_t k = 0; k < n; ++k)
    if (p.corner_count[k] < 3 || p.corner_count[k] > kMaxCorners || p.corner_begin[k] < 0 ||
        static_cast<std::size_t>(p.corner_begin[k]) + p.corner_count[k] > m)
      in.fail("inconsistent contents: particle " + std::to_string(k) + " has corners [" +
              std::to_string(p.corner_begin[k]) + ", +" + std::to_string(p.corner_count[k]) +
              "), expected 3 to " + std::to_string(kMaxCorners) + " within the " + std::to_string(m) +
              " stored corners");
  for (std::size_t w = 0; w < c.walls.size(); ++w)
    if (c.walls[w].corners.size() < 3 || c.walls[w].corners.size() > std::size_t(kMaxCorners) ||
        c.walls[w].polar_angle.size() != c.walls[w].corners.size())
      in.fail("inconsistent contents: wall " + std::to_string(w) + " has " +
              std::to_string(c.walls[w].corners.size()) + " corners and " +
              std::to_string(c.walls[w].polar_angle.size()) + " polar angles, expected 3 to " +
              std::to_string(kMaxCorners) + " and as many");
  auto check_list = [&](const ContactList& list, std::size_t j_limit, const char* name) {
    if (!(list.first.empty() && list.count.empty() && list.items.empty()) &&
        (list.first.size() != n || list.count.size() != n))
      in.fail(std::string("inconsistent contents: ") + name + " index has " +
              std::to_string(list.first.size()) + "/" + std::to_string(list.count.size()) +
              " entries, expected " + std::to_string(n));
    for (std::size_t k = 0; k < list.items.size(); ++k) {
      const Contact& ct = list.items[k];
      if (ct.i < 0 || static_cast<std::size_t>(ct.i) >= n || ct.j < 0 ||
          static_cast<std::size_t>(ct.j) >= j_limit)
        in.fail(std::string("inconsistent contents: ") + name + " " + std::to_string(k) +
                " is the pair (" + std::to_string(ct.i) + ", " + std::to_string(ct.j) +
                "), expected indices below " + std::to_string(n) + " and " +
                std::to_string(j_limit));
    }
    for (std::size_t k = 0; k < list.first.size(); ++k)
      if (list.first[k] < 0 || list.count[k] < 0 ||
          static_cast<std::size_t>(list.first[k]) + list.count[k] > list.items.size())
        in.fail(std::string("inconsistent contents: ") + name + " of particle " +
                std::to_string(k) + " are [" + std::to_string(list.first[k]) + ", +" +
                std::to_string(list.count[k]) + "), expected within the " +
                std::to_string(list.items.size()) + " stored");
  };
  check_list(c.contacts, n, "contacts");
  check_list(c.wall_contacts, c.walls.size(), "wall contacts");
}

}  // namespace

Checkpoint make_checkpoint(const World& world, std::string run_state) {
  Checkpoint c;
  c.settings = world.settings();
  c.settings.threads = 0;
  c.time = world.time();
  c.step = world.step_count();
  c.forces_valid = world.forces_valid();
  c.particles = world.particles();
  c.info = world.info();
  c.walls = world.walls();
  c.contacts = world.contacts();
  c.wall_contacts = world.wall_contacts();
  c.run_state = std::move(run_state);
  return c;
}

std::string serialize_checkpoint(const Checkpoint& c) {
  Out out;
  out.tag("SETT");
  const WorldSettings& s = c.settings;
  out.pod(s.dt);
  out.vec2(s.gravity);
  out.pod(s.law.youngs_modulus);
  out.pod(s.law.normal_damping);
  out.pod(s.law.k_coh);
  out.pod(s.law.mu);
  out.pod(s.law.tangential_stiffness_ratio);
  out.pod(s.law.tangential_damping);
  out.pod(static_cast<std::int32_t>(s.law.force_point));
  out.pod(static_cast<std::uint8_t>(s.law.damping_couple ? 1 : 0));
  out.pod(s.limits.max_overlap_fraction);
  out.pod(s.limits.max_speed);

  out.tag("CLCK");
  out.pod(c.time);
  out.pod(c.step);
  out.pod(static_cast<std::uint8_t>(c.forces_valid ? 1 : 0));

  out.tag("PART");
  const Particles& p = c.particles;
  out.array(p.position);
  out.array(p.angle);
  out.array(p.velocity);
  out.array(p.angular_velocity);
  out.array(p.force);
  out.array(p.torque);
  out.array(p.mass);
  out.array(p.inv_mass);
  out.array(p.inertia);
  out.array(p.inv_inertia);
  out.array(p.radius);
  out.array(p.area);
  out.array(p.corner_begin);
  out.array(p.corner_count);
  out.array(p.body_corners);
  out.array(p.polar_angle);
  out.array(p.world_corners);

  out.tag("INFO");
  out.array(c.info.id);
  out.array(c.info.layer);

  out.tag("WALL");
  out.pod(static_cast<std::uint64_t>(c.walls.size()));
  for (const Wall& w : c.walls) {
    out.str(w.name);
    out.array(w.corners);
    out.array(w.polar_angle);
    out.vec2(w.centre);
    out.pod(w.radius);
    out.vec2(w.box_min);
    out.vec2(w.box_max);
    out.pod(static_cast<std::uint8_t>(w.active ? 1 : 0));
  }

  out.tag("CONT");
  put_contacts(out, c.contacts);
  out.tag("WCON");
  put_contacts(out, c.wall_contacts);

  out.tag("RUNS");
  out.str(c.run_state);
  out.tag("END.");

  Out header;
  header.bytes.append(kCheckpointMagic, 8);
  header.pod(kCheckpointVersion);
  header.pod(kByteOrderMark);
  header.pod(static_cast<std::uint64_t>(out.bytes.size()));
  header.pod(crc32_of(out.bytes.data(), out.bytes.size()));
  header.pod(crc32_of(header.bytes.data(), header.bytes.size()));
  return header.bytes + out.bytes;
}

Checkpoint parse_checkpoint(const std::string& bytes, const std::string& source) {
  auto fail = [&](const std::string& what) -> void {
    throw CheckpointError("checkpoint '" + source + "': " + what);
  };
  const std::size_t size = bytes.size();
  if (size < 8)
    fail("truncated: " + std::to_string(size) + " bytes, expected a " +
         std::to_string(kHeaderSize) + "-byte header starting with the magic '" +
         kCheckpointMagic + "'");
  if (std::memcmp(bytes.data(), kCheckpointMagic, 8) != 0) {
    std::string found;
    for (int k = 0; k < 8; ++k) {
      const unsigned char ch = static_cast<unsigned char>(bytes[k]);
      found += (ch >= 32 && ch < 127) ? static_cast<char>(ch) : '?';
    }
    fail("not a polygran checkpoint: found magic '" + found + "', expected '" +
         kCheckpointMagic + "'");
  }
  if (size < kHeaderSize)
    fail("truncated: " + std::to_string(size) + " bytes, expected at least the " +
         std::to_string(kHeaderSize) + "-byte header");
  auto u32 = [&](std::size_t at) {
    std::uint32_t v;
    std::memcpy(&v, bytes.data() + at, 4);
    return v;
  };
  std::uint64_t payload_size;
  std::memcpy(&payload_size, bytes.data() + 16, 8);
  const std::uint32_t version = u32(8), bom = u32(12), payload_crc = u32(24), header_crc = u32(28);
  const bool header_ok = crc32_of(bytes.data(), 28) == header_crc;
  if (version != kCheckpointVersion) {
    if (header_ok)
      fail("format version " + std::to_string(version) + ", expected version " +
           std::to_string(kCheckpointVersion) +
           " (written by another version of polygran; convert it or resume with that version)");
    fail("the version field reads " + std::to_string(version) + ", expected " +
         std::to_string(kCheckpointVersion) +
         ", and the header checksum does not match: the header is corrupted");
  }
  if (!header_ok)
    fail("header checksum mismatch: stored " + hex(header_crc) + ", computed " +
         hex(crc32_of(bytes.data(), 28)) + ": the header is corrupted");
  if (bom != kByteOrderMark)
    fail("byte-order mark " + hex(bom) + ", expected " + hex(kByteOrderMark) +
         " (written on a machine of another byte order)");
  const std::uint64_t actual = size - kHeaderSize;
  if (actual < payload_size)
    fail("truncated: the header announces a payload of " + std::to_string(payload_size) +
         " bytes, found " + std::to_string(actual) + " (file size " + std::to_string(size) +
         " bytes, expected " + std::to_string(payload_size + kHeaderSize) + ")");
  if (actual > payload_size)
    fail(std::to_string(actual - payload_size) + " unexpected bytes after the payload (file size " +
         std::to_string(size) + " bytes, expected " + std::to_string(payload_size + kHeaderSize) +
         ")");
  const char* payload = bytes.data() + kHeaderSize;
  const std::uint32_t computed = crc32_of(payload, payload_size);
  if (computed != payload_crc)
    fail("checksum mismatch: stored CRC-32 " + hex(payload_crc) + ", computed " + hex(computed) +
         " over the " + std::to_string(payload_size) + "-byte payload: the file is corrupted");

  In in(payload, payload_size, source);
  Checkpoint c;
  in.tag("SETT");
  WorldSettings& s = c.settings;
  s.dt = in.pod<double>("settings");
  s.gravity = in.vec2("settings");
  s.law.youngs_modulus = in.pod<double>("settings");
  s.law.normal_damping = in.pod<double>("settings");
  s.law.k_coh = in.pod<double>("settings");
  s.law.mu = in.pod<double>("settings");
  s.law.tangential_stiffness_ratio = in.pod<double>("settings");
  s.law.tangential_damping = in.pod<double>("settings");
  const auto force_point = in.pod<std::int32_t>("settings");
  if (force_point != static_cast<std::int32_t>(ForcePoint::crossing_midpoint) &&
      force_point != static_cast<std::int32_t>(ForcePoint::overlap_centroid))
    in.fail("force point " + std::to_string(force_point) + ", expected 0 or 1");
  s.law.force_point = static_cast<ForcePoint>(force_point);
  const auto damping_couple = in.pod<std::uint8_t>("settings");
  if (damping_couple > 1)
    in.fail("damping couple switch " + std::to_string(damping_couple) + ", expected 0 or 1");
  s.law.damping_couple = damping_couple == 1;
  s.limits.max_overlap_fraction = in.pod<double>("settings");
  s.limits.max_speed = in.pod<double>("settings");
  s.threads = 0;

  in.tag("CLCK");
  c.time = in.pod<double>("time");
  c.step = in.pod<std::int64_t>("step");
  c.forces_valid = in.pod<std::uint8_t>("forces flag") != 0;

  in.tag("PART");
  Particles& p = c.particles;
  in.array(p.position, "position");
  in.array(p.angle, "angle");
  in.array(p.velocity, "velocity");
  in.array(p.angular_velocity, "angular_velocity");
  in.array(p.force, "force");
  in.array(p.torque, "torque");
  in.array(p.mass, "mass");
  in.array(p.inv_mass, "inv_mass");
  in.array(p.inertia, "inertia");
  in.array(p.inv_inertia, "inv_inertia");
  in.array(p.radius, "radius");
  in.array(p.area, "area");
  in.array(p.corner_begin, "corner_begin");
  in.array(p.corner_count, "corner_count");
  in.array(p.body_corners, "body_corners");
  in.array(p.polar_angle, "polar_angle");
  in.array(p.world_corners, "world_corners");

  in.tag("INFO");
  in.array(c.info.id, "id");
  in.array(c.info.layer, "layer");

  in.tag("WALL");
  const std::uint64_t walls = in.count(8, "walls");
  c.walls.resize(walls);
  for (Wall& w : c.walls) {
    w.name = in.str("wall name");
    in.array(w.corners, "wall corners");
    in.array(w.polar_angle, "wall polar angles");
    w.centre = in.vec2("wall");
    w.radius = in.pod<double>("wall");
    w.box_min = in.vec2("wall");
    w.box_max = in.vec2("wall");
    w.active = in.pod<std::uint8_t>("wall") != 0;
  }

  in.tag("CONT");
  get_contacts(in, c.contacts);
  in.tag("WCON");
  get_contacts(in, c.wall_contacts);

  in.tag("RUNS");
  c.run_state = in.str("run state");
  in.tag("END.");
  if (!in.at_end())
    in.fail("inconsistent contents: " + std::to_string(payload_size - in.position()) +
            " bytes after the end tag, expected none");
  validate(c, in);
  derive_angle_steps(c.particles, c.walls);  // derived data, not stored
  return c;
}

void write_checkpoint(const std::filesystem::path& path, const World& world,
                      const std::string& run_state) {
  write_file_atomically(path, serialize_checkpoint(make_checkpoint(world, run_state)), true);
}

Checkpoint read_checkpoint(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f)
    throw CheckpointError("checkpoint '" + path.string() + "': cannot open: " +
                          std::strerror(errno));
  std::ostringstream os;
  os << f.rdbuf();
  if (f.bad())
    throw CheckpointError("checkpoint '" + path.string() + "': read error: " +
                          std::strerror(errno));
  return parse_checkpoint(os.str(), path.string());
}

void restore_checkpoint(World& world, Checkpoint c) {
  // The model comes from the checkpoint; how the World computes it (threads,
  // skin, particle guard) stays the World's own.
  WorldSettings& s = world.settings();
  s.dt = c.settings.dt;
  s.gravity = c.settings.gravity;
  s.law = c.settings.law;
  s.limits = c.settings.limits;
  std::vector<Vec2> world_corners = std::move(c.particles.world_corners);
  world.restore(std::move(c.particles), std::move(c.info), std::move(c.walls),
                std::move(c.contacts), std::move(c.wall_contacts), c.time, c.step);
  // restore() recomputes the world corners from position and angle; keep the
  // saved ones, which are bit-identical after any step and differ only in the
  // last bits for a world saved before its first step.
  world.particles().world_corners = std::move(world_corners);
  world.set_forces_valid(c.forces_valid);
}

std::string load_checkpoint(const std::filesystem::path& path, World& world) {
  Checkpoint c = read_checkpoint(path);
  std::string run_state = std::move(c.run_state);
  restore_checkpoint(world, std::move(c));
  return run_state;
}

}  // namespace polygran
