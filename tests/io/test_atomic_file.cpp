// write_file_atomically: all or nothing under the final name.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <cstring>
#include <sstream>
#include <thread>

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


// ---- What the target is (issue 12, item 0). Devices are made with mknod in
// a scratch folder: a test never touches the system's own /dev.

namespace fs = std::filesystem;

void make_char_device(const fs::path& p, unsigned major_number, unsigned minor_number) {
  ASSERT_EQ(::mknod(p.c_str(), S_IFCHR | 0666, ::makedev(major_number, minor_number)), 0)
      << p << ": " << std::strerror(errno) << " (mknod needs root or CAP_MKNOD)";
}

bool is_char_device(const fs::path& p) {
  struct stat st {};
  return ::lstat(p.c_str(), &st) == 0 && S_ISCHR(st.st_mode);
}

std::size_t entries(const fs::path& dir) {
  return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}));
}

TEST(OutputTargets, ANullDeviceIsWrittenInPlaceAndStaysADevice) {
  const auto dir = fresh_dir("target-null");
  make_char_device(dir / "null", 1, 3);
  write_file_atomically(dir / "null", [](std::ostream& out) { out << std::string(200000, 'x'); });
  EXPECT_TRUE(is_char_device(dir / "null"));
  EXPECT_EQ(entries(dir), 1u);  // no temporary left beside it
  fs::remove_all(dir);
}

TEST(OutputTargets, AFullDeviceFailsWithENOSPCAndStaysADevice) {
  const auto dir = fresh_dir("target-full");
  make_char_device(dir / "full", 1, 7);
  try {
    write_file_atomically(dir / "full", [](std::ostream& out) { out << "some output\n"; });
    ADD_FAILURE() << "writing to a full device succeeded";
  } catch (const InputError& e) {
    ADD_FAILURE() << "a failed write is not bad input: " << e.what();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), (dir / "full").string() + ": write failed: No space left on device");
  }
  EXPECT_TRUE(is_char_device(dir / "full"));
  EXPECT_EQ(entries(dir), 1u);
  fs::remove_all(dir);
}

TEST(OutputTargets, AFifoWithAReaderGetsTheWholeContent) {
  const auto dir = fresh_dir("target-fifo");
  ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0600), 0);
  const std::string content(300000, 'y');  // more than a pipe buffer
  std::string received;
  std::thread reader([&] { received = slurp(dir / "fifo"); });
  write_file_atomically(dir / "fifo", [&](std::ostream& out) { out << content; });
  reader.join();
  EXPECT_EQ(received, content);
  struct stat st {};
  ASSERT_EQ(::lstat((dir / "fifo").c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
  EXPECT_EQ(entries(dir), 1u);
  fs::remove_all(dir);
}

TEST(OutputTargets, ASymlinkIsFollowedAndItsTargetReplacedAtomically) {
  const auto dir = fresh_dir("target-link");
  fs::create_directories(dir / "real");
  write_file_atomically(dir / "real" / "data.json", [](std::ostream& out) { out << "old\n"; });
  fs::create_symlink("real/data.json", dir / "link.json");
  fs::create_symlink("link.json", dir / "link2.json");  // a chain
  write_file_atomically(dir / "link2.json", [](std::ostream& out) { out << "new\n"; });
  EXPECT_TRUE(fs::is_symlink(dir / "link.json"));
  EXPECT_TRUE(fs::is_symlink(dir / "link2.json"));
  EXPECT_EQ(slurp(dir / "real" / "data.json"), "new\n");
  EXPECT_EQ(entries(dir), 3u);
  EXPECT_EQ(entries(dir / "real"), 1u);  // the temporary lived beside the target, and is gone
  // A failure leaves the target's old content.
  EXPECT_THROW(write_file_atomically(dir / "link.json",
                                     [](std::ostream& out) {
                                       out << "half";
                                       throw Error("stop");
                                     }),
               Error);
  EXPECT_EQ(slurp(dir / "real" / "data.json"), "new\n");
  EXPECT_EQ(entries(dir / "real"), 1u);
  fs::remove_all(dir);
}

TEST(OutputTargets, ADanglingSymlinkCreatesItsTarget) {
  const auto dir = fresh_dir("target-dangling");
  fs::create_directories(dir / "sub");
  fs::create_symlink("sub/made.txt", dir / "dangling");
  write_file_atomically(dir / "dangling", [](std::ostream& out) { out << "made\n"; });
  EXPECT_TRUE(fs::is_symlink(dir / "dangling"));
  EXPECT_EQ(slurp(dir / "sub" / "made.txt"), "made\n");
  fs::remove_all(dir);
}

TEST(OutputTargets, ASymlinkLoopIsRefused) {
  const auto dir = fresh_dir("target-loop");
  fs::create_symlink("b", dir / "a");
  fs::create_symlink("a", dir / "b");
  EXPECT_THROW(write_file_atomically(dir / "a", [](std::ostream& out) { out << "x"; }), InputError);
  EXPECT_TRUE(fs::is_symlink(dir / "a"));
  fs::remove_all(dir);
}

TEST(OutputTargets, ADirectoryIsRefusedInOneLine) {
  const auto dir = fresh_dir("target-dir");
  fs::create_directories(dir / "out");
  try {
    write_file_atomically(dir / "out", [](std::ostream& out) { out << "x"; });
    ADD_FAILURE() << "writing over a directory succeeded";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind((dir / "out").string() + ": is a directory", 0), 0u) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos);
  }
  EXPECT_TRUE(fs::is_directory(dir / "out"));
  EXPECT_EQ(entries(dir / "out"), 0u);
  fs::remove_all(dir);
}

TEST(OutputTargets, AReadOnlyDirectoryIsAnErrorAndTheOldFileStays) {
  // Root ignores directory permissions, so the write runs in a child that
  // has dropped to an unprivileged user.
  const auto dir = fresh_dir("target-readonly");
  fs::permissions(dir, fs::perms::owner_all | fs::perms::group_all | fs::perms::others_all);
  write_file_atomically(dir / "old.txt", [](std::ostream& out) { out << "old\n"; });
  fs::permissions(dir / "old.txt", fs::perms::all);
  fs::permissions(dir, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                           fs::perms::group_exec | fs::perms::others_read | fs::perms::others_exec);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    if (::geteuid() == 0 && (::setgid(65534) != 0 || ::setuid(65534) != 0)) ::_exit(3);
    try {
      write_file_atomically(dir / "old.txt", [](std::ostream& out) { out << "new\n"; });
    } catch (const InputError& e) {
      const std::string what = e.what();
      ::_exit(what.rfind((dir / "old.txt").string() + ": cannot write: Permission denied", 0) == 0 ? 0 : 4);
    } catch (...) {
      ::_exit(5);
    }
    ::_exit(6);  // the write succeeded
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "3: could not drop privileges, 4: wrong message, 5: wrong exception, 6: no error";
  EXPECT_EQ(slurp(dir / "old.txt"), "old\n");
  EXPECT_EQ(entries(dir), 1u);
  fs::permissions(dir, fs::perms::owner_all);
  fs::remove_all(dir);
}

TEST(OutputTargets, AReplacedFileKeepsItsPermissions) {
  const auto dir = fresh_dir("target-mode");
  write_file_atomically(dir / "f", [](std::ostream& out) { out << "1"; });
  fs::permissions(dir / "f", fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  write_file_atomically(dir / "f", [](std::ostream& out) { out << "2"; });
  EXPECT_EQ(fs::status(dir / "f").permissions(),
            fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  fs::remove_all(dir);
}

TEST(OutputTargets, InstallFileMovesOrCopiesByTheSameRules) {
  const auto dir = fresh_dir("target-install");
  auto temp_with = [&](const std::string& text) {
    const auto t = dir / ".made.tmp";
    std::ofstream(t) << text;
    return t;
  };
  install_file(temp_with("plain"), dir / "plain.txt");
  EXPECT_EQ(slurp(dir / "plain.txt"), "plain");
  fs::create_directories(dir / "elsewhere");
  fs::create_symlink("elsewhere/real.txt", dir / "link.txt");
  install_file(temp_with("linked"), dir / "link.txt");
  EXPECT_TRUE(fs::is_symlink(dir / "link.txt"));
  EXPECT_EQ(slurp(dir / "elsewhere" / "real.txt"), "linked");
  make_char_device(dir / "null", 1, 3);
  install_file(temp_with("gone"), dir / "null");
  EXPECT_TRUE(is_char_device(dir / "null"));
  make_char_device(dir / "full", 1, 7);
  EXPECT_THROW(install_file(temp_with("no room"), dir / "full"), Error);
  EXPECT_TRUE(is_char_device(dir / "full"));
  EXPECT_FALSE(fs::exists(dir / ".made.tmp"));
  fs::remove_all(dir);
}

TEST(OutputTargets, StandardOutputOnAFullDeviceIsAnError) {
  const auto dir = fresh_dir("target-stdout");
  make_char_device(dir / "full", 1, 7);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int fd = ::open((dir / "full").c_str(), O_WRONLY);
    if (fd < 0 || ::dup2(fd, 1) < 0) ::_exit(3);
    try {
      write_standard_output([](std::ostream& out) { out << "lost\n"; });
    } catch (const Error& e) {
      ::_exit(std::string(e.what()) == "standard output: write failed: No space left on device" ? 0 : 4);
    }
    ::_exit(5);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "3: set-up, 4: wrong message, 5: no error";
  fs::remove_all(dir);
}

TEST(OutputTargets, DevFdNamesOurOwnDescriptor) {
  const auto dir = fresh_dir("target-devfd");
  const int fd = ::open((dir / "log").c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::write(fd, "first\n", 6), 6);
  write_file_atomically("/dev/fd/" + std::to_string(fd), [](std::ostream& out) { out << "second\n"; });
  write_file_atomically("/proc/self/fd/" + std::to_string(fd), [](std::ostream& out) { out << "third\n"; });
  ::close(fd);
  EXPECT_EQ(slurp(dir / "log"), "first\nsecond\nthird\n");  // appended through the descriptor, not replaced
  fs::remove_all(dir);
}

}  // namespace
}  // namespace forcenet::io
