// Animations: PNG frames of a whole run from its series.pvd, and an mp4 made
// from them with Debian's ffmpeg when it is installed (optional).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "vis/figure.h"

namespace polygran::vis {

struct AnimationOptions {
  enum class Kind { Layers, Field, ForceChains };
  Kind kind = Kind::Layers;
  std::string field = "speed";  // for Kind::Field: any cell array (see render_field)
  int first = 0;                // series.pvd entries first..last (negative: from the end)
  int last = -1;
  int every = 1;                // every n-th entry
  // Options of every frame. The view is fixed for the whole run (default:
  // the default views of the first and the last frame, joined), and so are
  // the colour range of a field and the force of the widest chain (default:
  // over up to 8 frames spread over the run), so that frames compare.
  FigureOptions figure;
};

// Renders the frames into out_dir/frame_000000.png, frame_000001.png, ...
// (numbered consecutively, whatever the frame numbers of the run) and returns
// their paths. Throws std::runtime_error if the run cannot be read.
std::vector<std::filesystem::path> render_animation(const std::filesystem::path& run_dir,
                                                    const std::filesystem::path& out_dir,
                                                    const AnimationOptions& options = {});

// Whether an ffmpeg executable is on PATH.
bool ffmpeg_available();

// Encodes frames_dir/frame_%06d.png as H.264 (yuv420p, even size) into mp4
// at fps frames per second with ffmpeg. Returns false, doing nothing, if
// ffmpeg is not installed; throws std::runtime_error if it fails.
bool encode_mp4(const std::filesystem::path& frames_dir, const std::filesystem::path& mp4,
                double fps = 25);

}  // namespace polygran::vis
