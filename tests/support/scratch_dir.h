// A folder for one test's files under the temporary directory, named
// polygran_<name>_<pid> (ctest runs tests side by side, and two build trees
// may run theirs at once), emptied when made. It is removed when its scope
// ends with the test passing so far, and kept, named on stderr, when the test
// has failed or its scope ends by an exception (which gtest records as a
// failure only after the unwinding), so that a failure's files can be looked
// at. Declare it in the test itself, so that it outlives the test's
// assertions, and before the runs that write into it (they close their files
// first).
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <utility>

namespace polygran::testing {

class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name)
      : path_(std::filesystem::temp_directory_path() / ("polygran_" + name + "_" + std::to_string(getpid()))) {
    std::filesystem::remove_all(path_);
  }
  ~ScratchDir() {
    if (::testing::Test::HasFailure() || std::uncaught_exceptions() > 0) {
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

// The same for a test program that keeps all its tests' folders under one
// folder per process, `root`: removed when every test of the process passed,
// kept and named on stderr when one failed. Register it with
// ::testing::AddGlobalTestEnvironment.
class RemoveScratchRootOnSuccess : public ::testing::Environment {
 public:
  explicit RemoveScratchRootOnSuccess(std::filesystem::path root) : root_(std::move(root)) {}
  void TearDown() override {
    if (!std::filesystem::exists(root_)) return;
    if (!::testing::UnitTest::GetInstance()->Passed()) {
      std::fprintf(stderr, "the failed tests' files are kept in %s\n", root_.c_str());
      return;
    }
    std::error_code ec;
    std::filesystem::remove_all(root_, ec);
  }

 private:
  std::filesystem::path root_;
};

}  // namespace polygran::testing
