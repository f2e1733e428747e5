// Checkpoints: the complete state of a World in one binary file, from which a
// run continues bit for bit as if it had never stopped.
//
// File layout (all integers little-endian):
//   bytes  0..7   magic "PGRNCKPT"
//   bytes  8..11  uint32 format version (kCheckpointVersion)
//   bytes 12..15  uint32 byte-order mark 0x01020304
//   bytes 16..23  uint64 payload size in bytes
//   bytes 24..27  uint32 CRC-32 (zlib) of the payload
//   bytes 28..31  uint32 CRC-32 (zlib) of bytes 0..27
//   bytes 32..    payload: settings, clock, particle arrays (forces and torques
//                 of the last evaluation and the shapes included), particle
//                 info, walls, contacts and wall contacts (with their details
//                 when the saved step recorded them), the caller's run-state
//                 blob.
// The file is written to NAME.tmp, fsync'ed and renamed, so a kill leaves the
// previous checkpoint intact.
#pragma once

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "contacts/contact.h"
#include "core/particles.h"
#include "core/world.h"

namespace polygran {

// 2: contact details apart from the contacts, and optional.
// 3: the damping couple's switch among the settings.
// 4: each contact's damping couple (the whole contact record is saved).
inline constexpr std::uint32_t kCheckpointVersion = 4;
inline constexpr char kCheckpointMagic[9] = "PGRNCKPT";

// A checkpoint that cannot be loaded: missing, of another format version,
// truncated, corrupted or inconsistent. The message names the file, what was
// found and what was expected.
class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The contents of a checkpoint file.
struct Checkpoint {
  // The settings of the saved run. Saved and restored: the model (dt, gravity,
  // the contact law, the blow-up limits); not saved, default after reading,
  // and left as they were by restore_checkpoint: threads, skin, guards.
  WorldSettings settings;
  double time = 0.0;
  std::int64_t step = 0;
  bool forces_valid = false;
  Particles particles;  // world_corners included, as they were
  ParticleInfo info;
  std::vector<Wall> walls;
  ContactList contacts, wall_contacts;
  // Opaque to this layer: RNG state, stopper state, outflow counts, output
  // frame numbering, next output time... (e.g. a JSON document).
  std::string run_state;
};

// Snapshot of `world` with the caller's run state.
Checkpoint make_checkpoint(const World& world, std::string run_state = {});

// Serialises (header + payload) in memory / parses; parse_checkpoint names
// `source` (the file) in its errors.
std::string serialize_checkpoint(const Checkpoint& checkpoint);
Checkpoint parse_checkpoint(const std::string& bytes, const std::string& source);

// Writes `world` and `run_state` to `path` atomically (temp + fsync + rename).
// Throws std::runtime_error naming the file on an I/O error.
void write_checkpoint(const std::filesystem::path& path, const World& world,
                      const std::string& run_state = {});

// Reads and verifies a checkpoint file. Throws CheckpointError.
Checkpoint read_checkpoint(const std::filesystem::path& path);

// Puts the saved state into `world` via World::restore(): settings (keeping
// world's thread count, which does not change results), particles, walls,
// contacts with their tangential springs and start times, clock. The next
// world.step() continues exactly as the saved run would have.
void restore_checkpoint(World& world, Checkpoint checkpoint);

// read_checkpoint + restore_checkpoint; returns the run-state blob.
std::string load_checkpoint(const std::filesystem::path& path, World& world);

}  // namespace polygran
