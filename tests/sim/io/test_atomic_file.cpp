// Files that appear whole or not at all (io/atomic_file.h).
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "io/atomic_file.h"

namespace polygran {
namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class AtomicFile : public ::testing::TestWithParam<bool> {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() / ("polygran_atomic_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }
  fs::path dir;
};

TEST_P(AtomicFile, ANewVersionReplacesTheOldAndLeavesNoTemporaryFile) {
  const bool durable = GetParam();
  const fs::path path = dir / "a.txt";
  write_file_atomically(path, "first", durable);
  write_file_atomically(path, "second", durable);
  EXPECT_EQ(read_text(path), "second");
  EXPECT_FALSE(fs::exists(temporary_path(path)));
  int files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1);
}

TEST_P(AtomicFile, AFileThatCannotBeWrittenIsAnErrorNamingIt) {
  const fs::path path = dir / "missing" / "b.txt";
  try {
    write_file_atomically(path, "x", GetParam());
    FAIL() << "no error for a folder that does not exist";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(temporary_path(path).string()), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(path));
}

TEST_P(AtomicFile, AFailedRenameKeepsThePreviousVersionAndRemovesTheTemporaryFile) {
  // The target is a non-empty folder: the rename over it fails.
  const fs::path path = dir / "c";
  fs::create_directories(path / "inside");
  EXPECT_THROW(write_file_atomically(path, "x", GetParam()), std::runtime_error);
  EXPECT_TRUE(fs::is_directory(path / "inside"));
  EXPECT_FALSE(fs::exists(temporary_path(path)));
}

INSTANTIATE_TEST_SUITE_P(Modes, AtomicFile, ::testing::Bool(),
                         [](const ::testing::TestParamInfo<bool>& i) {
                           return i.param ? std::string("Durable") : std::string("Plain");
                         });

}  // namespace
}  // namespace polygran
