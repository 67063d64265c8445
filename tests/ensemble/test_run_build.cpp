// run.txt names the build that made a run (`build = COMMIT`) and every other
// build that continued it (`resumed_build = COMMIT at stage N`); those lines
// are a record, not part of the fingerprint, so runs made before them (or by
// another build) still resume, and the parameters alone decide a mismatch.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "build_id.hpp"  // compress-demo's generated header: the id it writes
#include "run_command.hpp"

namespace fs = std::filesystem;
using forcenet::testing::read_text;
using forcenet::testing::run_command;
using forcenet::testing::scratch_dir;
using forcenet::testing::shell_quote;

namespace {

const std::string kArgs = " --preset 2d-hertz --size small --no-topology --rho-max 0.54 --relax-window 2000";
const std::string kBuildLine = std::string("build = ") + FORCENET_BUILD_ID + "\n";

forcenet::testing::CommandResult demo(const std::string& extra, const fs::path& out) {
  return run_command(shell_quote(COMPRESS_DEMO) + kArgs + extra + " --out-dir " + shell_quote(out.string()));
}

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

// A run stopped after its first stage, its run.txt rewritten by `edit`, then resumed.
template <class Edit>
forcenet::testing::CommandResult resume_edited(const fs::path& dir, Edit edit) {
  EXPECT_EQ(demo(" --stop-after 1", dir / "run").exit_code, 0);
  const fs::path run_txt = dir / "run" / "run.txt";
  const std::string edited = edit(read_text(run_txt));
  std::ofstream(run_txt, std::ios::binary | std::ios::trunc) << edited;
  return demo(" --resume", dir / "run");
}

TEST(RunBuild, RunTxtEndsWithTheBuildOfTheBinary) {
  const auto dir = scratch_dir("run-build-fresh");
  const auto r = demo("", dir / "run");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string text = read_text(dir / "run" / "run.txt");
  ASSERT_GT(text.size(), kBuildLine.size());
  EXPECT_EQ(text.substr(text.size() - kBuildLine.size()), kBuildLine) << text;
  EXPECT_NE(std::string(FORCENET_BUILD_ID), "");
  fs::remove_all(dir);
}

// --version names the same build, and scripts/build-id.sh (which build-at.sh
// and long-runs.sh use to match a binary with banked runs) reads it there.
TEST(RunBuild, VersionAndBuildIdScriptNameTheBuildOfRunTxt) {
  const auto version = run_command(shell_quote(COMPRESS_DEMO) + " --version");
  ASSERT_EQ(version.exit_code, 0) << version.err;
  EXPECT_NE(version.out.find(std::string(", build ") + FORCENET_BUILD_ID + "\n"), std::string::npos) << version.out;
  const std::string script = "sh " + shell_quote(std::string(FORCENET_SOURCE_DIR) + "/scripts/build-id.sh");
  const auto id = run_command(script + " " + shell_quote(COMPRESS_DEMO));
  ASSERT_EQ(id.exit_code, 0) << id.err;
  EXPECT_EQ(id.out, std::string(FORCENET_BUILD_ID) + "\n");
  // Not a compress-demo: one line, exit 2.
  const auto dir = scratch_dir("build-id-bad");
  const auto bad = run_command(script + " " + shell_quote(dir.string()));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("is not an executable"), std::string::npos) << bad.err;
  const auto none = run_command(script + " /bin/true");
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("/bin/true gives no build id (not a compress-demo?)"), std::string::npos) << none.err;
  fs::remove_all(dir);
}

TEST(RunBuild, ResumeBySameBuildAddsNothing) {
  const auto dir = scratch_dir("run-build-same");
  ASSERT_EQ(demo(" --stop-after 1", dir / "run").exit_code, 0);
  const std::string before = read_text(dir / "run" / "run.txt");
  const auto r = demo(" --resume", dir / "run");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_text(dir / "run" / "run.txt"), before);
  EXPECT_EQ(r.err.find("continues it"), std::string::npos) << r.err;
  fs::remove_all(dir);
}

TEST(RunBuild, ResumeByAnotherBuildIsRecordedAndSaid) {
  const auto dir = scratch_dir("run-build-other");
  std::string other;
  const auto r = resume_edited(dir, [&](const std::string& t) { return other = replace(t, kBuildLine, "build = 0123456789ab\n"); });
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("was made by build 0123456789ab; build " + std::string(FORCENET_BUILD_ID) +
                       " continues it at stage 1"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(read_text(dir / "run" / "run.txt"), other + "resumed_build = " + FORCENET_BUILD_ID + " at stage 1\n");
  fs::remove_all(dir);
}

TEST(RunBuild, RunWithoutBuildLineStillResumes) {
  const auto dir = scratch_dir("run-build-none");
  std::string old;
  const auto r = resume_edited(dir, [&](const std::string& t) { return old = replace(t, kBuildLine, ""); });
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("was made by build (not recorded)"), std::string::npos) << r.err;
  EXPECT_EQ(read_text(dir / "run" / "run.txt"), old + "resumed_build = " + FORCENET_BUILD_ID + " at stage 1\n");
  fs::remove_all(dir);
}

TEST(RunBuild, OtherParametersAreStillRefused) {
  const auto dir = scratch_dir("run-build-params");
  const auto r = resume_edited(dir, [](const std::string& t) { return replace(t, "mu = 0.5\n", "mu = 0.25\n"); });
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("the checkpoint was made with other parameters"), std::string::npos) << r.err;
  fs::remove_all(dir);
}

}  // namespace
