// End to end: pd-tool writes only what it owns (issue 12, item 0). Every case
// runs against devices made with mknod inside a scratch folder, never against
// the system's own /dev.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <sys/sysmacros.h>

#include <algorithm>
#include <cstring>

#include "pd_tool_fixture.hpp"

namespace forcenet::testing {
namespace {

namespace fs = std::filesystem;
const std::string kTool = pd_tool_path();

class OutputTargets : public PdToolTest {
protected:
  void SetUp() override {
    PdToolTest::SetUp();
    fs::permissions(dir_, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                              fs::perms::others_read | fs::perms::others_exec);
    input_ = write("square.contacts", "# dim 2\n10 20 1.0\n20 30 2.0\n30 40 3.0\n40 10 4.0\n");
    fs::permissions(input_, fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read |
                                fs::perms::others_read);
    const auto r = tool("diagrams " + shell_quote(input_));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    expected_ = r.out;
  }
  void TearDown() override {
    std::error_code ec;
    fs::permissions(dir_, fs::perms::owner_all, fs::perm_options::add, ec);
    PdToolTest::TearDown();
  }
  CommandResult diagrams_to(const fs::path& out) {
    return tool("diagrams " + shell_quote(input_) + " -o " + shell_quote(out.string()));
  }
  void make_char_device(const fs::path& p, unsigned maj, unsigned min) {
    ASSERT_EQ(::mknod(p.c_str(), S_IFCHR | 0666, ::makedev(maj, min)), 0) << p << ": " << std::strerror(errno);
  }
  static bool is_char_device(const fs::path& p) {
    struct stat st {};
    return ::lstat(p.c_str(), &st) == 0 && S_ISCHR(st.st_mode);
  }
  // The names in a directory that look like a leftover temporary file.
  static std::vector<std::string> temporaries(const fs::path& d) {
    std::vector<std::string> found;
    for (const auto& e : fs::directory_iterator(d))
      if (e.path().filename().string().find(".tmp") != std::string::npos) found.push_back(e.path().string());
    return found;
  }
  static int lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

  std::string input_;
  std::string expected_;
};

TEST_F(OutputTargets, NullDevice) {
  make_char_device(dir_ / "null", 1, 3);
  const auto r = diagrams_to(dir_ / "null");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(is_char_device(dir_ / "null")) << "the device was replaced";
  EXPECT_TRUE(temporaries(dir_).empty());
}

TEST_F(OutputTargets, FullDevice) {
  make_char_device(dir_ / "full", 1, 7);
  const auto r = diagrams_to(dir_ / "full");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "pd-tool: " + (dir_ / "full").string() + ": write failed: No space left on device\n");
  EXPECT_TRUE(is_char_device(dir_ / "full")) << "the device was replaced";
  EXPECT_TRUE(temporaries(dir_).empty());
}

TEST_F(OutputTargets, FifoWithAReader) {
  const auto fifo = dir_ / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const auto got = dir_ / "got.json";
  const auto r = run_command("cat " + shell_quote(fifo.string()) + " > " + shell_quote(got.string()) + " & " +
                             shell_quote(kTool) + " diagrams " + shell_quote(input_) + " -o " +
                             shell_quote(fifo.string()) + "; rc=$?; wait; exit $rc");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_text(got), expected_);
  struct stat st {};
  ASSERT_EQ(::lstat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
}

TEST_F(OutputTargets, SymlinkToAFile) {
  fs::create_directories(dir_ / "real");
  std::ofstream(dir_ / "real" / "d.json") << "old\n";
  fs::create_symlink("real/d.json", dir_ / "link.json");
  const auto r = diagrams_to(dir_ / "link.json");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(dir_ / "link.json")) << "the link was replaced";
  EXPECT_EQ(read_text(dir_ / "real" / "d.json"), expected_);
  EXPECT_TRUE(temporaries(dir_ / "real").empty());
}

TEST_F(OutputTargets, DanglingSymlink) {
  fs::create_directories(dir_ / "real");
  fs::create_symlink("real/new.json", dir_ / "dangling.json");
  const auto r = diagrams_to(dir_ / "dangling.json");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(dir_ / "dangling.json"));
  EXPECT_EQ(read_text(dir_ / "real" / "new.json"), expected_);
}

TEST_F(OutputTargets, SymlinkToAFullDevice) {
  make_char_device(dir_ / "full", 1, 7);
  fs::create_symlink("full", dir_ / "out.json");
  const auto r = diagrams_to(dir_ / "out.json");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_TRUE(fs::is_symlink(dir_ / "out.json"));
  EXPECT_TRUE(is_char_device(dir_ / "full"));
}

TEST_F(OutputTargets, Directory) {
  fs::create_directories(dir_ / "out");
  const auto r = diagrams_to(dir_ / "out");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.rfind("pd-tool: " + (dir_ / "out").string() + ": is a directory", 0), 0u) << r.err;
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_TRUE(fs::is_directory(dir_ / "out"));
  EXPECT_TRUE(fs::is_empty(dir_ / "out"));
}

TEST_F(OutputTargets, ReadOnlyDirectory) {
  // As root, permissions do not stop a write: run pd-tool as nobody then.
  fs::create_directories(dir_ / "ro");
  std::ofstream(dir_ / "ro" / "d.json") << "old\n";
  fs::permissions(dir_ / "ro" / "d.json", fs::perms::all);
  fs::permissions(dir_ / "ro", fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                                  fs::perms::group_exec | fs::perms::others_read | fs::perms::others_exec);
  const std::string as_user = ::geteuid() == 0 ? "setpriv --reuid=65534 --regid=65534 --clear-groups " : "";
  const auto r = run_command(as_user + shell_quote(kTool) + " diagrams " + shell_quote(input_) + " -o " +
                             shell_quote((dir_ / "ro" / "d.json").string()));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err, "pd-tool: " + (dir_ / "ro" / "d.json").string() + ": cannot write: Permission denied\n");
  EXPECT_EQ(read_text(dir_ / "ro" / "d.json"), "old\n");
  EXPECT_TRUE(temporaries(dir_ / "ro").empty());
}

TEST_F(OutputTargets, StandardOutputOnAFullDevice) {
  make_char_device(dir_ / "full", 1, 7);
  for (const std::string command : {"diagrams", "summary", "betti"}) {
    const auto r = run_command("(" + shell_quote(kTool) + " " + command + " " + shell_quote(input_) + " > " +
                               shell_quote((dir_ / "full").string()) + ")");
    EXPECT_EQ(r.exit_code, 1) << command;
    EXPECT_EQ(r.err, "pd-tool: standard output: write failed: No space left on device\n") << command;
  }
  EXPECT_TRUE(is_char_device(dir_ / "full"));
}

TEST_F(OutputTargets, DevStdoutWritesThroughTheDescriptor) {
  const auto log = dir_ / "log.json";
  std::ofstream(log) << "kept\n";
  const auto r = run_command("(" + shell_quote(kTool) + " diagrams " + shell_quote(input_) + " -o /dev/stdout >> " +
                             shell_quote(log.string()) + ")");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_text(log), "kept\n" + expected_);  // appended, as the shell's >> asks
}

}  // namespace
}  // namespace forcenet::testing
