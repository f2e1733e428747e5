// The VTK time series of a run: RUN/series.pvd and RUN/frames/*.vtp.
//
// Frame k of a World is three XML PolyData files, particles_NNNNNN.vtp,
// contacts_NNNNNN.vtp and walls_NNNNNN.vtp (binary, zlib-compressed,
// appended), with the arrays of docs/output-format.md. Each file is written
// to NAME.tmp in frames/ and renamed; once all three are in place the
// collection series.pvd is rewritten (temp + rename) with the new frame
// appended. Whatever moment the process is killed, series.pvd on disk lists
// only complete frames; files of a frame not yet listed are overwritten when
// the series continues.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace polygran {

class World;

// An additional per-particle cell array of a frame (e.g. `region`): a view of
// the caller's data, particles().size() * components values in particle
// order, either Int32 or Float64.
struct ExtraArray {
  std::string name;
  const std::int32_t* ints = nullptr;
  const double* reals = nullptr;
  int components = 1;
  std::size_t size = 0;  // number of values (tuples * components)

  static ExtraArray of(std::string name, const std::vector<std::int32_t>& values,
                       int components = 1) {
    ExtraArray a;
    a.name = std::move(name);
    a.ints = values.data();
    a.size = values.size();
    a.components = components;
    return a;
  }
  static ExtraArray of(std::string name, const std::vector<double>& values, int components = 1) {
    ExtraArray a;
    a.name = std::move(name);
    a.reals = values.data();
    a.size = values.size();
    a.components = components;
    return a;
  }
};

struct FrameExtras {
  std::vector<ExtraArray> particle_arrays;  // cell arrays of part 0
  // Float64 field arrays of one value added to every part (e.g. "discharged_mass").
  std::vector<std::pair<std::string, double>> field_values;
};

struct VtkSeriesOptions {
  // zlib's run-length strategy (Z_RLE): about twice as fast as level 1 on
  // coordinates, frames ~15% larger; still a plain zlib stream that every VTK
  // reader decompresses. false: the ordinary strategy at compression_level.
  bool run_length = true;
  int compression_level = 1;  // zlib, 1 (fastest) .. 9 (smallest); see bench/bench_output.cpp
  bool durable = false;       // fsync every file (survives power cuts, not only kills)
};

// One DataSet entry of a .pvd collection.
struct PvdEntry {
  double timestep = 0.0;
  int part = 0;
  std::string file;  // relative to the folder of the .pvd
};

// Parses a .pvd collection file (VTK's XML parser). Throws std::runtime_error
// naming the file if it does not parse or is not a VTKFile of type Collection.
std::vector<PvdEntry> read_pvd(const std::filesystem::path& pvd);

class VtkSeries {
 public:
  // Starts a new series in run_dir: creates run_dir/frames, removes the frame
  // files of an earlier series there (particles_/contacts_/walls_NNNNNN.vtp
  // and *.tmp) and writes an empty series.pvd.
  static VtkSeries create(const std::filesystem::path& run_dir, VtkSeriesOptions options = {});

  // Continues the series of run_dir after a restart: reads series.pvd and
  // keeps its first `frames` frames (the count the checkpoint recorded; -1
  // keeps all listed frames). Frames listed or lying on disk beyond that were
  // written after the checkpoint and are superseded: they are dropped from
  // series.pvd and their files deleted, so the next write_frame() writes frame
  // `frames` with no gap and no duplicate. Throws std::runtime_error naming the
  // file if series.pvd is missing or unreadable, lists fewer than `frames`
  // frames, is not a series written by this class, or a kept frame file is
  // missing.
  static VtkSeries resume(const std::filesystem::path& run_dir, int frames,
                          VtkSeriesOptions options = {});

  // The series of run_dir as it lies on disk, for reading (analysis and
  // figures of a finished, interrupted or killed run): every listed frame,
  // its entries checked as resume() checks them, nothing dropped or deleted.
  // Its files may be missing (old frames deleted to save space): a reader of
  // a frame finds out, naming the file. Such a series refuses write_frame()
  // (std::logic_error).
  static VtkSeries open(const std::filesystem::path& run_dir, VtkSeriesOptions options = {});

  VtkSeries(VtkSeries&&) noexcept;
  VtkSeries& operator=(VtkSeries&&) noexcept;
  ~VtkSeries();

  // Writes the current state of `world` as the next frame and lists it in
  // series.pvd. Returns the frame number. Throws std::runtime_error naming the
  // file on an I/O error (the frame is then not listed), std::invalid_argument
  // for an extra array of the wrong size or a reserved name.
  int write_frame(const World& world, const FrameExtras& extras = {});

  // Number of frames listed (= the number the next write_frame() returns).
  int frame_count() const { return static_cast<int>(times_.size()); }
  bool read_only() const { return read_only_; }
  const std::vector<double>& frame_times() const { return times_; }

  const std::filesystem::path& run_dir() const { return run_dir_; }
  std::filesystem::path pvd_path() const { return run_dir_ / "series.pvd"; }
  // part: 0 particles, 1 contacts, 2 walls.
  std::filesystem::path frame_path(int part, int frame) const;
  // The path of a frame file relative to the run folder, as listed in the pvd.
  static std::string frame_file(int part, int frame);

 private:
  struct Writers;
  VtkSeries(std::filesystem::path run_dir, VtkSeriesOptions options);
  void write_pvd() const;
  // The times of the first `frames` frames listed in series.pvd (-1: all),
  // each checked to be this class's layout, and with its files present if
  // `files_present`; `listed` is the number listed.
  std::vector<double> checked_times(int frames, bool files_present, int& listed) const;

  std::filesystem::path run_dir_;
  VtkSeriesOptions options_;
  std::vector<double> times_;
  bool read_only_ = false;
  std::unique_ptr<Writers> writers_;
};

}  // namespace polygran
