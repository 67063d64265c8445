// Atomic outputs under SIGKILL for every kind of file forcenet writes (issue 6,
// item 5): pd-tool's diagrams (JSON) and VTK PolyData, and compress-demo's
// stage snapshots, stages.csv and checkpoint. Each program is killed while the
// output's temporary is on disk; the previous version under the final name
// must be intact (byte for byte), and no partial file may carry the final
// name. pd-tool betti is test_kill_during_write.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <fstream>
#include <ostream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "kill_support.hpp"
#include "run_command.hpp"

namespace forcenet::testing {
namespace {

// A square lattice side x side with deterministic forces: every square is a
// loop, so the diagrams have ~side^2 points in H0 and in H1 (a few MB of JSON).
void write_lattice(const fs::path& contacts, const fs::path& positions, int side) {
  std::ofstream c(contacts), p(positions);
  c << "# square lattice " << side << " x " << side << "\n# dim 2\n# columns: i j force\n";
  p << "# columns: id x y r\n";
  unsigned state = 12345;
  auto force = [&] {
    state = state * 1103515245u + 12345u;
    return 0.05 + static_cast<double>((state >> 8) % 100000) / 50000.0;
  };
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x) {
      const int i = y * side + x;
      p << i << ' ' << x << ' ' << y << " 0.5\n";
      if (x + 1 < side) c << i << ' ' << i + 1 << ' ' << force() << '\n';
      if (y + 1 < side) c << i << ' ' << i + side << ' ' << force() << '\n';
    }
}

std::set<std::string> names_in(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.insert(e.path().filename().string());
  return out;
}

#ifdef PD_TOOL
class PdToolKill : public ::testing::Test {
protected:
  void SetUp() override {
    dir_ = scratch_dir("kill-outputs-pd-tool");
    input_ = dir_ / "lattice.contacts";
    write_lattice(input_, dir_ / "lattice.positions", 320);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Plants `previous` under `name`, kills pd-tool while it writes `name`, and
  // checks the directory afterwards.
  void check(const std::vector<std::string>& args, const std::string& name, const std::string& previous) {
    const fs::path target = dir_ / name;
    auto prepare = [&] {
      for (const auto& t : temporaries_of(dir_, name)) fs::remove(t);
      std::ofstream(target, std::ios::binary) << previous;
    };
    std::vector<std::string> argv{PD_TOOL};
    argv.insert(argv.end(), args.begin(), args.end());
    argv.insert(argv.end(), {input_.string(), "-o", target.string()});
    const auto r = kill_during_write_retrying(prepare, argv, dir_, name, [] { return true; });
    ASSERT_TRUE(r.killed && r.temporary_seen) << "pd-tool was not caught writing " << name;
    std::printf("%s: killed with %ju bytes in the temporary\n", name.c_str(), r.bytes);
    EXPECT_EQ(read_text(target), previous);
    const auto temps = temporaries_of(dir_, name);
    ASSERT_EQ(temps.size(), 1u);
    EXPECT_EQ(names_in(dir_), (std::set<std::string>{"lattice.contacts", "lattice.positions", name,
                                                    temps.front().filename().string()}));
    // The same command completes and replaces the target whole.
    std::string command = shell_quote(PD_TOOL);
    for (const auto& a : args) command += " " + shell_quote(a);
    command += " " + shell_quote(input_.string()) + " -o " + shell_quote(target.string());
    const auto done = run_command(command);
    ASSERT_EQ(done.exit_code, 0) << done.err;
    complete_ = read_text(target);
    EXPECT_GT(complete_.size(), std::max<std::size_t>(r.bytes, previous.size()));
  }

  fs::path dir_, input_;
  std::string complete_;
};

TEST_F(PdToolKill, DiagramsJson) {
  check({"diagrams"}, "diagrams.json", "{\"previous\":true}\n");
  EXPECT_EQ(complete_.back(), '\n');
  EXPECT_NE(complete_.find("\"diagrams\""), std::string::npos);
}

TEST_F(PdToolKill, DiagramsCsv) {
  check({"diagrams", "--format", "csv"}, "diagrams.csv", "dim,birth,death\n0,1,0.5\n");
  EXPECT_EQ(complete_.rfind("dim,birth,death\n", 0), 0u);
}

TEST_F(PdToolKill, VtkPolyData) {
  check({"vtk"}, "lattice.vtp", "<?xml version=\"1.0\"?>\n<VTKFile previous=\"1\"/>\n");
  EXPECT_NE(complete_.find("</VTKFile>"), std::string::npos);
}
#endif

#ifdef COMPRESS_DEMO
// compress-demo writes, after every stage: stage-NNN.contacts, then
// stage-NNN.positions, then stages.csv, then checkpoint.bin. A reference run
// gives the bytes every surviving file must have.
class CompressDemoKill : public ::testing::Test {
protected:
  static void SetUpTestSuite() {
    root_ = new fs::path(scratch_dir("kill-outputs-compress-demo"));
    const auto r = run_command(command(*root_ / "reference"));
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static void TearDownTestSuite() {
    fs::remove_all(*root_);
    delete root_;
  }
  static std::vector<std::string> args(const fs::path& out) {
    return {COMPRESS_DEMO, "--preset", "2d-hertz", "--size", "small", "--seed", "2", "--rho-max", "0.58",
            "--relax-window", "1000", "--no-topology", "--out-dir", out.string()};
  }
  static std::string command(const fs::path& out) {
    std::string c;
    for (const auto& a : args(out)) c += (c.empty() ? "" : " ") + shell_quote(a);
    return c;
  }
  // stages.csv without the wall-time column (the 15th), which differs between runs.
  static std::vector<std::string> rows_without_time(const std::string& csv) {
    std::vector<std::string> rows;
    std::istringstream in(csv);
    for (std::string line; std::getline(in, line);) {
      std::string kept;
      std::size_t field = 0, start = 0;
      for (std::size_t k = 0; k <= line.size(); ++k)
        if (k == line.size() || line[k] == ',') {
          if (field != 14) kept += line.substr(start, k - start) + ",";
          ++field;
          start = k + 1;
        }
      rows.push_back(kept);
    }
    return rows;
  }
  // Every file under its final name is the reference's (stages.csv: the
  // reference's first rows; checkpoint.bin: checked by resuming).
  static void check_survivors(const fs::path& out, std::size_t stages_done) {
    const auto reference = *root_ / "reference";
    for (const auto& name : names_in(out)) {
      if (name[0] == '.') continue;  // a temporary
      SCOPED_TRACE(name);
      if (name == "stages.csv") {
        const auto got = rows_without_time(read_text(out / name));
        const auto want = rows_without_time(read_text(reference / name));
        ASSERT_EQ(got.size(), stages_done + 1);  // header + one row per stage
        EXPECT_TRUE(std::equal(got.begin(), got.end(), want.begin()));
      } else if (name == "progress.txt") {
        // Where the run was when it died (times, pid): whole, not the reference's.
        EXPECT_NE(read_text(out / name).find("\nmax_rss_kb = "), std::string::npos);
      } else if (name != "checkpoint.bin") {
        EXPECT_EQ(read_text(out / name), read_text(reference / name));
      }
    }
    for (std::size_t s = 0; s < stages_done; ++s) {
      char stem[32];
      std::snprintf(stem, sizeof stem, "stage-%03zu", s);
      EXPECT_TRUE(fs::exists(out / (std::string(stem) + ".contacts"))) << stem;
      EXPECT_TRUE(fs::exists(out / (std::string(stem) + ".positions"))) << stem;
    }
  }
  // Kills a fresh run while it writes `name` in stage 2 (`ready`: stage 2's
  // previous files are on disk), then checks the survivors.
  static KillResult kill_in_stage_2(const std::string& name, const std::string& ready_file, const fs::path& out) {
    auto prepare = [&] { fs::remove_all(out); };
    return kill_during_write_retrying(prepare, args(out), out, name,
                                      [&] { return fs::exists(out / ready_file); }, 8);
  }
  // Stages whose snapshot is complete on disk.
  static std::size_t snapshots(const fs::path& out) {
    std::size_t n = 0;
    for (const auto& name : names_in(out))
      if (name.rfind("stage-", 0) == 0 && name.size() > 10 && name.substr(name.size() - 10) == ".positions") ++n;
    return n;
  }
  static fs::path* root_;
};
fs::path* CompressDemoKill::root_ = nullptr;

TEST_F(CompressDemoKill, StageSnapshot) {
  const auto out = *root_ / "snapshot";
  const auto r = kill_in_stage_2("stage-002.positions", "stage-002.contacts", out);
  ASSERT_TRUE(r.killed && r.temporary_seen) << "not caught writing stage-002.positions";
  std::printf("stage-002.positions: killed with %ju bytes in the temporary\n", r.bytes);
  EXPECT_FALSE(fs::exists(out / "stage-002.positions"));  // no partial file under the final name
  check_survivors(out, 2);
}

#ifdef KILL_SHIM
// Short writes (stages.csv is a few hundred bytes, written by one write() at
// close) cannot be caught by polling, so these kill at an exact point with an
// LD_PRELOAD shim (kill_on_write.c): in the middle of a write() into the
// temporary (half the buffer on disk), or just before the finished temporary
// is renamed over the final name. Each output is hit the third time it is
// written, i.e. in stage 2.
struct ShimCase {
  const char* name;  // the output's final name
  const char* at;    // "write" or "rename"
  int skip;          // writes of that name to let pass
};

// How gtest (and so ctest) shows a case.
void PrintTo(const ShimCase& c, std::ostream* os) { *os << c.name << " at " << c.at; }

class CompressDemoShimKill : public CompressDemoKill, public ::testing::WithParamInterface<ShimCase> {};

TEST_P(CompressDemoShimKill, PreviousOutputIntactAndResumable) {
  const ShimCase& c = GetParam();
  const std::string stem = std::string(c.name) + "-" + c.at;
  const auto out = *root_ / stem;
  fs::remove_all(out);
  const int status = run_with_environment(args(out), {"LD_PRELOAD=" KILL_SHIM, std::string("FORCENET_KILL_NAME=") + c.name,
                                                      std::string("FORCENET_KILL_AT=") + c.at,
                                                      "FORCENET_KILL_SKIP=" + std::to_string(c.skip)});
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "compress-demo was not killed: status " << status;
  const auto temps = temporaries_of(out, c.name);
  ASSERT_EQ(temps.size(), 1u) << "the kill did not come while " << c.name << " was being written";
  std::error_code ec;
  std::printf("%s, kill at %s: %ju bytes in the temporary\n", c.name, c.at, fs::file_size(temps.front(), ec));
  const std::string name = c.name;
  if (name == "stage-002.positions") {
    EXPECT_FALSE(fs::exists(out / name));  // no partial (or complete) file under the final name
    EXPECT_TRUE(fs::exists(out / "stage-002.contacts"));
    check_survivors(out, 2);
  } else if (name == "stages.csv") {
    EXPECT_EQ(snapshots(out), 3u);
    check_survivors(out, 2);  // the table of stages 0 and 1
  } else {
    EXPECT_EQ(snapshots(out), 3u);
    check_survivors(out, 3);
  }
  // Whatever checkpoint survived (stage 1's), resuming from it ends with the
  // reference's files, byte for byte.
  const auto resumed = run_command(command(out) + " --resume");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  for (const auto& f : names_in(*root_ / "reference"))
    if (f.rfind("stage-", 0) == 0) EXPECT_EQ(read_text(out / f), read_text(*root_ / "reference" / f)) << f;
  fs::remove_all(out);
}

INSTANTIATE_TEST_SUITE_P(Outputs, CompressDemoShimKill,
                         ::testing::Values(ShimCase{"stage-002.positions", "write", 0},
                                           ShimCase{"stage-002.positions", "rename", 0},
                                           ShimCase{"stages.csv", "write", 2}, ShimCase{"stages.csv", "rename", 2},
                                           ShimCase{"checkpoint.bin", "write", 2},
                                           ShimCase{"checkpoint.bin", "rename", 2}),
                         [](const ::testing::TestParamInfo<ShimCase>& info) {
                           std::string n = std::string(info.param.name) + "_" + info.param.at;
                           std::replace_if(n.begin(), n.end(), [](char ch) { return !std::isalnum(static_cast<unsigned char>(ch)); }, '_');
                           return n;
                         });
#endif
#endif

}  // namespace
}  // namespace forcenet::testing
