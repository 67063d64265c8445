// Resuming a LAMMPS run of the paper's protocol (apps/report/lammps-protocol/
// run.sh --resume): 50 disks of the 2d-hertz preset to rho = 0.86, stopped
// by LAMMPS' `fix halt` (run.sh's LAMMPS_PROTOCOL_HALT_STEP, a kill at a
// chosen step) inside a jammed stage, then resumed from the last restart
// point. The resumed run must write the same bytes as the uninterrupted one:
// stages.txt, stages.csv and every dump (positions, forces and wall forces
// printed with 17 digits). The halt points are taken from the uninterrupted
// run's own stages: inside the last (jammed) stage's relaxation, where the
// pair and wall contact histories carry load, and in its compression. Then
// the refusals: another setup, another in.protocol, a finished run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "run_command.hpp"

namespace fs = std::filesystem;
using forcenet::testing::read_text;
using forcenet::testing::run_command;
using forcenet::testing::scratch_dir;
using forcenet::testing::shell_quote;

namespace {

constexpr std::uint64_t kWindow = 2000;
std::string run_sh(const fs::path& dir, const std::string& extra, const std::string& env = "",
                   const std::string& rho_max = "0.86") {
  return env + " LMP=" + shell_quote(FORCENET_LMP) + " LAMMPS_PROTOCOL_TOOL=" + shell_quote(LAMMPS_PROTOCOL_TOOL) + " " +
         shell_quote(LAMMPS_PROTOCOL_RUN) + " unused " + shell_quote(dir.string()) +
         " 1 --count 50 --box-side 8 --relax-window 2000 --rho-max " + rho_max + extra;
}

// stages.txt's numbers per stage: ... [6] windows, [8] compression steps,
// [10] total steps at the stage's end.
std::vector<std::vector<double>> stage_lines(const fs::path& file) {
  std::vector<std::vector<double>> out;
  std::istringstream in(read_text(file));
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    std::vector<double> v;
    for (double x; ss >> x;) v.push_back(x);
    out.push_back(v);
  }
  return out;
}

fs::path uninterrupted(const std::string& name, const std::string& extra) {
  const fs::path d = scratch_dir("lammps_resume_" + name) / "seed-01";
  const auto r = run_command(run_sh(d, extra));
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  return d;
}

// Every file the measurement reads, and its output, byte for byte.
void expect_same_run(const fs::path& a, const fs::path& b) {
  EXPECT_EQ(read_text(a / "stages.txt"), read_text(b / "stages.txt"));
  EXPECT_EQ(read_text(a / "stages.csv"), read_text(b / "stages.csv"));
  std::size_t dumps = 0;
  for (const auto& e : fs::directory_iterator(a / "dumps")) {
    ++dumps;
    SCOPED_TRACE(e.path().filename().string());
    ASSERT_TRUE(fs::exists(b / "dumps" / e.path().filename()));
    EXPECT_TRUE(read_text(e.path()) == read_text(b / "dumps" / e.path().filename()));
  }
  EXPECT_EQ(dumps, 2 * stage_lines(a / "stages.txt").size());
}

// Halts a fresh run at `step`, checks the restart point is of `kind`, resumes.
fs::path halted_and_resumed(const std::string& name, const std::string& extra, std::uint64_t step,
                            const std::string& kind, const fs::path& keep_copy = {}) {
  const fs::path d = scratch_dir("lammps_resume_" + name) / "seed-01";
  auto r = run_command(run_sh(d, extra, "LAMMPS_PROTOCOL_HALT_STEP=" + std::to_string(step)));
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("Fix halt condition"), std::string::npos) << r.err;
  const std::string resume = read_text(d / "resume.in");
  EXPECT_NE(resume.find("variable resume_kind string " + kind), std::string::npos) << resume;
  EXPECT_FALSE(fs::exists(d / "stages.csv"));
  if (!keep_copy.empty()) fs::copy(d, keep_copy, fs::copy_options::recursive);
  r = run_command(run_sh(d, extra + " --resume"));
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(read_text(d / "setup.txt").find("lammps_segments = 2"), std::string::npos);
  return d;
}

TEST(LammpsResume, FromAStageEndIsByteIdentical) {
  const fs::path full = uninterrupted("stage_full", "");
  const auto st = stage_lines(full / "stages.txt");
  ASSERT_GE(st.size(), 20u);
  const auto& last = st.back();
  ASSERT_EQ(last.size(), 12u);
  // The last stage is jammed: its walls and pairs carry load.
  ASSERT_GT(last[11], 50);
  const auto end_prev = static_cast<std::uint64_t>(st[st.size() - 2][10]);
  // In the last stage's compression, and in its last relaxation window.
  const fs::path a = halted_and_resumed("stage_comp", "", end_prev + static_cast<std::uint64_t>(last[8]) / 2, "stage");
  expect_same_run(full, a);
  const fs::path b = halted_and_resumed("stage_relax", "", static_cast<std::uint64_t>(last[10]) - kWindow / 2, "stage");
  expect_same_run(full, b);
  // No restart files left over but the last.
  std::size_t restarts = 0;
  for (const auto& e : fs::directory_iterator(b))
    if (e.path().filename().string().rfind("restart.", 0) == 0) ++restarts;
  EXPECT_EQ(restarts, 1u);
}

TEST(LammpsResume, FromInsideARelaxationIsByteIdentical) {
  const fs::path full = uninterrupted("window_full", " --restart-windows 1");
  const auto st = stage_lines(full / "stages.txt");
  ASSERT_GE(st.size(), 20u);
  // The jammed stage (Z > 2.5 at 50 disks: > 60 contacts) with the most
  // windows; halted in its last window, so the restart point is the one
  // after its second-to-last window.
  std::size_t k = st.size();
  for (std::size_t s = 0; s < st.size(); ++s)
    if (st[s][11] > 60 && st[s][6] >= 2 && (k == st.size() || st[s][6] > st[k][6])) k = s;
  ASSERT_LT(k, st.size()) << "no jammed stage with 2 or more windows";
  const auto halt = static_cast<std::uint64_t>(st[k][10]) - kWindow / 2;
  const fs::path kept = scratch_dir("lammps_resume_window_kept") / "seed-01";
  const fs::path w = halted_and_resumed("window_relax", " --restart-windows 1", halt, "window", kept);
  expect_same_run(full, w);
  EXPECT_NE(read_text(kept / "resume.in").find("variable stage equal " + std::to_string(k) + "\n"),
            std::string::npos);

  // The refusals, on the halted copy: another setup, another in.protocol.
  auto r = run_command(run_sh(kept, " --restart-windows 1 --resume", "", "0.84"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("setup.txt differs from the requested setup"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("rho_max"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  r = run_command(run_sh(kept, " --resume"));  // the default: no restarts inside a stage
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("restart_windows"), std::string::npos) << r.err;
  {
    std::ofstream(kept / "in.protocol", std::ios::app) << "print \"changed\"\n";
  }
  r = run_command(run_sh(kept, " --restart-windows 1 --resume"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("its commands differ"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(kept / "stages.csv"));
  // A finished run is left alone.
  const std::string before = read_text(w / "setup.txt");
  r = run_command(run_sh(w, " --restart-windows 1 --resume"));
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.err.find("is complete"), std::string::npos) << r.err;
  EXPECT_EQ(read_text(w / "setup.txt"), before);
}

}  // namespace
