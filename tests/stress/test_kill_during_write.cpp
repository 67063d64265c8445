// Atomic outputs under SIGKILL (issue 6, item 5): pd-tool is killed while it
// writes a large output; the previous file under the final name must be intact
// and nothing partial may appear under that name. The partial content lives
// only in the temporary file `.NAME.tmp.PID.N` beside the target, which a
// SIGKILL leaves behind (docs/reliability.md says what to do with it).
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "run_command.hpp"

namespace forcenet::testing {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> temporaries(const fs::path& dir, const std::string& name) {
  std::vector<fs::path> out;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.path().filename().string().rfind("." + name + ".tmp.", 0) == 0) out.push_back(entry.path());
  return out;
}

TEST(KillDuringWrite, PreviousOutputSurvivesAndNoPartialFileTakesItsName) {
  const auto dir = scratch_dir("kill-during-write");
  const auto target = dir / "betti.csv";
  const std::string previous = "threshold,B0,B1\n0,1,2\n";
  std::ofstream(target, std::ios::binary) << previous;
  const std::string input = std::string(FORCENET_TEST_DATA_DIR) + "/small2d.contacts";

  // 2 * 10^6 rows: tens of MB, which takes long enough to be caught mid-write.
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::execl(PD_TOOL, PD_TOOL, "betti", input.c_str(), "-t", "0:20:0.00001", "-o", target.c_str(),
            static_cast<char*>(nullptr));
    ::_exit(127);
  }

  // Wait for the temporary file to hold some bytes, then kill at once.
  bool killed_mid_write = false;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (std::chrono::steady_clock::now() < deadline) {
    int status = 0;
    if (::waitpid(child, &status, WNOHANG) == child) break;  // finished first: the check below fails
    const auto temps = temporaries(dir, "betti.csv");
    std::error_code ec;
    if (!temps.empty() && fs::file_size(temps.front(), ec) > 0 && !ec) {
      ::kill(child, SIGKILL);
      ::waitpid(child, &status, 0);
      killed_mid_write = WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
      break;
    }
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  ASSERT_TRUE(killed_mid_write) << "pd-tool finished (or never started writing) before it could be killed";

  EXPECT_EQ(read_text(target), previous);
  // The directory holds the old output and the leftover temporary, nothing else.
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename().string());
  EXPECT_EQ(names.size(), 2u);
  const auto temps = temporaries(dir, "betti.csv");
  ASSERT_EQ(temps.size(), 1u);
  const std::string partial = read_text(temps.front());
  EXPECT_EQ(partial.rfind("threshold,B0,B1\n", 0), 0u);
  EXPECT_LT(partial.size(), 2000001u * 6u);  // far from the whole output

  // A later run replaces the target whole and leaves the old temporary alone.
  const auto r = run_command(std::string(PD_TOOL) + " betti " + shell_quote(input) + " -t 0:1:0.5 -o " +
                             shell_quote(target.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string fresh = read_text(target);
  EXPECT_EQ(fresh.rfind("threshold,B0,B1\n0,", 0), 0u) << fresh;
  EXPECT_EQ(std::count(fresh.begin(), fresh.end(), '\n'), 4);
  EXPECT_EQ(temporaries(dir, "betti.csv").size(), 1u);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace forcenet::testing
