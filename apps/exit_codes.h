// The exit codes of polygran (README.md, "Using it") and the error of a
// request that cannot be met for its input (a frame that does not exist, a
// figure a run cannot have): a usage error like a bad command line.
#pragma once

#include <stdexcept>
#include <string>

namespace polygran::app {

enum ExitCode : int {
  kSuccess = 0,            // also --help
  kFailed = 1,             // any other error: a file that cannot be written, ...
  kUsage = 2,              // the command line or its input: CLI11's errors, a configuration, a frame
  kBadCheckpoint = 3,      // a checkpoint that cannot be read
  kSimulationStopped = 4,  // the simulation stopped (a blown-up step, an overlap too deep, ...)
  kInterrupted = 130,      // SIGINT / SIGTERM: a checkpoint was written; resume continues
};

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// SIGINT or SIGTERM after the simulation itself finished (its checkpoint is
// written): what was being done when it came.
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The index of frame `requested` of a series of `count` frames, counted from
// the end when negative (-1: the last); a UsageError naming `where` if there
// is no such frame.
inline int frame_index(const std::string& where, int requested, int count) {
  const int index = requested < 0 ? count + requested : requested;
  if (index < 0 || index >= count)
    throw UsageError(where + ": frame " + std::to_string(requested) + " does not exist; the series has " +
                     std::to_string(count) + " frames (0.." + std::to_string(count - 1) + ", or -1 for the last)");
  return index;
}

}  // namespace polygran::app
