// compress-demo's ensemble mode end to end on tiny ensembles: serial, --jobs
// and mpirun give the same tables; reruns skip complete realizations and
// resume interrupted ones; other parameters are refused; a failing
// realization is reported by name.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "forcenet/ensemble/ensemble.hpp"
#include "forcenet/io/csv_table.hpp"
#include "run_command.hpp"

namespace fs = std::filesystem;
using forcenet::testing::read_text;
using forcenet::testing::run_command;
using forcenet::testing::scratch_dir;
using forcenet::testing::shell_quote;

namespace {

const std::string kDemo = COMPRESS_DEMO;
const std::string kMpirun = FORCENET_MPIRUN;

// Up to rho = 0.80: contacts, a percolating network at the last stage, a few seconds per realization.
const std::string kSmall = " --preset 2d-hertz --size small --rho-max 0.80 --relax-window 2000";
// Up to rho = 0.60: about a second per realization, for the bookkeeping tests.
const std::string kTiny = " --preset 2d-hertz --size small --rho-max 0.60 --relax-window 2000";

// Runs a command that must succeed; otherwise the test stops here, and
// GoogleTest reports the exception: the exit code, the command and its stderr.
forcenet::testing::CommandResult ran(const std::string& command) {
  auto r = run_command(command);
  if (r.exit_code != 0)
    throw std::runtime_error("exit code " + std::to_string(r.exit_code) + " from " + command + "\n" + r.err);
  return r;
}

// An ensemble command (figures left out: tests/figures covers them).
std::string demo(const std::string& args, const fs::path& out) {
  return shell_quote(kDemo) + args + " --no-figures --out-dir " + shell_quote(out.string());
}

// A single run.
std::string single_run(const std::string& args, const fs::path& out) {
  return shell_quote(kDemo) + args + " --out-dir " + shell_quote(out.string());
}

const char* kTables[] = {"stages.csv", "thresholds.csv", "pdf.csv", "diagram_example.csv", "transitions.csv"};

// A table's text without the columns that measure time (transitions.csv's
// cpu_seconds and wall_seconds), which no two runs share.
std::string table_without_times(const fs::path& file) {
  const auto t = forcenet::io::read_csv_table(file);
  std::ostringstream o;
  for (std::size_t c = 0; c < t.columns().size(); ++c) {
    const auto& name = t.columns()[c];
    if (name == "cpu_seconds" || name == "wall_seconds") continue;
    o << name << "=";
    for (std::size_t r = 0; r < t.row_count(); ++r) o << t.text(r, c) << ";";
    o << "\n";
  }
  return o.str();
}

void expect_same_tables(const fs::path& a, const fs::path& b) {
  for (const char* name : kTables) {
    ASSERT_TRUE(fs::exists(a / "tables" / name)) << a / "tables" / name;
    ASSERT_TRUE(fs::exists(b / "tables" / name)) << b / "tables" / name;
    if (std::string(name) == "transitions.csv")
      EXPECT_EQ(table_without_times(a / "tables" / name), table_without_times(b / "tables" / name));
    else
      EXPECT_EQ(read_text(a / "tables" / name), read_text(b / "tables" / name)) << name << " differs";
  }
}

// The data lines of a realization's cpu.txt.
struct CpuLine {
  double cpu = -1, wall = -1;
  std::string how;
};
std::vector<CpuLine> cpu_lines(const fs::path& run) {
  std::ifstream in(run / "cpu.txt");
  std::vector<CpuLine> lines;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream is(line);
    CpuLine c;
    is >> c.cpu >> c.wall >> c.how;
    lines.push_back(c);
  }
  return lines;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

}  // namespace

// Serial, --jobs 2 and mpirun -np 2 share the serial run's DEM cost in one test.
TEST(EnsembleCli, SerialJobsAndMpirunGiveIdenticalTables) {
  const auto dir = scratch_dir("ensemble-identity");
  const auto serial = ran(demo(kSmall + " --realizations 3 --analyze", dir / "serial"));
  EXPECT_NE(serial.out.find("rho_J"), std::string::npos) << serial.out;
  EXPECT_EQ(count(serial.err, "done in"), 3u) << serial.err;
  EXPECT_EQ(count(serial.err, " CPU); elapsed"), 3u) << serial.err;
  // The summary's time line adds the workers' own CPU (all three have a cpu.txt).
  EXPECT_NE(serial.out.find("; the worker processes "), std::string::npos) << serial.out;
  EXPECT_NE(serial.out.find(" CPU, refinement included (run-rr/cpu.txt)), this command "), std::string::npos)
      << serial.out;
  for (const char* run : {"run-01", "run-02", "run-03"}) {
    const auto lines = cpu_lines(dir / "serial" / run);
    ASSERT_EQ(lines.size(), 1u) << run;
    EXPECT_GT(lines[0].cpu, 0.0) << run;
    EXPECT_GT(lines[0].wall, 0.0) << run;
    EXPECT_EQ(lines[0].how, "complete") << run;
  }
  const auto stages = forcenet::io::read_csv_table(dir / "serial" / "tables" / "stages.csv");
  EXPECT_EQ(stages.row_count(), 16u);
  EXPECT_GT(stages.required(15, "Z"), 2.0);  // the last stage has a real contact network

  const auto jobs = ran(demo(kSmall + " --realizations 3 --analyze --jobs 2", dir / "jobs"));
  expect_same_tables(dir / "serial", dir / "jobs");

  if (!kMpirun.empty()) {
    const auto mpi = ran("OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 " + shell_quote(kMpirun) +
                         " --oversubscribe -np 2 " + demo(kSmall + " --realizations 3 --analyze", dir / "mpi"));
    // Rank 0 runs realizations 1 and 3, rank 1 realization 2; only rank 0 analyses.
    EXPECT_NE(mpi.err.find("(rank 0): 2 realizations"), std::string::npos) << mpi.err;
    EXPECT_NE(mpi.err.find("(rank 1): 1 realization "), std::string::npos) << mpi.err;
    EXPECT_NE(mpi.err.find("(rank 1): [1/1] run-02"), std::string::npos) << mpi.err;
    EXPECT_EQ(count(mpi.out, "rho_max"), 1u) << mpi.out;
    expect_same_tables(dir / "serial", dir / "mpi");
  } else if (FORCENET_REQUIRE_TEST_DEPS) {
    // The configure step refuses this case when the option is on; a build
    // that got here anyway must not pass without the mpirun leg.
    ADD_FAILURE() << "mpirun identity not checked: this build has no MPI or no mpirun, and "
                     "FORCENET_REQUIRE_TEST_DEPS is ON";
  } else {
    std::fprintf(stderr, "mpirun identity not checked: this build has no MPI (FORCENET_REQUIRE_TEST_DEPS=ON makes it an error)\n");
  }

  // A rerun skips every realization and writes the same tables again.
  fs::remove_all(dir / "serial" / "tables");
  const auto again = ran(demo(kSmall + " --realizations 3 --analyze", dir / "serial"));
  EXPECT_NE(again.err.find("3 complete (skipped), 0 to resume, 0 to start"), std::string::npos) << again.err;
  EXPECT_EQ(count(again.err, "done in"), 0u);
  expect_same_tables(dir / "serial", dir / "jobs");
  fs::remove_all(dir);
}

TEST(EnsembleCli, InterruptedRealizationsAreResumed) {
  const auto dir = scratch_dir("ensemble-resume");
  const auto whole = ran(demo(kTiny + " --realizations 2 --analyze --jobs 2", dir / "whole"));
  const auto part = ran(demo(kTiny + " --realizations 2 --analyze --stop-after 2", dir / "part"));
  EXPECT_NE(part.err.find("stopped early"), std::string::npos) << part.err;
  EXPECT_FALSE(fs::exists(dir / "part" / "tables"));
  EXPECT_FALSE(fs::exists(dir / "part" / "run-01" / "stage-003.contacts"));
  const auto resumed = ran(demo(kTiny + " --realizations 2 --analyze", dir / "part"));
  EXPECT_NE(resumed.err.find("0 complete (skipped), 2 to resume, 0 to start"), std::string::npos) << resumed.err;
  EXPECT_NE(read_text(dir / "part" / "run-01" / "log.txt").find("resuming"), std::string::npos);
  // Each process of the realization has its line in cpu.txt; the progress line sums them.
  const auto lines = cpu_lines(dir / "part" / "run-01");
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0].how, "stopped");
  EXPECT_EQ(lines[1].how, "complete");
  EXPECT_NE(resumed.err.find(" CPU in 2 processes); elapsed"), std::string::npos) << resumed.err;
  expect_same_tables(dir / "whole", dir / "part");
  fs::remove_all(dir);
}

TEST(EnsembleCli, RealizationIsTheSingleRunAndIsAdopted) {
  const auto dir = scratch_dir("ensemble-adopt");
  // A single run refines only when asked; an ensemble passes its workers the preset's step.
  const auto single = ran(single_run(kTiny + " --seed 2 --refine-step 0.0025", dir / "single"));
  const auto ens = ran(demo(kTiny + " --realizations 2", dir / "e"));
  for (const char* f : {"run.txt", "stages.csv", "stage-005.contacts", "stage-005.positions", "checkpoint.bin"}) {
    if (std::string(f) == "stages.csv") continue;  // its wall_seconds column is a measured time
    EXPECT_EQ(read_text(dir / "single" / f), read_text(dir / "e" / "run-02" / f)) << f;
  }
  // Without --refine-step a single run does not refine: its checkpoint has no refinement block.
  ran(single_run(kTiny + " --seed 2", dir / "plain"));
  EXPECT_EQ(read_text(dir / "plain" / "checkpoint.bin").find("FNREFIN"), std::string::npos);
  EXPECT_NE(read_text(dir / "single" / "checkpoint.bin").find("FNREFIN"), std::string::npos);
  // The refining single run writes its sub-stages as the ensemble writes its
  // realization's, but for the times it measured (the ensemble reads them
  // back from the checkpoint, which keeps no times: empty there).
  ASSERT_TRUE(fs::exists(dir / "single" / "refine.csv"));
  {
    const auto mine = forcenet::io::read_csv_table(dir / "single" / "refine.csv");
    const auto theirs = forcenet::io::read_csv_table(dir / "e" / "run-02" / "refine.csv");
    ASSERT_EQ(mine.columns(), theirs.columns());
    ASSERT_EQ(mine.row_count(), theirs.row_count());
    EXPECT_GT(mine.row_count(), 0u);
    for (std::size_t r = 0; r < mine.row_count(); ++r)
      for (const auto& c : mine.columns()) {
        if (c == "wall_seconds") {
          EXPECT_FALSE(mine.text(r, c).empty());
          EXPECT_TRUE(theirs.text(r, c).empty());
        } else {
          EXPECT_EQ(mine.text(r, c), theirs.text(r, c)) << c << " row " << r;
        }
      }
  }
  EXPECT_FALSE(fs::exists(dir / "plain" / "refine.csv"));
  // A run made by hand in the layout (with extra files) is adopted as complete.
  fs::create_directories(dir / "adopt");
  fs::copy(dir / "single", dir / "adopt" / "run-02", fs::copy_options::recursive);
  { std::ofstream(dir / "adopt" / "run-02" / "done"); }
  const auto adopt = ran(demo(kTiny + " --realizations 2 --analyze", dir / "adopt"));
  EXPECT_NE(adopt.err.find("1 complete (skipped), 0 to resume, 1 to start"), std::string::npos) << adopt.err;
  EXPECT_EQ(count(adopt.err, "done in"), 1u) << adopt.err;
  EXPECT_TRUE(fs::exists(dir / "adopt" / "tables" / "stages.csv"));
  fs::remove_all(dir);
}

TEST(EnsembleCli, OtherParametersAreRefused) {
  const auto dir = scratch_dir("ensemble-refuse");
  const auto first = ran(demo(kTiny + " --realizations 2", dir / "e"));
  const auto ens = read_text(dir / "e" / "ensemble.txt");
  for (const std::string& other : {std::string(" --realizations 3"), std::string(" --realizations 2 --seed 5"),
                                   std::string(" --realizations 2 --mu 0.3")}) {
    const auto r = run_command(demo(kTiny + other + " --analyze", dir / "e"));
    EXPECT_EQ(r.exit_code, 2) << other;
    EXPECT_NE(r.err.find("ensemble.txt: this ensemble was made with other parameters"), std::string::npos) << r.err;
    EXPECT_EQ(count(r.err, "\n"), 1u) << r.err;
    EXPECT_FALSE(fs::exists(dir / "e" / "tables"));
  }
  EXPECT_EQ(read_text(dir / "e" / "ensemble.txt"), ens);

  // The analysis options are not the runs' parameters: the same runs are
  // analysed again with other thresholds and a cap, and analysis.txt says so.
  const auto again =
      ran(demo(kTiny + " --realizations 2 --analyze --no-figures --thresholds 0:2:0.5 --mean-force-max 1e-9", dir / "e"));
  EXPECT_EQ(count(again.err, "done in"), 0u) << again.err;  // no DEM run repeated
  EXPECT_EQ(read_text(dir / "e" / "ensemble.txt"), ens);
  const auto analysis = read_text(dir / "e" / "tables" / "analysis.txt");
  EXPECT_NE(analysis.find("thresholds = 0:2:0.5\n"), std::string::npos) << analysis;
  EXPECT_NE(analysis.find("mean_force_max = 1.0000000000000001e-09\n"), std::string::npos) << analysis;
  const auto th = forcenet::io::read_csv_table(dir / "e" / "tables" / "thresholds.csv");
  std::set<double> grid;
  for (std::size_t r = 0; r < th.row_count(); ++r) grid.insert(th.required(r, "F_th"));
  EXPECT_EQ(grid, (std::set<double>{0, 0.5, 1, 1.5, 2}));
  const auto st = forcenet::io::read_csv_table(dir / "e" / "tables" / "stages.csv");
  for (std::size_t r = 0; r < st.row_count(); ++r)
    if (st.required(r, "mean_force") > 0) EXPECT_EQ(st.required(r, "in_range"), 0.0) << "row " << r;

  // A realization directory made with other parameters is refused too.
  const auto single = ran(single_run(kTiny + " --seed 9", dir / "f" / "run-01"));
  const auto r = run_command(demo(kTiny + " --realizations 2", dir / "f"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("run-01/run.txt: this realization was made with other parameters ('seed = 9' there, 'seed = 1' here)"),
            std::string::npos)
      << r.err;
  fs::remove_all(dir);
}

TEST(EnsembleCli, FailingRealizationIsReportedAndOthersKept) {
  const auto dir = scratch_dir("ensemble-fail");
  const auto first = ran(demo(kTiny + " --realizations 3 --jobs 2", dir / "e"));
  // Damage realization 2's checkpoint: it no longer counts as complete, and resuming it fails.
  { std::ofstream(dir / "e" / "run-02" / "checkpoint.bin", std::ios::binary | std::ios::trunc) << "garbage"; }
  const auto r = run_command(demo(kTiny + " --realizations 3 --analyze --jobs 2", dir / "e"));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("realization 2 ("), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("failed with exit code"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("2 complete (skipped), 1 to resume"), std::string::npos) << r.err;
  // The message quotes the last line of the realization's log.
  std::string last, line;
  std::ifstream log(dir / "e" / "run-02" / "log.txt");
  while (std::getline(log, line))
    if (!line.empty()) last = line;
  EXPECT_NE(last.find("compress-demo:"), std::string::npos) << last;
  EXPECT_NE(r.err.find(last), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "e" / "tables"));
  EXPECT_TRUE(fs::exists(dir / "e" / "run-01" / "stage-005.contacts"));
  EXPECT_TRUE(fs::exists(dir / "e" / "run-03" / "stage-005.contacts"));
  fs::remove_all(dir);
}

// A realization the DEM stops in a stage: frictional walls (mu 1) closing at
// ten times v0 with short windows blow seed 1 up in the stage to rho 0.88
// (stage 19) in about 2 s, while seed 2 reaches it. Without --keep-stopped the
// ensemble exits 1 with no tables and suggests the option; with it the stopped
// realization is not run again, its 19 stages are analysed, and
// tables/stopped.csv names it, the same whether the worker ran in this command
// or an earlier one.
TEST(EnsembleCli, RealizationTheDemStoppedIsKeptWithTheStagesItCompleted) {
  const auto dir = scratch_dir("ensemble-kept");
  const std::string args = " --preset 2d-hertz --size small --mu 1 --rho-max 0.88 --relax-window 2000 "
                           "--wall-speed-factor 10 --refine-step 0 --realizations 2 --jobs 2";
  const auto a = run_command(demo(args + " --analyze", dir / "a"));
  ASSERT_EQ(a.exit_code, 1) << a.err;
  EXPECT_NE(a.err.find("realization 1 ("), std::string::npos) << a.err;
  EXPECT_NE(a.err.find("add --keep-stopped to analyse the stages it completed"), std::string::npos) << a.err;
  EXPECT_FALSE(fs::exists(dir / "a" / "tables"));
  // Even without --keep-stopped, the stopped realization keeps the measures of its stages (to be banked).
  EXPECT_TRUE(fs::exists(dir / "a" / "run-01" / "measures.json"));
  const auto lines = cpu_lines(dir / "a" / "run-01");
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].how, "failed");

  // The next command with --keep-stopped runs nothing and analyses both.
  const auto b = ran(demo(args + " --analyze --keep-stopped", dir / "a"));
  EXPECT_NE(b.err.find("1 complete (skipped), 1 stopped by the DEM (kept: --keep-stopped), 0 to resume, 0 to start"),
            std::string::npos)
      << b.err;
  EXPECT_EQ(cpu_lines(dir / "a" / "run-01").size(), 1u) << "the stopped realization ran again";
  EXPECT_NE(b.out.find("stopped by the DEM (kept, --keep-stopped): realization 1 (seed 1) after stage 18 (rho = 0.8600), "
                       "in stage 19 (rho -> 0.880000): blow-up"),
            std::string::npos)
      << b.out;
  const auto stopped = forcenet::io::read_csv_table(dir / "a" / "tables" / "stopped.csv");
  ASSERT_EQ(stopped.row_count(), 1u);
  EXPECT_EQ(stopped.text(0, "realization"), "1");
  EXPECT_EQ(stopped.text(0, "seed"), "1");
  EXPECT_EQ(stopped.text(0, "stages"), "19");
  EXPECT_EQ(stopped.text(0, "stopped_stage"), "19");
  EXPECT_EQ(stopped.text(0, "stopped_target_rho"), "0.880000");
  EXPECT_EQ(stopped.text(0, "cause"), "blow-up");
  // The analysing binary is recorded (it may be newer than the DEM's).
  EXPECT_NE(read_text(dir / "a" / "tables" / "analysis.txt").find("\nbuild = "), std::string::npos);
  // The stage tables: both realizations at the stages to 0.86, one at 0.88.
  const auto stages = forcenet::io::read_csv_table(dir / "a" / "tables" / "stages.csv");
  ASSERT_EQ(stages.row_count(), 20u);
  for (std::size_t r = 0; r < stages.row_count(); ++r)
    EXPECT_EQ(stages.required(r, "realizations"), r + 1 < stages.row_count() ? 2.0 : 1.0) << "row " << r;

  // The same, with the worker stopped by the DEM in this very command.
  const auto c = ran(demo(args + " --analyze --keep-stopped", dir / "c"));
  EXPECT_NE(c.err.find("run-01 (seed 1) was stopped by the DEM after 19 stages"), std::string::npos) << c.err;
  EXPECT_EQ(read_text(dir / "c" / "tables" / "stopped.csv"), read_text(dir / "a" / "tables" / "stopped.csv"));
  EXPECT_EQ(read_text(dir / "c" / "tables" / "stages.csv"), read_text(dir / "a" / "tables" / "stages.csv"));
  fs::remove_all(dir);
}

// A realization kept without its snapshots and checkpoint (banked: its small
// files and run-rr/measures.json, docs/ensembles.md) is not run again, and an
// ensemble of such realizations analyses to the same tables as the one that
// made them. What a bank cannot stand for is refused in one line.
TEST(EnsembleCli, BankedRealizationsAreAnalysedFromTheirMeasures) {
  const auto dir = scratch_dir("ensemble-banked");
  const std::string args = kSmall + " --realizations 2 --jobs 2 --analyze";
  const auto a = ran(demo(args, dir / "a"));
  for (const char* run : {"run-01", "run-02"}) ASSERT_TRUE(fs::exists(dir / "a" / run / "measures.json")) << run;
  // Kept as soon as each worker ended: the analysis measured no snapshot.
  EXPECT_NE(a.err.find("analysing 0 snapshots; the measures of 2 realizations from their measures.json"),
            std::string::npos)
      << a.err;
  auto bank = [&](const fs::path& to) {
    fs::create_directories(to);
    fs::copy_file(dir / "a" / "ensemble.txt", to / "ensemble.txt");
    for (const char* run : {"run-01", "run-02"}) {
      fs::create_directories(to / run);
      for (const char* f : {"run.txt", "progress.txt", "stages.csv", "refine.csv", "cpu.txt", "measures.json"})
        if (fs::exists(dir / "a" / run / f)) fs::copy_file(dir / "a" / run / f, to / run / f);
    }
  };
  for (const char* to : {"b", "e", "h"}) bank(dir / to);
  const auto b = ran(demo(args, dir / "b"));
  EXPECT_NE(b.err.find("2 complete (skipped), 0 to resume, 0 to start"), std::string::npos) << b.err;
  EXPECT_EQ(cpu_lines(dir / "b" / "run-01").size(), 1u) << "a banked realization ran again";
  EXPECT_FALSE(fs::exists(dir / "b" / "run-01" / "stage-000.contacts"));
  expect_same_tables(dir / "a", dir / "b");
  EXPECT_EQ(read_text(dir / "a" / "tables" / "refine.csv"), read_text(dir / "b" / "tables" / "refine.csv"));

  // Other thresholds: with snapshots the realization is measured again; without, refused.
  const auto c = ran(demo(args + " --thresholds 0:2:0.5", dir / "a"));
  EXPECT_NE(c.err.find("made under other measure options"), std::string::npos) << c.err;
  EXPECT_NE(c.err.find("measuring its snapshots again"), std::string::npos) << c.err;
  const auto d = run_command(demo(args + " --thresholds 0:2:0.5", dir / "b"));
  EXPECT_EQ(d.exit_code, 2) << d.err;
  EXPECT_NE(d.err.find((dir / "b" / "run-01" / "measures.json").string() + ": made under other measure options"),
            std::string::npos)
      << d.err;
  EXPECT_FALSE(fs::exists(dir / "b" / "run-01" / "stage-000.contacts"));

  // A banked realization the DEM stopped: kept with --keep-stopped, refused without.
  {
    std::ofstream p(dir / "e" / "run-02" / "progress.txt", std::ios::app);
    p << "state = failed: stage 20 (rho -> 0.820000): a contact was squeezed to 0.25 of its contact distance\n";
  }
  // Without --keep-stopped it fails this command as the stop did (exit 1, no tables), and is not run.
  const auto e = run_command(demo(args, dir / "e"));
  EXPECT_EQ(e.exit_code, 1) << e.err;
  EXPECT_NE(e.err.find("run-02) is a banked realization that the DEM stopped"), std::string::npos) << e.err;
  EXPECT_NE(e.err.find("add --keep-stopped to analyse the stages it completed"), std::string::npos) << e.err;
  EXPECT_FALSE(fs::exists(dir / "e" / "tables"));
  EXPECT_EQ(cpu_lines(dir / "e" / "run-02").size(), 1u) << "a banked realization ran again";
  const auto f = ran(demo(args + " --keep-stopped", dir / "e"));
  EXPECT_NE(f.err.find("1 complete (skipped), 1 stopped by the DEM (kept: --keep-stopped)"), std::string::npos) << f.err;
  const auto stopped = forcenet::io::read_csv_table(dir / "e" / "tables" / "stopped.csv");
  ASSERT_EQ(stopped.row_count(), 1u);
  EXPECT_EQ(stopped.text(0, "realization"), "2");
  EXPECT_EQ(stopped.text(0, "cause"), "overload");

  // One that was still running when it was banked is no bank at all.
  {
    std::ofstream p(dir / "e" / "run-02" / "progress.txt", std::ios::app);
    p << "state = running\n";
  }
  const auto g = run_command(demo(args + " --keep-stopped", dir / "e"));
  EXPECT_EQ(g.exit_code, 2) << g.err;
  EXPECT_NE(g.err.find("progress.txt says 'running': only one that finished or that the DEM stopped"), std::string::npos)
      << g.err;

  // The example diagram needs its snapshot's H0 diagram: a file without it is refused.
  {
    std::string text = read_text(dir / "h" / "run-01" / "measures.json");
    for (std::size_t at; (at = text.find(",\"h0\":{")) != std::string::npos;) {
      const std::size_t end = text.find("]}", text.find("\"essential\":", at));
      ASSERT_NE(end, std::string::npos);
      text.erase(at, end + 2 - at);
    }
    std::ofstream(dir / "h" / "run-01" / "measures.json", std::ios::trunc) << text;
  }
  const auto h = run_command(demo(args, dir / "h"));
  EXPECT_EQ(h.exit_code, 2) << h.err;
  EXPECT_NE(h.err.find("run-01/measures.json: the example diagram is stage "), std::string::npos) << h.err;
  fs::remove_all(dir);
}

// SIGTERM to the parent stops its workers too (it waits for them), and a
// rerun resumes what they had done.
TEST(EnsembleCli, TerminatedEnsembleStopsItsWorkersAndResumes) {
  const auto dir = scratch_dir("ensemble-term");
  // The signal is sent once both workers have written to their logs (so the
  // parent is past its set-up), not after a fixed second: on a loaded machine
  // a second was sometimes too short.
  const std::string log1 = shell_quote((dir / "e" / "run-01" / "log.txt").string());
  const std::string log2 = shell_quote((dir / "e" / "run-02" / "log.txt").string());
  const auto r = run_command("{ " + demo(kSmall + " --realizations 2 --jobs 2", dir / "e") +
                             " & p=$!; for i in $(seq 600); do [ -s " + log1 + " ] && [ -s " + log2 +
                             " ] && break; sleep 0.1; done; sleep 0.5; kill -TERM $p; wait $p; }");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("interrupted by signal 15"), std::string::npos) << r.err;
  // The workers are gone: their logs do not grow any more.
  const auto size = [&] { return fs::file_size(dir / "e" / "run-01" / "log.txt") + fs::file_size(dir / "e" / "run-02" / "log.txt"); };
  const auto before = size();
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  EXPECT_EQ(size(), before);
  const auto again = ran(demo(kSmall + " --realizations 2 --jobs 2", dir / "e"));
  EXPECT_NE(again.err.find("0 complete (skipped)"), std::string::npos) << again.err;
  EXPECT_EQ(count(again.err, "done in"), 2u) << again.err;
  EXPECT_TRUE(fs::exists(dir / "e" / "run-01" / "stage-015.contacts"));
  // The stopped workers were waited for, so their CPU time is on record too.
  for (const char* run : {"run-01", "run-02"}) {
    const auto lines = cpu_lines(dir / "e" / run);
    ASSERT_EQ(lines.size(), 2u) << run;
    EXPECT_EQ(lines[0].how, "interrupted") << run;
    EXPECT_EQ(lines[1].how, "complete") << run;
  }
  fs::remove_all(dir);
}

// The raw data lines of a realization's cpu.txt.
std::vector<std::string> cpu_text_lines(const fs::path& run) {
  std::ifstream in(run / "cpu.txt");
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line[0] != '#') lines.push_back(line);
  return lines;
}

// SIGKILL to the whole process group (the parent and its workers, as at a
// session's end): the killed worker writes no cpu.txt line, so the next
// command on the realization gives it "- WALL unmeasured", and readers count
// that realization's CPU as unknown.
TEST(EnsembleCli, KilledWorkerGetsAnUnmeasuredLine) {
  const auto dir = scratch_dir("ensemble-kill");
  const std::string two = kSmall + " --realizations 2 --jobs 2";
  // Starts the ensemble in its own process group and kills the group once
  // both realizations have written stage-NNN.contacts.
  const auto killed = [&](const fs::path& out, const std::string& stage) {
    const std::string f1 = shell_quote((out / "run-01" / stage).string()), f2 = shell_quote((out / "run-02" / stage).string());
    const auto r = run_command("{ setsid " + demo(two, out) + " & p=$!; for i in $(seq 1200); do [ -e " + f1 + " ] && [ -e " +
                               f2 + " ] && break; sleep 0.05; done; kill -9 -$p; wait $p; }");
    EXPECT_NE(r.exit_code, 0) << r.err;
    EXPECT_TRUE(fs::exists(out / "run-01" / stage)) << r.err;
    EXPECT_TRUE(fs::exists(out / "run-02" / stage)) << r.err;
  };
  const auto is_unmeasured = [](const std::string& line) {
    return line.rfind("- ", 0) == 0 && line.size() > 11 && line.compare(line.size() - 11, 11, " unmeasured") == 0;
  };
  // A realization whose first process was killed has no cpu.txt until its next worker ends.
  killed(dir / "a", "stage-003.contacts");
  EXPECT_FALSE(fs::exists(dir / "a" / "run-01" / "cpu.txt"));
  const auto a = ran(demo(two, dir / "a"));
  EXPECT_NE(a.err.find("0 complete (skipped), 2 to resume"), std::string::npos) << a.err;
  EXPECT_EQ(count(a.err, " CPU in 2 processes, 1 of them not measured); elapsed"), 2u) << a.err;
  for (const char* run : {"run-01", "run-02"}) {
    const auto lines = cpu_text_lines(dir / "a" / run);
    ASSERT_EQ(lines.size(), 2u) << run;
    EXPECT_TRUE(is_unmeasured(lines[0])) << lines[0];
    EXPECT_NE(lines[1].find(" complete"), std::string::npos) << lines[1];
  }
  // The summary sums only realizations measured whole: here none.
  const auto again = ran(demo(two + " --analyze", dir / "a"));
  EXPECT_NE(again.out.find("  time: "), std::string::npos) << again.out;
  EXPECT_EQ(again.out.find("; the worker processes "), std::string::npos) << again.out;
  EXPECT_EQ(cpu_text_lines(dir / "a" / "run-01").size(), 2u);  // nothing new to account for

  // One whose record exists gets the line when the next command starts.
  const auto part = ran(demo(two + " --stop-after 2", dir / "b"));
  EXPECT_NE(part.err.find("stopped"), std::string::npos) << part.err;
  killed(dir / "b", "stage-004.contacts");
  ASSERT_EQ(cpu_text_lines(dir / "b" / "run-01").size(), 1u);
  ran(demo(two, dir / "b"));
  const auto lines = cpu_text_lines(dir / "b" / "run-01");
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_NE(lines[0].find(" stopped"), std::string::npos) << lines[0];
  EXPECT_TRUE(is_unmeasured(lines[1])) << lines[1];
  EXPECT_NE(lines[2].find(" complete"), std::string::npos) << lines[2];
  const auto record = forcenet::ensemble::read_realization_cpu(dir / "b" / "run-01" / "cpu.txt");
  ASSERT_TRUE(record);
  EXPECT_EQ(record->processes, 3u);
  EXPECT_EQ(record->unmeasured, 1u);
  fs::remove_all(dir);
}

// --resume --refine-only: a run the DEM stopped in a stage gets the
// refinement its last stage would have run, from its checkpoint. The stop is
// emulated here (a --stop-after run whose progress.txt then says what a DEM
// stop writes); tests/dem (DemRefinement.StoppedRun...) has the protocol's
// side. Against a run that ended at the same stage by rho_max.
TEST(EnsembleCli, RefineOnlyRefinesARunTheDemStopped) {
  const auto dir = scratch_dir("refine-only");
  const std::string base = " --preset 2d-hertz --size small --relax-window 2000 --no-topology --seed 2 --refine-step 0.0025";
  ran(single_run(base + " --rho-max 0.82", dir / "ended"));
  const std::size_t stages = forcenet::io::read_csv_table(dir / "ended" / "stages.csv").row_count();
  ran(single_run(base + " --rho-max 0.86 --stop-after " + std::to_string(stages), dir / "stopped"));
  EXPECT_FALSE(fs::exists(dir / "stopped" / "refine.csv"));
  // Not a DEM stop: refused.
  auto r = run_command(single_run(base + " --rho-max 0.86 --resume --refine-only", dir / "stopped"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--refine-only is for a run the DEM stopped in a stage"), std::string::npos) << r.err;
  {
    std::string progress = read_text(dir / "stopped" / "progress.txt");
    const auto at = progress.find("\nstate = ") + 1;  // not the comment's "# state = ..."
    progress.replace(at, progress.find('\n', at) - at,
                     "state = failed: stage " + std::to_string(stages) + " (rho -> 0.840000): a test's stop");
    std::ofstream(dir / "stopped" / "progress.txt", std::ios::trunc) << progress;
  }
  const std::string stages_before = read_text(dir / "stopped" / "stages.csv");
  {
    // A stop signal during the refinement ends it at once, leaving every file as it was; its progress
    // goes to stderr as each sub-stage starts.
    const std::string checkpoint = read_text(dir / "stopped" / "checkpoint.bin");
    const std::string log = read_text(dir / "stopped" / "log.txt");
    const std::string err = (dir / "refine-err.txt").string();
    const auto stopped = run_command(
        "sh -c " + shell_quote(single_run(base + " --rho-max 0.86 --resume --refine-only", dir / "stopped") + " 2>" +
                               shell_quote(err) + " & p=$!; i=0; until grep -q 'refining rho_J, sub-stage 1' " +
                               shell_quote(err) + " || [ $i -ge 3000 ]; do sleep 0.02; i=$((i+1)); done; "
                               "kill -TERM $p; wait $p"));
    EXPECT_EQ(stopped.exit_code, 128 + 15) << read_text(err);
    EXPECT_NE(read_text(err).find("  refining rho_J, sub-stage 1: compressing (rho -> 0."), std::string::npos)
        << read_text(err);
    EXPECT_FALSE(fs::exists(dir / "stopped" / "refine.csv"));
    EXPECT_FALSE(fs::exists(dir / "stopped" / "cpu.txt"));
    EXPECT_EQ(read_text(dir / "stopped" / "checkpoint.bin"), checkpoint);
    EXPECT_EQ(read_text(dir / "stopped" / "log.txt"), log);
  }
  const auto done = ran(single_run(base + " --rho-max 0.86 --resume --refine-only", dir / "stopped"));
  EXPECT_NE(done.out.find("refined rho_J = "), std::string::npos) << done.out;
  // The same sub-stages as the run that ended there, all but their measured seconds.
  const auto without_seconds = [](const fs::path& file) {
    const auto t = forcenet::io::read_csv_table(file);
    std::ostringstream o;
    for (std::size_t c = 0; c < t.columns().size(); ++c) {
      if (t.columns()[c] == "wall_seconds") continue;
      for (std::size_t k = 0; k < t.row_count(); ++k) o << t.text(k, c) << ",";
      o << "\n";
    }
    return o.str();
  };
  ASSERT_TRUE(fs::exists(dir / "stopped" / "refine.csv"));
  EXPECT_EQ(without_seconds(dir / "stopped" / "refine.csv"), without_seconds(dir / "ended" / "refine.csv"));
  // The stages and the stop stay; the process is on record as an ensemble worker would be.
  EXPECT_EQ(read_text(dir / "stopped" / "stages.csv"), stages_before);
  EXPECT_NE(read_text(dir / "stopped" / "progress.txt").find("state = failed: stage "), std::string::npos);
  const auto lines = cpu_text_lines(dir / "stopped");
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_NE(lines[0].find(" refined"), std::string::npos) << lines[0];
  EXPECT_NE(read_text(dir / "stopped" / "log.txt").find("compress-demo 2d-hertz (small), seed 2: --refine-only"),
            std::string::npos);
  // Again: nothing more to do.
  const auto again = ran(single_run(base + " --rho-max 0.86 --resume --refine-only", dir / "stopped"));
  EXPECT_NE(again.err.find("already refined"), std::string::npos) << again.err;
  // Without --resume, or without a step: one line, exit 2.
  r = run_command(single_run(base + " --rho-max 0.86 --refine-only", dir / "other"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--refine-only needs --resume and --refine-step S (S > 0)"), std::string::npos) << r.err;
  fs::remove_all(dir);
}

TEST(EnsembleCli, BadEnsembleOptionsExitTwoAndWriteNothing) {
  const auto dir = scratch_dir("ensemble-bad");
  for (const std::string& bad : {std::string(" --realizations 2 --thresholds 3:1:0.1"),
                                 std::string(" --realizations 2 --thresholds 0:x:1"),
                                 std::string(" --realizations 2 --mean-force-max -1"),
                                 std::string(" --realizations 0"), std::string(" --jobs 2"),
                                 std::string(" --analyze --dt -1")}) {
    const auto r = run_command(demo(kTiny + bad, dir / "e"));
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.err;
    EXPECT_EQ(count(r.err, "\n"), 1u) << bad << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir / "e")) << bad;
  }
  fs::remove_all(dir);
}

// --- rho_J refined (--refine-step) ------------------------------------------------

namespace {

// A CSV file's text without one column (stages.csv's wall_seconds: no two runs share it).
std::string without_column(const fs::path& file, const std::string& drop) {
  const auto t = forcenet::io::read_csv_table(file);
  std::ostringstream o;
  for (std::size_t c = 0; c < t.columns().size(); ++c) {
    if (t.columns()[c] == drop) continue;
    o << t.columns()[c] << "=";
    for (std::size_t r = 0; r < t.row_count(); ++r) o << t.text(r, c) << ";";
    o << "\n";
  }
  return o.str();
}

}  // namespace

TEST(EnsembleCli, RefinementOnByDefaultLeavesTheStagesAndOffWritesNone) {
  const auto dir = scratch_dir("ensemble-refine");
  ran(demo(kSmall + " --realizations 2 --analyze", dir / "on"));
  ran(demo(kSmall + " --realizations 2 --analyze --refine-step 0", dir / "off"));
  for (const char* run : {"run-01", "run-02"}) {
    // The main stages are the same either way ...
    EXPECT_EQ(without_column(dir / "on" / run / "stages.csv", "wall_seconds"),
              without_column(dir / "off" / run / "stages.csv", "wall_seconds"))
        << run;
    for (const char* f : {"stage-013.contacts", "stage-013.positions"})
      EXPECT_EQ(read_text(dir / "on" / run / f), read_text(dir / "off" / run / f)) << run << " " << f;
    // ... off writes what it wrote before the option (no refine.csv, the old
    // checkpoint), on adds the refinement after the same checkpoint bytes.
    EXPECT_FALSE(fs::exists(dir / "off" / run / "refine.csv"));
    const std::string plain = read_text(dir / "off" / run / "checkpoint.bin");
    const std::string with = read_text(dir / "on" / run / "checkpoint.bin");
    ASSERT_GT(with.size(), plain.size());
    EXPECT_EQ(with.substr(0, plain.size()), plain);
    // The sub-stages lie inside the realization's own steepest stage pair.
    const auto stages = forcenet::io::read_csv_table(dir / "on" / run / "stages.csv");
    std::size_t best = 0;
    double slope = 0;
    for (std::size_t k = 1; k < stages.row_count(); ++k) {
      const double s = (stages.required(k, "Z") - stages.required(k - 1, "Z")) /
                       (stages.required(k, "rho") - stages.required(k - 1, "rho"));
      if (s > slope) {
        slope = s;
        best = k;
      }
    }
    const auto sub = forcenet::io::read_csv_table(dir / "on" / run / "refine.csv");
    ASSERT_GT(sub.row_count(), 0u) << run;
    const double lo_target = stages.required(best - 1, "target_rho"), hi_target = stages.required(best, "target_rho");
    std::size_t steps = 0;
    for (std::size_t j = 0; j < sub.row_count(); ++j) {
      EXPECT_EQ(sub.required(j, "lo_stage"), static_cast<double>(best - 1));
      EXPECT_EQ(sub.required(j, "lo_rho"), stages.required(best - 1, "rho"));
      EXPECT_EQ(sub.required(j, "hi_rho"), stages.required(best, "rho"));
      EXPECT_GT(sub.required(j, "rho"), sub.required(j, "lo_rho"));
      const double n = sub.required(j, "sub_stage");
      if (sub.text(j, "kind") == "probe") {
        // A probe: the stage from its lower end stopped inside the bracket.
        EXPECT_EQ(steps, 0u) << "probes come first";
        EXPECT_NEAR(sub.required(j, "target_rho"), lo_target + 0.0025 * n, 1e-6);
        EXPECT_LT(sub.required(j, "rho"), sub.required(j, "hi_rho"));
      } else {
        ++steps;
        EXPECT_EQ(n, static_cast<double>(steps));
        EXPECT_NEAR(sub.required(j, "target_rho"), n == 8 ? hi_target : lo_target + 0.0025 * n, 1e-6);
      }
    }
    EXPECT_GT(steps, 0u);
    EXPECT_GT(sub.required(0, "rho_J"), sub.required(0, "lo_rho"));
    EXPECT_LT(sub.required(0, "rho_J"), sub.required(0, "hi_rho"));
  }
  // The analysis: the same tables, and refine.csv beside them only when on.
  for (const char* name : kTables) {
    if (std::string(name) == "transitions.csv")
      EXPECT_EQ(table_without_times(dir / "on" / "tables" / name), table_without_times(dir / "off" / "tables" / name));
    else
      EXPECT_EQ(read_text(dir / "on" / "tables" / name), read_text(dir / "off" / "tables" / name)) << name;
  }
  EXPECT_FALSE(fs::exists(dir / "off" / "tables" / "refine.csv"));
  const auto refined = forcenet::io::read_csv_table(dir / "on" / "tables" / "refine.csv");
  ASSERT_EQ(refined.row_count(), 2u);
  for (std::size_t r = 0; r < 2; ++r) {
    EXPECT_EQ(refined.required(r, "refined"), 1.0);
    EXPECT_EQ(refined.required(r, "resolved"), 1.0);
    EXPECT_EQ(refined.required(r, "refine_step"), 0.0025);
    EXPECT_EQ(refined.required(r, "probes"), 3.0);  // bisection of 8 steps
    const double rj = refined.required(r, "rho_J");
    EXPECT_GT(rj, refined.required(r, "lo_rho"));
    EXPECT_LT(rj, refined.required(r, "hi_rho"));
    EXPECT_LE(refined.required(r, "refined_hi") - refined.required(r, "refined_lo"), 0.0025 + 1e-3);
  }
  const auto on = run_command(demo(kSmall + " --realizations 2 --analyze", dir / "on"));
  EXPECT_EQ(on.exit_code, 0);
  EXPECT_NE(on.out.find("rho_J refined (probes to 0.0025"), std::string::npos) << on.out;
  fs::remove_all(dir);
}

TEST(EnsembleCli, BadRefineStepExitsTwoAndWritesNothing) {
  const auto dir = scratch_dir("ensemble-refine-bad");
  for (const std::string& bad : {std::string(" --refine-step 0.02"), std::string(" --refine-step -1"),
                                 std::string(" --refine-step x")}) {
    for (const std::string& mode : {std::string(" --realizations 2"), std::string("")}) {
      const auto r = run_command(mode.empty() ? single_run(kTiny + bad, dir / "e") : demo(kTiny + mode + bad, dir / "e"));
      EXPECT_EQ(r.exit_code, 2) << bad << mode << ": " << r.err;
      EXPECT_EQ(count(r.err, "\n"), 1u) << bad << mode << ": " << r.err;
      EXPECT_FALSE(fs::exists(dir / "e")) << bad << mode;
    }
  }
  fs::remove_all(dir);
}

// Two compress-demo processes never write one directory at once: while
// another process holds DIR/.lock (as a running ensemble or run does), an
// ensemble or a single run there is refused with one line and exit 2 and
// leaves the directory as it was; once the lock is free the same command runs.
TEST(EnsembleCli, DirectoryInUseByAnotherProcessIsRefused) {
  const fs::path root = scratch_dir("ensemble-cli-lock");
  for (const bool ensemble : {true, false}) {
    const fs::path out = root / (ensemble ? "ens" : "run");
    fs::create_directories(out);
    const int fd = ::open((out / ".lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
    const std::string command = ensemble ? demo(kTiny + " --realizations 2", out) : single_run(kTiny, out);
    const auto refused = run_command(command);
    EXPECT_EQ(refused.exit_code, 2) << refused.err;
    EXPECT_NE(refused.err.find(out.string() + ": in use by another compress-demo"), std::string::npos) << refused.err;
    EXPECT_EQ(std::count(refused.err.begin(), refused.err.end(), '\n'), 1) << refused.err;
    std::size_t entries = 0;
    for (const auto& e : fs::directory_iterator(out)) entries += e.path().filename() == ".lock" ? 0 : 1;
    EXPECT_EQ(entries, 0u) << "a refused command wrote into " << out;
    ::close(fd);
    ran(command);
    EXPECT_TRUE(fs::exists(out / (ensemble ? "run-02/stages.csv" : "stages.csv")));
  }
  fs::remove_all(root);
}
