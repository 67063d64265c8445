// write_file_atomically: all or nothing under the final name.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "forcenet/error.hpp"
#include "forcenet/io/atomic_file.hpp"

namespace forcenet::io {
namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::filesystem::path fresh_dir(const char* name) {
  auto dir = std::filesystem::temp_directory_path() / ("forcenet-test-" + std::string(name) + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

TEST(AtomicFile, WritesTheWholeFile) {
  const auto dir = fresh_dir("atomic-ok");
  write_file_atomically(dir / "out.txt", [](std::ostream& out) { out << "hello\n"; });
  EXPECT_EQ(slurp(dir / "out.txt"), "hello\n");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 1);
  std::filesystem::remove_all(dir);
}

TEST(AtomicFile, AFailureLeavesThePreviousFileAndNoTemporary) {
  const auto dir = fresh_dir("atomic-fail");
  write_file_atomically(dir / "out.txt", [](std::ostream& out) { out << "old\n"; });
  EXPECT_THROW(write_file_atomically(dir / "out.txt",
                                     [](std::ostream& out) {
                                       out << "half of the new";
                                       throw Error("failed half way");
                                     }),
               Error);
  EXPECT_EQ(slurp(dir / "out.txt"), "old\n");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 1);
  std::filesystem::remove_all(dir);
}

TEST(AtomicFile, AMissingDirectoryIsAnError) {
  EXPECT_THROW(write_file_atomically("/nonexistent-dir-forcenet/out.txt", [](std::ostream& out) { out << "x"; }),
               Error);
}

}  // namespace
}  // namespace forcenet::io
