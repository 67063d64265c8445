// compress-demo's record of why a run ended (OUT/progress.txt): finished,
// stopped by a signal (with the stage and step it reached), killed without
// warning (state = running, its pid left for dmesg); and the help and stage
// lines that say what they mean.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <thread>

#include "run_log.hpp"
#include "run_command.hpp"

extern char** environ;

namespace forcenet::testing {
namespace {

namespace fs = std::filesystem;

// "key = value" lines of progress.txt (comments skipped).
std::map<std::string, std::string> read_progress(const fs::path& file) {
  std::map<std::string, std::string> kv;
  std::istringstream in(read_text(file));
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto eq = line.find(" = ");
    if (eq != std::string::npos) kv[line.substr(0, eq)] = line.substr(eq + 3);
  }
  return kv;
}

// A compress-demo started in the background, its stderr in a file.
struct Background {
  pid_t pid = -1;
  fs::path err;
};

Background start(const std::string& args, const fs::path& dir) {
  Background b;
  b.err = dir / "stderr.txt";
  const std::string cmd = "exec " + std::string(COMPRESS_DEMO) + " " + args + " 2>" + shell_quote(b.err.string()) +
                          " >/dev/null </dev/null";
  const char* argv[] = {"/bin/sh", "-c", cmd.c_str(), nullptr};
  EXPECT_EQ(posix_spawn(&b.pid, "/bin/sh", nullptr, nullptr, const_cast<char**>(argv), environ), 0);
  return b;
}

// Waits until progress.txt says the run is inside a stage past the first one.
bool wait_until_running(const fs::path& progress, double seconds) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < until) {
    if (fs::exists(progress)) {
      const auto kv = read_progress(progress);
      if (kv.count("state") && kv.at("state") == "running" && kv.count("stage") && std::stoi(kv.at("stage")) >= 2)
        return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

const std::string kLong = "--preset 2d-hertz --size small --no-topology --rho-max 0.80 --relax-window 2000 "
                          "--progress-every 0.05 --out-dir ";

TEST(CompressDemoProgress, FinishedRunSaysSoWithItsLastStageAndStep) {
  const auto dir = scratch_dir("progress-finished");
  const auto r = run_command(std::string(COMPRESS_DEMO) +
                             " --preset 2d-hertz --size small --rho-max 0.56 --relax-window 2000 --out-dir " +
                             shell_quote((dir / "run").string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto kv = read_progress(dir / "run" / "progress.txt");
  EXPECT_EQ(kv.at("state"), "finished");
  EXPECT_EQ(kv.at("stage"), "3");
  // The step is the last stage's total_steps in stages.csv (column 12).
  std::istringstream table(read_text(dir / "run" / "stages.csv"));
  std::string line, last;
  while (std::getline(table, line)) last = line;
  std::istringstream cells(last);
  std::string cell;
  for (int k = 0; k < 12; ++k) std::getline(cells, cell, ',');
  EXPECT_EQ(kv.at("step"), cell);
  for (const char* key : {"pid", "started", "updated", "elapsed_seconds", "rho", "steps_per_second", "max_rss_kb"})
    EXPECT_EQ(kv.count(key), 1u) << key;
  fs::remove_all(dir);
}

TEST(CompressDemoProgress, SigtermIsRecordedWithStageAndStepThenKills) {
  const auto dir = scratch_dir("progress-sigterm");
  const Background b = start(kLong + shell_quote((dir / "run").string()), dir);
  ASSERT_TRUE(wait_until_running(dir / "run" / "progress.txt", 60)) << read_text(b.err);
  const auto before = read_progress(dir / "run" / "progress.txt");
  ASSERT_EQ(::kill(b.pid, SIGTERM), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(b.pid, &status, 0), b.pid);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM) << status;
  const auto kv = read_progress(dir / "run" / "progress.txt");
  EXPECT_EQ(kv.at("state").rfind("stopped by SIGTERM (signal 15) during: ", 0), 0u) << kv.at("state");
  EXPECT_GE(std::stoi(kv.at("stage")), std::stoi(before.at("stage")));
  EXPECT_GE(std::stoull(kv.at("step")), std::stoull(before.at("step")));
  EXPECT_EQ(kv.at("pid"), std::to_string(b.pid));
  EXPECT_NE(read_text(b.err).find("compress-demo: stopped by SIGTERM"), std::string::npos) << read_text(b.err);
  // The stages written so far are whole: a resume finishes the run.
  const auto resumed = run_command(std::string(COMPRESS_DEMO) + " " + kLong + shell_quote((dir / "run").string()) +
                                   " --resume");
  EXPECT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(read_progress(dir / "run" / "progress.txt").at("state"), "finished");
  fs::remove_all(dir);
}

TEST(CompressDemoProgress, KillWithoutWarningLeavesRunningWithThePid) {
  // What the OOM killer leaves: the last heartbeat, "running", and a pid that is gone.
  const auto dir = scratch_dir("progress-sigkill");
  const Background b = start(kLong + shell_quote((dir / "run").string()), dir);
  ASSERT_TRUE(wait_until_running(dir / "run" / "progress.txt", 60)) << read_text(b.err);
  ASSERT_EQ(::kill(b.pid, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(b.pid, &status, 0), b.pid);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
  const auto kv = read_progress(dir / "run" / "progress.txt");
  EXPECT_EQ(kv.at("state"), "running");
  EXPECT_EQ(kv.at("pid"), std::to_string(b.pid));
  EXPECT_GE(std::stoi(kv.at("stage")), 2);
  EXPECT_NE(kv.at("phase"), "");
  fs::remove_all(dir);
}

// While the refinement of rho_J runs its copies, the phase says so (the
// record's target_rho and rho are the copy's then, not the main run's).
TEST(CompressDemoProgress, PhaseNamesTheRefinementsSubStage) {
  EXPECT_EQ(compress_demo::progress_phase(0, false, 0), "compressing");
  EXPECT_EQ(compress_demo::progress_phase(0, true, 3), "relaxing, window 3");
  EXPECT_EQ(compress_demo::progress_phase(2, false, 0), "refining rho_J, sub-stage 2: compressing");
  EXPECT_EQ(compress_demo::progress_phase(5, true, 1), "refining rho_J, sub-stage 5: relaxing, window 1");
}

TEST(CompressDemoProgress, StopAfterAndFailuresAreRecorded) {
  const auto dir = scratch_dir("progress-stop");
  const auto r = run_command(std::string(COMPRESS_DEMO) + " --preset 2d-hertz --size small --no-topology --rho-max 0.60 "
                             "--relax-window 2000 --stop-after 2 --out-dir " + shell_quote((dir / "run").string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_progress(dir / "run" / "progress.txt").at("state"), "stopped after 2 stages as asked (--stop-after)");
  // Bad input is refused before anything is written, progress.txt included.
  const auto bad = run_command(std::string(COMPRESS_DEMO) + " --preset 2d-hertz --size small --dt 5 --out-dir " +
                               shell_quote((dir / "bad").string()));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_FALSE(fs::exists(dir / "bad" / "progress.txt"));
  fs::remove_all(dir);
}

TEST(CompressDemoProgress, HelpAndStageLinesSayWhatTheyMean) {
  const auto help = run_command(std::string(COMPRESS_DEMO) + " --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_EQ(help.out.find("{false}"), std::string::npos) << help.out;
  EXPECT_NE(help.out.find("nominal box 25x25 / 10^3 d_ave"), std::string::npos) << help.out;
  const auto dir = scratch_dir("progress-3d");
  const auto r = run_command(std::string(COMPRESS_DEMO) + " --preset 3d-hertz --size small --rho-max 0.34 "
                             "--relax-window 2000 --out-dir " + shell_quote((dir / "run").string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The start box and the size's nominal box, both named.
  EXPECT_NE(r.err.find("500 particles on a 8 x 8 x 8 grid, start box "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(" d_ave (nominal 10)"), std::string::npos) << r.err;
  // In 3D the topology line has B2 and TP2.
  const auto at = r.err.find("  B2 ");
  ASSERT_NE(at, std::string::npos) << r.err;
  EXPECT_NE(r.err.find("  TP2 ", at), std::string::npos) << r.err;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace forcenet::testing
