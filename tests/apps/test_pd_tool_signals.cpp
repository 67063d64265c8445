// SIGTERM or SIGINT to `pd-tool batch` or `series` mid-run (issue 12, item 4):
// the process exits 128 + signal with one line on stderr, every output it
// finished is complete and equal to what `pd-tool diagrams` writes, and no
// temporary file is left; series leaves the old output file untouched.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <functional>
#include <thread>

#include "pd_tool_fixture.hpp"

extern char** environ;

namespace forcenet::testing {
namespace {

namespace fs = std::filesystem;

class PdToolSignals : public PdToolTest {
protected:
  // Starts pd-tool with `args`, stdout and stderr to files in dir_.
  pid_t start(const std::vector<std::string>& args) {
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    write("stdin.txt", "");  // an empty standard input of its own
    posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, path("stdin.txt").c_str(), O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, path("stdout.txt").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, path("stderr.txt").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    std::vector<std::string> all{pd_tool_path()};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = -1;
    EXPECT_EQ(posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ), 0);
    posix_spawn_file_actions_destroy(&actions);
    return pid;
  }

  // Waits (at most a minute) until `ready` holds, then sends `signal`.
  static int interrupt_when(pid_t pid, int signal, const std::function<bool()>& ready) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(1);
    int status = 0;
    while (!ready()) {
      if (::waitpid(pid, &status, WNOHANG) == pid) return -1;  // finished before the signal: no test
      if (std::chrono::steady_clock::now() > deadline) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    ::kill(pid, signal);
    ::waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 1000 + WTERMSIG(status);
  }

  static std::size_t count_files(const fs::path& dir, const std::string& fragment) {
    std::size_t n = 0;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec))
      if (e.path().filename().string().find(fragment) != std::string::npos) ++n;
    return n;
  }

  // Sixty copies of the shipped 2D packing (2000 disks each).
  void copies(const fs::path& where, std::size_t n) {
    fs::create_directories(where);
    const fs::path packing = fs::path(FORCENET_SOURCE_DIR) / "examples" / "packing2d-rho085.contacts";
    for (std::size_t k = 0; k < n; ++k) fs::copy_file(packing, where / ("s" + std::to_string(k) + ".contacts"));
  }

  static void expect_one_line(const std::string& err, const std::string& fragment) {
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_NE(err.find(fragment), std::string::npos) << err;
  }
};

TEST_F(PdToolSignals, BatchStopsCleanlyOnSigterm) {
  constexpr std::size_t kFiles = 60;
  copies(dir_ / "in", kFiles);
  const auto expected = tool("diagrams " + shell_quote((dir_ / "in" / "s0.contacts").string()));
  ASSERT_EQ(expected.exit_code, 0) << expected.err;
  const fs::path out = dir_ / "out";
  const pid_t pid = start({"batch", (dir_ / "in").string(), "-o", out.string(), "-j", "1"});
  const int code = interrupt_when(pid, SIGTERM, [&] { return count_files(out, ".json") >= 3; });
  ASSERT_NE(code, -1) << "batch finished before the signal";
  EXPECT_EQ(code, 128 + SIGTERM);
  expect_one_line(read_text(path("stderr.txt")), "batch: interrupted by SIGTERM");
  std::size_t outputs = 0;
  for (const auto& e : fs::directory_iterator(out)) {
    EXPECT_EQ(e.path().extension(), ".json") << e.path();  // no temporary left
    EXPECT_EQ(read_text(e.path()), expected.out) << e.path();
    ++outputs;
  }
  EXPECT_GE(outputs, 3u);
  EXPECT_LT(outputs, kFiles);
}

TEST_F(PdToolSignals, SeriesStopsOnSigintAndKeepsTheOldFile) {
  copies(dir_ / "run", 60);
  const auto csv = write("series.csv", "the old file\n");
  const pid_t pid = start({"series", (dir_ / "run").string(), "-o", csv, "-j", "1"});
  // The run is under way once its temporary exists beside series.csv.
  const int code = interrupt_when(pid, SIGINT, [&] { return count_files(dir_, ".tmp.") > 0; });
  ASSERT_NE(code, -1) << "series finished before the signal";
  EXPECT_EQ(code, 128 + SIGINT);
  expect_one_line(read_text(path("stderr.txt")), "series: interrupted by SIGINT");
  EXPECT_EQ(read_text(csv), "the old file\n");
  EXPECT_EQ(count_files(dir_, ".tmp."), 0u);
}

}  // namespace
}  // namespace forcenet::testing
