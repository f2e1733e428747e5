// Checkpoints: a resumed run equals the uninterrupted one bit for bit, and a
// damaged or foreign file is refused with a message that says why.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cstring>
#include <fstream>
#include <random>

#include "core/state_hash.h"
#include "core/world.h"
#include "io/checkpoint.h"
#include "io_test_util.h"
#include "pile_scene.h"

namespace polygran {
namespace {

namespace fs = std::filesystem;
using test::scratch_dir;

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool same_bits(const Vec2& a, const Vec2& b) { return same_bits(a.x(), b.x()) && same_bits(a.y(), b.y()); }

void expect_same_contacts(const ContactList& a, const ContactList& b, const char* what) {
  SCOPED_TRACE(what);
  ASSERT_EQ(a.items.size(), b.items.size());
  EXPECT_EQ(a.first, b.first);
  EXPECT_EQ(a.count, b.count);
  for (std::size_t k = 0; k < a.items.size(); ++k) {
    const Contact& x = a.items[k];
    const Contact& y = b.items[k];
    EXPECT_EQ(x.i, y.i);
    EXPECT_EQ(x.j, y.j);
    EXPECT_TRUE(same_bits(x.contact_point, y.contact_point)) << k;
    EXPECT_TRUE(same_bits(x.spring, y.spring)) << k;
    EXPECT_TRUE(same_bits(x.force_on_j, y.force_on_j)) << k;
    EXPECT_TRUE(same_bits(x.start_time, y.start_time)) << k;
    EXPECT_TRUE(same_bits(x.couple_on_j, y.couple_on_j)) << k;
  }
  ASSERT_EQ(a.details.size(), b.details.size());
  for (std::size_t k = 0; k < a.details.size(); ++k) {
    const ContactDetail& x = a.details[k];
    const ContactDetail& y = b.details[k];
    EXPECT_TRUE(same_bits(x.overlap_area, y.overlap_area)) << k;
    EXPECT_TRUE(same_bits(x.contact_length, y.contact_length)) << k;
    EXPECT_TRUE(same_bits(x.normal, y.normal)) << k;
    EXPECT_TRUE(same_bits(x.s1, y.s1)) << k;
    EXPECT_TRUE(same_bits(x.s2, y.s2)) << k;
    EXPECT_TRUE(same_bits(x.normal_force, y.normal_force)) << k;
    EXPECT_TRUE(same_bits(x.cohesive_force, y.cohesive_force)) << k;
    EXPECT_TRUE(same_bits(x.tangential_force, y.tangential_force)) << k;
    EXPECT_EQ(x.sliding, y.sliding) << k;
  }
}

// Every array of the two worlds, bit for bit.
void expect_same_state(const World& a, const World& b) {
  const Particles& p = a.particles();
  const Particles& q = b.particles();
  EXPECT_TRUE(same_bits(p.position, q.position));
  EXPECT_TRUE(same_bits(p.angle, q.angle));
  EXPECT_TRUE(same_bits(p.velocity, q.velocity));
  EXPECT_TRUE(same_bits(p.angular_velocity, q.angular_velocity));
  EXPECT_TRUE(same_bits(p.force, q.force));
  EXPECT_TRUE(same_bits(p.torque, q.torque));
  EXPECT_TRUE(same_bits(p.mass, q.mass));
  EXPECT_TRUE(same_bits(p.inv_mass, q.inv_mass));
  EXPECT_TRUE(same_bits(p.inertia, q.inertia));
  EXPECT_TRUE(same_bits(p.inv_inertia, q.inv_inertia));
  EXPECT_TRUE(same_bits(p.radius, q.radius));
  EXPECT_TRUE(same_bits(p.area, q.area));
  EXPECT_EQ(p.corner_begin, q.corner_begin);
  EXPECT_EQ(p.corner_count, q.corner_count);
  EXPECT_TRUE(same_bits(p.body_corners, q.body_corners));
  EXPECT_TRUE(same_bits(p.polar_angle, q.polar_angle));
  EXPECT_TRUE(same_bits(p.world_corners, q.world_corners));
  EXPECT_EQ(a.info().id, b.info().id);
  EXPECT_EQ(a.info().layer, b.info().layer);
  ASSERT_EQ(a.walls().size(), b.walls().size());
  for (std::size_t w = 0; w < a.walls().size(); ++w) {
    EXPECT_EQ(a.walls()[w].name, b.walls()[w].name);
    EXPECT_TRUE(same_bits(a.walls()[w].corners, b.walls()[w].corners));
    EXPECT_TRUE(same_bits(a.walls()[w].polar_angle, b.walls()[w].polar_angle));
    EXPECT_EQ(a.walls()[w].active, b.walls()[w].active);
  }
  expect_same_contacts(a.contacts(), b.contacts(), "contacts");
  expect_same_contacts(a.wall_contacts(), b.wall_contacts(), "wall contacts");
  EXPECT_TRUE(same_bits(a.time(), b.time()));
  EXPECT_EQ(a.step_count(), b.step_count());
  EXPECT_EQ(state_hash(a), state_hash(b));
}

struct ThreadPair {
  int before, after;
};
void PrintTo(const ThreadPair& p, std::ostream* os) {
  *os << p.before << " thread(s) before the checkpoint, " << p.after << " after";
}

class ResumeEqualsUninterrupted : public ::testing::TestWithParam<ThreadPair> {};

TEST_P(ResumeEqualsUninterrupted, BitForBit) {
  const ThreadPair threads = GetParam();
  const int n = 3000;
  const test::PileOptions options{7, 5, 5e4, threads.before};

  World straight = test::make_pile(options);
  for (int s = 0; s < n; ++s) straight.step();

  const fs::path file = scratch_dir() / "checkpoint.pgc";
  {
    World first = test::make_pile(options);
    for (int s = 0; s < n / 2; ++s) first.step();
    // The checkpoint must carry history for the test to mean anything.
    int springs = 0;
    for (const Contact& c : first.contacts().items) springs += c.spring != 0.0;
    ASSERT_GT(springs, 5) << "too few tangential springs at the checkpoint";
    ASSERT_GT(first.wall_contacts().size(), 3);
    // Saved between frames, as a run does: the last step recorded no details.
    first.record_contact_details(false);
    first.step();
    write_checkpoint(file, first, "{\"frames\": 7}");
  }
  EXPECT_TRUE(read_checkpoint(file).contacts.details.empty());
  EXPECT_TRUE(read_checkpoint(file).wall_contacts.details.empty());

  WorldSettings fresh;
  fresh.threads = threads.after;
  fresh.law.k_coh = 123.0;  // replaced by the checkpoint's settings
  fresh.neighbour_skin = 0.5;  // how the resumed World computes: its own
  fresh.max_particles = 1000;
  World resumed(fresh);
  EXPECT_EQ(load_checkpoint(file, resumed), "{\"frames\": 7}");
  EXPECT_EQ(resumed.settings().threads, threads.after);
  EXPECT_EQ(resumed.settings().neighbour_skin, 0.5);
  EXPECT_EQ(resumed.settings().max_particles, 1000);
  EXPECT_EQ(resumed.settings().law.k_coh, 5e4);
  EXPECT_EQ(resumed.step_count(), n / 2 + 1);
  for (int s = n / 2 + 1; s < n; ++s) resumed.step();
  expect_same_state(straight, resumed);

  // Sensitivity: a resume that loses the tangential springs is caught.
  Checkpoint damaged = read_checkpoint(file);
  for (Contact& c : damaged.contacts.items) c.spring = 0.0;
  World lossy(fresh);
  restore_checkpoint(lossy, damaged);
  for (int s = n / 2 + 1; s < n; ++s) lossy.step();
  EXPECT_NE(state_hash(lossy), state_hash(straight));
}

INSTANTIATE_TEST_SUITE_P(Threads, ResumeEqualsUninterrupted,
                         ::testing::Values(ThreadPair{1, 1}, ThreadPair{2, 2}, ThreadPair{2, 1},
                                           ThreadPair{1, 2}),
                         [](const ::testing::TestParamInfo<ThreadPair>& info) {
                           return "save" + std::to_string(info.param.before) + "_resume" +
                                  std::to_string(info.param.after) + "_threads";
                         });

TEST(Checkpoint, UninterruptedRunsWithOneAndTwoThreadsAgree) {
  const test::PileOptions options{7, 5, 5e4, 1};
  World one = test::make_pile(options);
  World two = test::make_pile(options);
  two.settings().threads = 2;
  for (int s = 0; s < 1500; ++s) {
    one.step();
    two.step();
  }
  expect_same_state(one, two);
}

TEST(Checkpoint, ResumeBeforeTheFirstStepEqualsUninterrupted) {
  const fs::path file = scratch_dir() / "checkpoint.pgc";
  World a = test::make_pile({5, 4, 0.0, 1});
  write_checkpoint(file, a);
  World b;
  load_checkpoint(file, b);
  EXPECT_FALSE(b.forces_valid());
  expect_same_state(a, b);
  for (int s = 0; s < 800; ++s) {
    a.step();
    b.step();
  }
  expect_same_state(a, b);
}

TEST(Checkpoint, RoundTripKeepsEveryFieldAndTheRunState) {
  const fs::path file = scratch_dir() / "checkpoint.pgc";
  World a = test::make_pile({6, 4, 2e4, 1});
  // Every field of the model away from its default.
  ContactLaw& law = a.settings().law;
  law.youngs_modulus = 2e7;
  law.normal_damping = 0.7;
  law.mu = 0.45;
  law.tangential_stiffness_ratio = 0.4;
  law.tangential_damping = 0.8;
  law.force_point = ForcePoint::overlap_centroid;
  law.damping_couple = true;
  a.settings().limits.max_overlap_fraction = 0.3;
  a.settings().limits.max_speed = 50.0;
  a.settings().gravity = Vec2(0.1, -9.0);
  for (int s = 0; s < 1200; ++s) a.step();
  a.set_wall_active(1, false);
  std::string blob = "{\"rng\": \"...\"}";
  blob += std::string("\0\x01\xff binary", 10);
  write_checkpoint(file, a, blob);
  EXPECT_FALSE(fs::exists(file.string() + ".tmp"));
  const Checkpoint c = read_checkpoint(file);
  EXPECT_EQ(c.run_state, blob);
  EXPECT_EQ(c.settings.law.youngs_modulus, 2e7);
  EXPECT_EQ(c.settings.law.normal_damping, 0.7);
  EXPECT_EQ(c.settings.law.k_coh, 2e4);
  EXPECT_EQ(c.settings.law.mu, 0.45);
  EXPECT_EQ(c.settings.law.tangential_stiffness_ratio, 0.4);
  EXPECT_EQ(c.settings.law.tangential_damping, 0.8);
  EXPECT_EQ(c.settings.law.force_point, ForcePoint::overlap_centroid);
  EXPECT_TRUE(c.settings.law.damping_couple);
  EXPECT_EQ(c.settings.limits.max_overlap_fraction, 0.3);
  EXPECT_EQ(c.settings.limits.max_speed, 50.0);
  EXPECT_EQ(c.settings.gravity, Vec2(0.1, -9.0));
  EXPECT_EQ(c.settings.dt, 2e-6);
  EXPECT_FALSE(c.forces_valid);  // set_wall_active invalidates the forces
  EXPECT_FALSE(c.walls[1].active);
  World b;
  restore_checkpoint(b, c);
  expect_same_state(a, b);
  for (std::size_t w = 0; w < a.walls().size(); ++w) {
    EXPECT_TRUE(same_bits(a.walls()[w].centre, b.walls()[w].centre));
    EXPECT_TRUE(same_bits(a.walls()[w].radius, b.walls()[w].radius));
    EXPECT_TRUE(same_bits(a.walls()[w].box_min, b.walls()[w].box_min));
    EXPECT_TRUE(same_bits(a.walls()[w].box_max, b.walls()[w].box_max));
  }
  EXPECT_FALSE(b.forces_valid());
  for (int s = 0; s < 500; ++s) {
    a.step();
    b.step();
  }
  expect_same_state(a, b);
}

// ---- refused files ---------------------------------------------------------

std::string good_checkpoint_bytes() {
  World w = test::make_pile({4, 3, 0.0, 1});
  for (int s = 0; s < 300; ++s) w.step();
  return serialize_checkpoint(make_checkpoint(w, "run state"));
}

void put(const fs::path& file, const std::string& bytes) {
  std::ofstream(file, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// Loading `file` throws CheckpointError whose message names the file and
// contains every one of `words`; the world is left untouched.
void expect_refused(const fs::path& file, const std::vector<std::string>& words) {
  World world = test::make_pile({2, 1, 0.0, 1});
  const std::uint64_t before = state_hash(world);
  try {
    load_checkpoint(file, world);
    ADD_FAILURE() << file << " was accepted";
  } catch (const CheckpointError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(file.string()), std::string::npos) << m;
    for (const std::string& w : words) EXPECT_NE(m.find(w), std::string::npos) << "'" << w << "' not in: " << m;
  }
  EXPECT_EQ(state_hash(world), before);
  EXPECT_EQ(world.particles().size(), 2);
}

TEST(Checkpoint, AFlippedByteAnywhereIsRefused) {
  const fs::path dir = scratch_dir();
  const std::string good = good_checkpoint_bytes();
  const fs::path file = dir / "flipped.pgc";
  std::mt19937 rng(12345);
  std::vector<std::size_t> positions;
  for (std::size_t k = 0; k < 32; ++k) positions.push_back(k);  // every header byte
  std::uniform_int_distribution<std::size_t> anywhere(32, good.size() - 1);
  for (int k = 0; k < 100; ++k) positions.push_back(anywhere(rng));
  positions.push_back(good.size() - 1);
  for (std::size_t at : positions) {
    SCOPED_TRACE("byte " + std::to_string(at));
    std::string bad = good;
    bad[at] = static_cast<char>(bad[at] ^ (1 << (at % 8)));
    put(file, bad);
    if (at < 8)
      expect_refused(file, {"not a polygran checkpoint", "expected 'PGRNCKPT'"});
    else if (at < 32)
      expect_refused(file, {"header", "corrupted"});
    else
      expect_refused(file, {"checksum mismatch", "corrupted"});
  }
  // The header fields give their own messages.
  std::string bad = good;
  bad[9] ^= 0x01;  // version + 256
  put(file, bad);
  expect_refused(file, {"version field reads " + std::to_string(kCheckpointVersion + 256),
                        "expected " + std::to_string(kCheckpointVersion), "header is corrupted"});
  bad = good;
  bad[29] ^= 0x10;  // the header CRC itself
  put(file, bad);
  expect_refused(file, {"header checksum mismatch"});
}

TEST(Checkpoint, ATruncatedFileIsRefused) {
  const fs::path dir = scratch_dir();
  const std::string good = good_checkpoint_bytes();
  const fs::path file = dir / "truncated.pgc";
  for (std::size_t length : {std::size_t(0), std::size_t(5), std::size_t(20), std::size_t(31),
                             std::size_t(32), good.size() / 2, good.size() - 1}) {
    SCOPED_TRACE("length " + std::to_string(length));
    put(file, good.substr(0, length));
    expect_refused(file, {"truncated", "expected"});
  }
  put(file, good + "x");
  expect_refused(file, {"1 unexpected bytes after the payload"});
}

TEST(Checkpoint, AnotherFormatVersionIsRefused) {
  for (const std::uint32_t version : {kCheckpointVersion - 1, kCheckpointVersion + 1}) {
    const fs::path file = scratch_dir() / ("v" + std::to_string(version) + ".pgc");
    std::string bytes = good_checkpoint_bytes();
    std::memcpy(&bytes[8], &version, 4);
    // A well-formed file of that version: its header checksum matches.
    const std::uint32_t crc = static_cast<std::uint32_t>(
        crc32_z(0, reinterpret_cast<const Bytef*>(bytes.data()), 28));
    std::memcpy(&bytes[28], &crc, 4);
    put(file, bytes);
    expect_refused(file, {"format version " + std::to_string(version),
                          "expected version " + std::to_string(kCheckpointVersion)});
  }
}

TEST(Checkpoint, AMissingOrForeignFileIsRefused) {
  const fs::path dir = scratch_dir();
  expect_refused(dir / "absent.pgc", {"cannot open", "No such file"});
  put(dir / "series.pvd", "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\"/>\n");
  expect_refused(dir / "series.pvd", {"not a polygran checkpoint", "found magic '<?xml ve'"});
}

TEST(Checkpoint, AChecksumValidButInconsistentFileIsRefused) {
  const fs::path file = scratch_dir() / "inconsistent.pgc";
  World w = test::make_pile({4, 3, 0.0, 1});
  for (int s = 0; s < 300; ++s) w.step();
  Checkpoint c = make_checkpoint(w);
  c.particles.mass.pop_back();
  put(file, serialize_checkpoint(c));
  expect_refused(file, {"inconsistent contents", "'mass' has 11 entries, expected 12"});
  c = make_checkpoint(w);
  ASSERT_GT(c.wall_contacts.size(), 0);
  c.wall_contacts.items[0].j = 7;
  put(file, serialize_checkpoint(c));
  expect_refused(file, {"inconsistent contents", "wall contacts 0"});
  // More corners than the contact routine's buffers hold (geometry/overlap.h).
  c = make_checkpoint(w);
  const int extra = kMaxCorners + 1 - c.particles.corner_count[0];
  c.particles.corner_count[0] = kMaxCorners + 1;
  for (auto* corners : {&c.particles.body_corners, &c.particles.world_corners})
    corners->insert(corners->begin() + c.particles.corner_begin[0] + 1, extra, Vec2(0.0, 0.0));
  c.particles.polar_angle.insert(c.particles.polar_angle.begin() + c.particles.corner_begin[0] + 1, extra, 0.0);
  for (std::size_t k = 1; k < c.particles.corner_begin.size(); ++k) c.particles.corner_begin[k] += extra;
  put(file, serialize_checkpoint(c));
  expect_refused(file, {"inconsistent contents", "particle 0 has corners [0, +129)", "expected 3 to 128"});
  c = make_checkpoint(w);
  c.walls[0].corners.resize(kMaxCorners + 1, c.walls[0].corners.back());
  c.walls[0].polar_angle.resize(kMaxCorners + 1, 0.0);
  put(file, serialize_checkpoint(c));
  expect_refused(file, {"inconsistent contents", "wall 0 has 129 corners", "expected 3 to 128"});
}

// The contact details are the last part of each contact list: a flag, then
// the details when it is 1. A flag that is neither, or a flag of 1 over
// details that are not there, is refused even when the checksums match.
TEST(Checkpoint, AChecksumValidFileWithBadContactDetailsIsRefused) {
  const fs::path file = scratch_dir() / "details.pgc";
  World w = test::make_pile({4, 3, 0.0, 1});
  for (int s = 0; s < 300; ++s) w.step();
  ASSERT_GT(w.wall_contacts().size(), 0);
  ASSERT_TRUE(w.wall_contacts().has_details());
  auto reseal = [](std::string& bytes) {
    const auto crc = [](const char* data, std::size_t n) {
      return static_cast<std::uint32_t>(crc32_z(0, reinterpret_cast<const Bytef*>(data), n));
    };
    const std::uint32_t payload = crc(bytes.data() + 32, bytes.size() - 32);
    std::memcpy(&bytes[24], &payload, 4);
    const std::uint32_t header = crc(bytes.data(), 28);
    std::memcpy(&bytes[28], &header, 4);
  };
  const std::size_t walls = w.wall_contacts().items.size();
  // With details: the wall list's flag sits before its details, which end at "RUNS".
  Checkpoint c = make_checkpoint(w);
  std::string bytes = serialize_checkpoint(c);
  std::size_t flag = bytes.rfind("RUNS") - walls * (2 * 8 + 3 * 16 + 3 * 8 + 1) - 1;
  ASSERT_EQ(bytes[flag], 1);
  bytes[flag] = 2;
  reseal(bytes);
  put(file, bytes);
  expect_refused(file, {"contact details flag 2", "expected 0 or 1"});
  // Without details: the flag is the byte before "RUNS"; claiming details reads past the payload.
  c.wall_contacts.details.clear();
  bytes = serialize_checkpoint(c);
  flag = bytes.rfind("RUNS") - 1;
  ASSERT_EQ(bytes[flag], 0);
  bytes[flag] = 1;
  reseal(bytes);
  put(file, bytes);
  expect_refused(file, {"while reading contact details"});
}

}  // namespace
}  // namespace polygran
