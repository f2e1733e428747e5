#include "vis/animation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <sstream>
#include <stdexcept>

#include <vtkCellData.h>
#include <vtkDataArray.h>

#include "vis/frame.h"
#include "vis/scenes.h"

namespace fs = std::filesystem;

namespace polygran::vis {
namespace {

Rect join(const Rect& a, const Rect& b) {
  return {std::min(a.xmin, b.xmin), std::max(a.xmax, b.xmax), std::min(a.ymin, b.ymin),
          std::max(a.ymax, b.ymax)};
}

// Shell-quotes a path for std::system.
std::string quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

double max_normal_force(const FrameData& f) {
  double m = 0;
  if (f.contacts == nullptr) return m;
  if (vtkDataArray* a = f.contacts->GetCellData()->GetArray("normal_force"))
    for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i) m = std::max(m, a->GetComponent(i, 0));
  return m;
}

}  // namespace

std::vector<fs::path> render_animation(const fs::path& run_dir, const fs::path& out_dir,
                                       const AnimationOptions& o) {
  const std::vector<SeriesEntry> entries = read_series(run_dir);
  const int n = static_cast<int>(entries.size());
  if (n == 0) throw std::runtime_error(run_dir.string() + "/series.pvd lists no frame");
  auto entry = [&](int k, const char* name) {
    const int e = k < 0 ? n + k : k;
    if (e < 0 || e >= n)
      throw std::invalid_argument("render_animation: AnimationOptions::" + std::string(name) + " = " +
                                  std::to_string(k) + ", but " + run_dir.string() + "/series.pvd lists " +
                                  std::to_string(n) + " frames; expected -" + std::to_string(n) + " .. " +
                                  std::to_string(n - 1));
    return e;
  };
  const int first = entry(o.first, "first"), last = entry(o.last, "last");
  if (o.every < 1)
    throw std::invalid_argument("render_animation: AnimationOptions::every = " + std::to_string(o.every) +
                                "; expected at least 1");
  const int every = o.every;
  std::vector<int> picked;
  for (int i = first; i <= last; i += every) picked.push_back(i);
  if (picked.empty()) return {};

  fs::path dir = run_dir;
  if (dir.filename().empty()) dir = dir.parent_path();
  const std::string series = fs::weakly_canonical(dir).filename().string();

  // Fix what must not change from frame to frame.
  FigureOptions fo = o.figure;
  const bool need_view = !(fo.view && !fo.view->empty());
  const bool need_range = o.kind == AnimationOptions::Kind::Field && !fo.range;
  const bool need_force = o.kind == AnimationOptions::Kind::ForceChains && !(fo.force_reference > 0);
  if (need_view || need_range || need_force) {
    std::vector<int> sample;
    const int k = std::min<int>(8, static_cast<int>(picked.size()));
    for (int s = 0; s < k; ++s)
      sample.push_back(picked[static_cast<std::size_t>(
          k == 1 ? 0 : std::lround(static_cast<double>(s) * (picked.size() - 1) / (k - 1)))]);
    std::optional<Rect> view;
    double lo = 1e300, hi = -1e300, f_max = 0;
    for (int i : sample) {
      const FrameData f = load_frame(entries[static_cast<std::size_t>(i)], series);
      if (need_view && (i == sample.front() || i == sample.back())) {
        const Rect r = default_view(f, fo.padding_d);
        view = view ? join(*view, r) : r;
      }
      if (need_range)
        for (double v : particle_values(f, o.field)) {
          if (!std::isfinite(v) || (fo.log_scale && v <= 0)) continue;
          lo = std::min(lo, v);
          hi = std::max(hi, v);
        }
      if (need_force) f_max = std::max(f_max, max_normal_force(f));
    }
    if (need_view) fo.view = view;
    if (need_range && lo <= hi) fo.range = std::make_pair(lo, hi);
    if (need_force && f_max > 0) fo.force_reference = f_max;
  }

  fs::create_directories(out_dir);
  std::vector<fs::path> written;
  int count = 0;
  for (int i : picked) {
    const FrameData f = load_frame(entries[static_cast<std::size_t>(i)], series);
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06d.png", count++);
    const fs::path png = out_dir / name;
    switch (o.kind) {
      case AnimationOptions::Kind::Layers: render_layers(f, fo, png); break;
      case AnimationOptions::Kind::Field: render_field(f, o.field, fo, png); break;
      case AnimationOptions::Kind::ForceChains: render_force_chains(f, fo, png); break;
    }
    written.push_back(png);
  }
  return written;
}

bool ffmpeg_available() {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return false;
  std::stringstream dirs(path);
  std::string d;
  while (std::getline(dirs, d, ':')) {
    if (d.empty()) continue;
    const fs::path exe = fs::path(d) / "ffmpeg";
    std::error_code ec;
    if (fs::is_regular_file(exe, ec) &&
        (fs::status(exe, ec).permissions() & fs::perms::owner_exec) != fs::perms::none)
      return true;
  }
  return false;
}

bool encode_mp4(const fs::path& frames_dir, const fs::path& mp4, double fps) {
  if (!ffmpeg_available()) return false;
  if (mp4.has_parent_path()) fs::create_directories(mp4.parent_path());
  char rate[32];
  std::snprintf(rate, sizeof rate, "%g", fps > 0 ? fps : 25.0);
  const std::string input = quoted((frames_dir / "frame_%06d.png").string());
  const std::string common = "ffmpeg -nostdin -y -loglevel error -framerate " + std::string(rate) +
                             " -i " + input + " -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' -pix_fmt yuv420p ";
  // H.264 if this ffmpeg has libx264 (Debian's does), else MPEG-4 part 2.
  int rc = std::system((common + "-c:v libx264 -crf 18 " + quoted(mp4.string())).c_str());
  if (rc != 0) rc = std::system((common + "-c:v mpeg4 -q:v 3 " + quoted(mp4.string())).c_str());
  if (rc != 0 || !fs::exists(mp4) || fs::file_size(mp4) == 0)
    throw std::runtime_error("ffmpeg could not encode " + mp4.string());
  return true;
}

}  // namespace polygran::vis
