// A folder for one test's files under the temporary directory, named after
// the test's own name and the process (ctest runs tests side by side, and
// two build trees may run theirs at once), emptied when made. It is removed
// when its scope ends with the test passing so far, and kept, named on
// stderr, when the test has failed, so that a failure's files can be looked
// at. Declare it before the runs that write into it: they close their files
// first.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>

namespace polygran::testing {

class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name)
      : path_(std::filesystem::temp_directory_path() / ("polygran_" + name + "_" + std::to_string(getpid()))) {
    std::filesystem::remove_all(path_);
  }
  ~ScratchDir() {
    if (::testing::Test::HasFailure()) {
      std::fprintf(stderr, "the failed test's files are kept in %s\n", path_.c_str());
      return;
    }
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace polygran::testing
