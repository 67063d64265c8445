// Durable atomic writes and full disks, seen from the system calls (issue 12,
// items 1 and 4). The LD_PRELOAD shim io_shim.c logs every call on an
// output's temporary and on its directory, or makes the writes into one
// output fail with ENOSPC as a full file system does.
//
//  - Order: each output is written to its temporary (one or more write()),
//    the temporary is fsynced and closed, renamed over the final name, and
//    then the directory is fsynced; nothing touches the temporary after the
//    rename.
//  - Full disk: the program exits 1 with one line naming the file and "No
//    space left on device"; the old file under the final name keeps its bytes
//    and no temporary is left.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "run_command.hpp"

namespace forcenet::testing {
namespace {

namespace fs = std::filesystem;

// One line of the shim's log: "write NAME BYTES", "fsync NAME", ...
struct Call {
  std::string what, name;
};

std::vector<Call> read_log(const fs::path& log) {
  std::vector<Call> calls;
  std::ifstream in(log);
  for (std::string line; std::getline(in, line);) {
    std::istringstream fields(line);
    Call c;
    fields >> c.what >> c.name;
    calls.push_back(c);
  }
  return calls;
}

std::string render(const std::vector<Call>& calls) {
  std::string s;
  for (const auto& c : calls) s += c.what + " " + c.name + "\n";
  return s;
}

// Checks that the calls are a sequence of whole atomic writes, each
//   write NAME (one or more), fsync NAME, close NAME, rename NAME, fsync-dir DIR
// and returns the names in the order they were written. With `interleaved`
// (several threads writing), only each output's own calls must be in that
// order, and there must be one directory fsync per rename after it.
std::vector<std::string> atomic_writes(const std::vector<Call>& calls, const fs::path& dir, bool interleaved = false) {
  const std::string directory = fs::canonical(dir).string();
  std::vector<std::string> written;
  std::map<std::string, int> state;  // per output: 0 idle, 1 writing, 2 synced, 3 closed
  int renames_waiting_for_a_directory_sync = 0;
  for (std::size_t k = 0; k < calls.size(); ++k) {
    const Call& c = calls[k];
    const std::string where = "call " + std::to_string(k) + " (" + c.what + " " + c.name + ") in\n" + render(calls);
    if (c.what == "fsync-dir") {
      EXPECT_EQ(c.name, directory) << where;
      EXPECT_GT(renames_waiting_for_a_directory_sync, 0) << "a directory fsync without a rename before it: " << where;
      --renames_waiting_for_a_directory_sync;
      continue;
    }
    if (!interleaved) {
      EXPECT_EQ(renames_waiting_for_a_directory_sync, 0) << "the directory was not fsynced after the rename: " << where;
    }
    int& s = state[c.name];
    if (c.what == "write") {
      EXPECT_TRUE(s == 0 || s == 1) << "write after fsync: " << where;
      s = 1;
    } else if (c.what == "fsync") {
      EXPECT_EQ(s, 1) << "fsync of a temporary that was not written: " << where;
      s = 2;
    } else if (c.what == "close") {
      EXPECT_EQ(s, 2) << "closed without an fsync: " << where;
      s = 3;
    } else if (c.what == "rename") {
      EXPECT_EQ(s, 3) << "renamed before it was fsynced and closed: " << where;
      s = 0;
      written.push_back(c.name);
      ++renames_waiting_for_a_directory_sync;
    } else {
      ADD_FAILURE() << "unknown call " << where;
    }
  }
  EXPECT_EQ(renames_waiting_for_a_directory_sync, 0) << "the directory was not fsynced after the last rename";
  for (const auto& [name, s] : state) EXPECT_EQ(s, 0) << name << " was left unfinished";
  return written;
}

std::vector<std::string> temporaries_in(const fs::path& dir) {
  std::vector<std::string> found;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().find(".tmp.") != std::string::npos) found.push_back(e.path().string());
  return found;
}

std::string last_line(const std::string& text) {
  if (text.empty()) return {};
  const std::string s = text.back() == '\n' ? text.substr(0, text.size() - 1) : text;
  const auto cut = s.rfind('\n');
  return cut == std::string::npos ? s : s.substr(cut + 1);
}

// A network on n particles: a ring plus chords, deterministic forces.
void write_network(const fs::path& file, int n, unsigned seed) {
  std::ofstream out(file);
  out << "# dim 2\n# columns: i j force\n";
  unsigned state = seed * 2654435761u + 1;
  auto force = [&] {
    state = state * 1103515245u + 12345u;
    return 0.05 + static_cast<double>((state >> 8) % 100000) / 40000.0;
  };
  for (int i = 0; i < n; ++i) out << i << ' ' << (i + 1) % n << ' ' << force() << '\n';
  for (int i = 0; i + 7 < n; i += 3) out << i << ' ' << i + 7 << ' ' << force() << '\n';
}

// Companion positions for write_network (pd-tool vtk needs them): a circle.
void write_positions(const fs::path& file, int n) {
  std::ofstream out(file);
  out << "# columns: id x y r\n";
  for (int i = 0; i < n; ++i) {
    const double a = 6.283185307179586 * i / n;
    out << i << ' ' << n * std::cos(a) << ' ' << n * std::sin(a) << " 0.5\n";
  }
}

class Shim : public ::testing::Test {
protected:
  void SetUp() override {
    dir_ = scratch_dir(std::string("durable-") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    log_ = dir_ / "calls.log";
    input_ = dir_ / "network.contacts";
    write_network(input_, 400, 1);
    write_positions(dir_ / "network.positions", 400);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // The command with the tracing shim in front.
  std::string traced(const std::string& command) const {
    return "env LD_PRELOAD=" + shell_quote(IO_SHIM) + " FORCENET_SHIM_LOG=" + shell_quote(log_.string()) + " " +
           command;
  }
  // The command with writes into `name` failing with ENOSPC after `after` bytes.
  static std::string full_disk(const std::string& name, const std::string& command, long after = 0, int skip = 0) {
    return "env LD_PRELOAD=" + shell_quote(IO_SHIM) + " FORCENET_SHIM_ENOSPC=" + shell_quote(name) +
           " FORCENET_SHIM_ENOSPC_AFTER=" + std::to_string(after) + " FORCENET_SHIM_ENOSPC_SKIP=" +
           std::to_string(skip) + " " + command;
  }
  std::vector<Call> calls() const { return read_log(log_); }

  fs::path dir_, log_, input_;
};

#ifdef PD_TOOL
const std::string kTool = shell_quote(PD_TOOL);

TEST_F(Shim, PdToolDiagramsIsWrittenFsyncedRenamedAndItsDirectoryFsynced) {
  const fs::path out = dir_ / "out" / "diagrams.json";
  fs::create_directories(out.parent_path());
  const auto r = run_command(traced(kTool + " diagrams " + shell_quote(input_.string()) + " -o " +
                                    shell_quote(out.string())));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto log = calls();
  EXPECT_EQ(atomic_writes(log, out.parent_path()), std::vector<std::string>{"diagrams.json"});
  ASSERT_GE(log.size(), 5u);
  EXPECT_EQ(log.back().what, "fsync-dir");
}

TEST_F(Shim, ALargeOutputIsWholeBeforeItsFsyncAndAReplacedOneTheSame) {
  // 3*10^5 rows of Betti numbers: many write() calls, all before the fsync.
  const fs::path out = dir_ / "betti.csv";
  std::ofstream(out) << "old\n";
  const auto r = run_command(traced(kTool + " betti " + shell_quote(input_.string()) +
                                    " --thresholds 0:3:0.00001 -o " + shell_quote(out.string())));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto log = calls();
  EXPECT_EQ(atomic_writes(log, dir_), std::vector<std::string>{"betti.csv"});
  const auto writes = std::count_if(log.begin(), log.end(), [](const Call& c) { return c.what == "write"; });
  EXPECT_GT(writes, 10);
  EXPECT_GT(fs::file_size(out), 3000000u);
}

TEST_F(Shim, EveryOutputOfAParallelBatchIsDurable) {
  std::vector<std::string> inputs;
  for (int k = 0; k < 24; ++k) {
    const fs::path f = dir_ / "in" / ("net-" + std::to_string(k) + ".contacts");
    fs::create_directories(f.parent_path());
    write_network(f, 60 + 7 * k, static_cast<unsigned>(k));
  }
  const fs::path out = dir_ / "diagrams";
  const auto r = run_command(traced(kTool + " batch " + shell_quote((dir_ / "in").string()) + " --out-dir " +
                                    shell_quote(out.string()) + " -j 2"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto written = atomic_writes(calls(), out, /*interleaved=*/true);
  std::sort(written.begin(), written.end());
  std::vector<std::string> expected;
  for (int k = 0; k < 24; ++k) expected.push_back("net-" + std::to_string(k) + ".json");
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(written, expected);
}

TEST_F(Shim, BatchSyncAtEndSyncsOnceInsteadOfPerOutput) {
  for (int k = 0; k < 12; ++k) {
    const fs::path f = dir_ / "in" / ("net-" + std::to_string(k) + ".contacts");
    fs::create_directories(f.parent_path());
    write_network(f, 60 + 7 * k, static_cast<unsigned>(k));
  }
  const fs::path out = dir_ / "diagrams", reference = dir_ / "reference";
  auto r = run_command(kTool + " batch " + shell_quote((dir_ / "in").string()) + " --out-dir " +
                       shell_quote(reference.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_command(traced(kTool + " batch " + shell_quote((dir_ / "in").string()) + " --out-dir " +
                         shell_quote(out.string()) + " -j 2 --sync-at-end"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto log = calls();
  const auto count = [&](const char* what) {
    return std::count_if(log.begin(), log.end(), [&](const Call& c) { return c.what == what; });
  };
  EXPECT_EQ(count("fsync"), 0) << render(log);
  EXPECT_EQ(count("syncfs"), 1) << render(log);
  ASSERT_FALSE(log.empty());
  EXPECT_EQ(log.back().what, "fsync-dir") << render(log);  // the directory last, after the syncfs
  EXPECT_EQ(count("rename"), 12);
  for (int k = 0; k < 12; ++k) {
    const std::string name = "net-" + std::to_string(k) + ".json";
    EXPECT_EQ(read_text(out / name), read_text(reference / name)) << name;
  }
}

// pd-tool commands with -o, each on a full disk: exit 1, one line, the old
// file intact, no temporary left.
struct FullDiskCase {
  std::string label;
  std::string args;  // between the subcommand's input and -o
  std::string subcommand;
  long after;  // bytes the disk takes before it is full
};

void PrintTo(const FullDiskCase& c, std::ostream* os) { *os << c.label; }

class PdToolFullDisk : public Shim, public ::testing::WithParamInterface<FullDiskCase> {};

TEST_P(PdToolFullDisk, ExitsOneWithOneLineAndKeepsTheOldFile) {
  const auto& c = GetParam();
  const fs::path out = dir_ / "result.out";
  const std::string old = "the previous result\n";
  std::ofstream(out) << old;
  const auto r = run_command(full_disk("result.out", kTool + " " + c.subcommand + " " + shell_quote(input_.string()) +
                                                         " " + c.args + " -o " + shell_quote(out.string()),
                                       c.after));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  // The error is one line, the last; notes may come before it.
  const auto error = last_line(r.err);
  EXPECT_EQ(error, "pd-tool: " + out.string() + ": write failed: No space left on device") << r.err;
  EXPECT_EQ(r.err.find("No space"), r.err.rfind("No space")) << r.err;
  EXPECT_EQ(read_text(out), old);
  EXPECT_EQ(temporaries_in(dir_), std::vector<std::string>{});
}

INSTANTIATE_TEST_SUITE_P(
    Commands, PdToolFullDisk,
    ::testing::Values(FullDiskCase{"diagrams_json_at_once", "", "diagrams", 0},
                      FullDiskCase{"diagrams_csv_part_way", "--format csv", "diagrams", 4000},
                      FullDiskCase{"betti_part_way", "--thresholds 0:3:0.00001", "betti", 200000},
                      FullDiskCase{"summary", "", "summary", 0},
                      FullDiskCase{"stats", "--thresholds 0:3:0.01", "stats", 1000},
                      FullDiskCase{"series", "-q", "series", 10},
                      FullDiskCase{"vtk", "", "vtk", 3000}),
    [](const auto& info) { return info.param.label; });

TEST_F(Shim, BatchOnAFullDiskExitsOneNamesTheFileAndKeepsItsOldVersion) {
  for (int k = 0; k < 6; ++k) {
    const fs::path f = dir_ / "in" / ("net-" + std::to_string(k) + ".contacts");
    fs::create_directories(f.parent_path());
    write_network(f, 80 + k, static_cast<unsigned>(k));
  }
  const fs::path out = dir_ / "diagrams";
  fs::create_directories(out);
  std::ofstream(out / "net-3.json") << "{\"old\":true}\n";
  const auto r = run_command(full_disk("net-3.json", kTool + " batch " + shell_quote((dir_ / "in").string()) +
                                                         " --out-dir " + shell_quote(out.string()) + " -j 2"));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("net-3.json: write failed: No space left on device"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("1 of 6 files failed"), std::string::npos) << r.err;
  EXPECT_EQ(read_text(out / "net-3.json"), "{\"old\":true}\n");
  for (int k : {0, 1, 2, 4, 5}) EXPECT_TRUE(fs::is_regular_file(out / ("net-" + std::to_string(k) + ".json"))) << k;
  EXPECT_EQ(temporaries_in(dir_), std::vector<std::string>{});
}
#endif

#ifdef COMPRESS_DEMO
// A small 2D run, stopped after its first stage; the tests continue it with
// --resume, so there is an old checkpoint and an old stages.csv to keep.
class CompressDemoShim : public Shim {
protected:
  std::string command(const fs::path& out) const {
    return shell_quote(COMPRESS_DEMO) +
           " --preset 2d-hertz --size small --seed 3 --rho-max 0.56 --relax-window 1000 --no-topology --out-dir " +
           shell_quote(out.string());
  }
  void run_first_stage(const fs::path& out) {
    const auto r = run_command(command(out) + " --stop-after 1");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    ASSERT_TRUE(fs::is_regular_file(out / "checkpoint.bin"));
  }
};

TEST_F(CompressDemoShim, EverySnapshotTableAndCheckpointIsDurable) {
  const fs::path out = dir_ / "run";
  run_first_stage(out);
  const auto r = run_command(traced(command(out) + " --resume --stop-after 2"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto written = atomic_writes(calls(), out);
  const std::set<std::string> names(written.begin(), written.end());
  for (const char* name : {"stage-002.contacts", "stage-002.positions", "stages.csv", "checkpoint.bin"})
    EXPECT_TRUE(names.count(name)) << name << " was not written atomically; wrote:\n" << render(calls());
}

class CompressDemoFullDisk : public CompressDemoShim, public ::testing::WithParamInterface<std::string> {};

TEST_P(CompressDemoFullDisk, ExitsOneWithAClearLineAndKeepsTheOldFile) {
  const std::string name = GetParam();
  const fs::path out = dir_ / "run";
  run_first_stage(out);
  // The stage-2 snapshot does not exist yet: plant an old one to be kept.
  if (!fs::exists(out / name)) std::ofstream(out / name) << "an older file of this name\n";
  const std::string old = read_text(out / name);
  const auto r = run_command(full_disk(name, command(out) + " --resume --stop-after 2", 100));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  // The run's progress lines come first; the error is the last line.
  const std::string last = last_line(r.err);
  EXPECT_NE(last.find(name), std::string::npos) << r.err;
  EXPECT_NE(last.find("No space left on device"), std::string::npos) << r.err;
  EXPECT_EQ(read_text(out / name), old);
  EXPECT_EQ(temporaries_in(dir_), std::vector<std::string>{});
  // Once there is room again, --resume continues from the intact checkpoint.
  const auto again = run_command(command(out) + " --resume --stop-after 2");
  EXPECT_EQ(again.exit_code, 0) << again.err;
  EXPECT_TRUE(fs::is_regular_file(out / "stage-002.positions"));
}

INSTANTIATE_TEST_SUITE_P(Outputs, CompressDemoFullDisk,
                         ::testing::Values("checkpoint.bin", "stages.csv", "stage-002.contacts",
                                           "stage-002.positions"),
                         [](const auto& info) {
                           std::string s = info.param;
                           std::replace_if(s.begin(), s.end(), [](char ch) { return !std::isalnum(ch); }, '_');
                           return s;
                         });
#endif

}  // namespace
}  // namespace forcenet::testing
