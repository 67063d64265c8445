// Soak tests (issue 12, item 3; label `long`): pd-tool over 10^4 snapshots
// or files must use no more memory than over 10^2 (peak RSS within 10 %), and
// give the same numbers as one run per snapshot or file.
//
//   ctest --test-dir build/ci -L long -R Soak
//
// The inputs are generated: a LAMMPS dump local file with one small network
// per timestep (rings with chords, 40..71 particles, deterministic forces),
// and the same networks as separate contact files.
#include <gtest/gtest.h>

#include <sys/resource.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fcntl.h>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "run_command.hpp"

namespace forcenet::testing {
namespace {

namespace fs = std::filesystem;

// The contacts of snapshot k: (i, j, normal force, tangential force).
struct Row {
  int i, j;
  double fn, ft;
};

std::vector<Row> network(int k) {
  const int n = 40 + (k * 7) % 32;
  std::vector<Row> rows;
  unsigned state = static_cast<unsigned>(k) * 2654435761u + 17u;
  auto next = [&] {
    state = state * 1103515245u + 12345u;
    return static_cast<double>((state >> 8) % 100000) / 100000.0;
  };
  for (int i = 0; i < n; ++i) rows.push_back({i + 1, (i + 1) % n + 1, 0.05 + 2.0 * next(), 0.3 * next()});
  for (int i = 0; i + 5 < n; i += 4) rows.push_back({i + 1, i + 6, 0.05 + 2.0 * next(), 0.3 * next()});
  return rows;
}

void append_dump_block(std::ostream& out, int k) {
  const auto rows = network(k);
  out << "ITEM: TIMESTEP\n" << 1000L * k << "\nITEM: NUMBER OF ENTRIES\n" << rows.size()
      << "\nITEM: BOX BOUNDS pp pp pp\n0 100\n0 100\n-0.5 0.5\n"
         "ITEM: ENTRIES index c_cid[1] c_cid[2] c_cpf[1] c_cpf[2] c_cpf[3] c_cpf[4] c_cpf[5]\n";
  out.precision(17);
  int index = 1;
  for (const auto& r : rows) out << index++ << ' ' << r.i << ' ' << r.j << ' ' << r.fn << " 0 " << r.ft << " 0 " << r.ft << '\n';
}

void write_dump(const fs::path& file, int first, int count) {
  std::ofstream out(file);
  for (int k = first; k < first + count; ++k) append_dump_block(out, k);
}

void write_contacts(const fs::path& file, int k) {
  std::ofstream out(file);
  out << "# dim 2\n# columns: i j force\n";
  out.precision(17);
  for (const auto& r : network(k)) out << r.i << ' ' << r.j << ' ' << r.fn << '\n';
}

struct Measured {
  int exit_code = -1;
  long max_rss_kb = 0;
  double seconds = 0;
};

// Runs argv with stdout and stderr to files; the peak RSS is this child's own
// (wait4), not the largest of all children so far.
Measured run_measured(const std::vector<std::string>& argv, const fs::path& out, const fs::path& err) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const auto start = std::chrono::steady_clock::now();
  const pid_t child = ::fork();
  if (child == 0) {
    const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (o < 0 || e < 0) ::_exit(126);
    ::dup2(o, 1);
    ::dup2(e, 2);
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  Measured r;
  int status = 0;
  struct rusage usage {};
  if (child > 0 && ::wait4(child, &status, 0, &usage) == child) {
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    r.max_rss_kb = usage.ru_maxrss;
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

// A series row without its first two columns (the snapshot's index and its
// label, which names the file), so rows of different files compare.
std::string measures(const std::string& row) {
  const auto a = row.find(',');
  const auto b = row.find(',', a + 1);
  return b == std::string::npos ? row : row.substr(b + 1);
}

class Soak : public ::testing::Test {
protected:
  void SetUp() override {
    dir_ = scratch_dir(std::string("soak-") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

constexpr int kLong = 10000;
constexpr int kShort = 100;

TEST_F(Soak, SeriesOverTenThousandSnapshotsKeepsItsMemoryAndMatchesSingleSnapshotRuns) {
  write_dump(dir_ / "long.local", 0, kLong);
  write_dump(dir_ / "short.local", 0, kShort);
  auto series = [&](const fs::path& input, const fs::path& csv) {
    return run_measured({PD_TOOL, "series", input.string(), "--dim", "2", "-j", "2", "-q", "-o", csv.string()},
                        dir_ / "stdout", dir_ / "stderr");
  };
  const Measured small = series(dir_ / "short.local", dir_ / "short.csv");
  ASSERT_EQ(small.exit_code, 0) << read_text(dir_ / "stderr");
  const Measured big = series(dir_ / "long.local", dir_ / "long.csv");
  ASSERT_EQ(big.exit_code, 0) << read_text(dir_ / "stderr");
  std::printf("series: %d snapshots %ld kB peak RSS (%.1f s), %d snapshots %ld kB (%.1f s): ratio %.3f\n", kShort,
              small.max_rss_kb, small.seconds, kLong, big.max_rss_kb, big.seconds,
              static_cast<double>(big.max_rss_kb) / static_cast<double>(small.max_rss_kb));
  EXPECT_LE(big.max_rss_kb, small.max_rss_kb * 11 / 10) << "peak RSS grew by more than 10 %";

  const auto rows = lines_of(read_text(dir_ / "long.csv"));
  ASSERT_EQ(rows.size(), static_cast<std::size_t>(kLong + 1));
  // The short run is the long one's beginning.
  const auto short_rows = lines_of(read_text(dir_ / "short.csv"));
  ASSERT_EQ(short_rows.size(), static_cast<std::size_t>(kShort + 1));
  for (int k = 0; k <= kShort; ++k) EXPECT_EQ(measures(rows[k]), measures(short_rows[k])) << "row " << k;
  // Every 50th snapshot and the last, each run alone from a file of its own.
  std::vector<int> picked;
  for (int k = 0; k < kLong; k += 50) picked.push_back(k);
  picked.push_back(kLong - 1);
  for (const int k : picked) {
    const fs::path one = dir_ / "one.local", csv = dir_ / "one.csv";
    write_dump(one, k, 1);
    ASSERT_EQ(series(one, csv).exit_code, 0) << read_text(dir_ / "stderr");
    const auto alone = lines_of(read_text(csv));
    ASSERT_EQ(alone.size(), 2u);
    EXPECT_EQ(alone[0], rows[0]);
    EXPECT_EQ(measures(alone[1]), measures(rows[k + 1])) << "snapshot " << k;
  }
}

TEST_F(Soak, BatchOverTenThousandFilesKeepsItsMemoryAndMatchesSingleFileRuns) {
  fs::create_directories(dir_ / "long");
  fs::create_directories(dir_ / "short");
  for (int k = 0; k < kLong; ++k) {
    const std::string name = "snap-" + std::to_string(k) + ".contacts";
    write_contacts(dir_ / "long" / name, k);
    if (k < kShort) write_contacts(dir_ / "short" / name, k);
  }
  auto batch = [&](const std::string& which) {
    return run_measured({PD_TOOL, "batch", (dir_ / which).string(), "--out-dir", (dir_ / (which + "-out")).string(),
                         "-j", "2"},
                        dir_ / "stdout", dir_ / "stderr");
  };
  const Measured small = batch("short");
  ASSERT_EQ(small.exit_code, 0) << read_text(dir_ / "stderr");
  const Measured big = batch("long");
  ASSERT_EQ(big.exit_code, 0) << read_text(dir_ / "stderr");
  std::printf("batch: %d files %ld kB peak RSS (%.1f s), %d files %ld kB (%.1f s): ratio %.3f\n", kShort,
              small.max_rss_kb, small.seconds, kLong, big.max_rss_kb, big.seconds,
              static_cast<double>(big.max_rss_kb) / static_cast<double>(small.max_rss_kb));
  EXPECT_LE(big.max_rss_kb, small.max_rss_kb * 11 / 10) << "peak RSS grew by more than 10 %";

  std::size_t outputs = 0;
  for (const auto& e : fs::directory_iterator(dir_ / "long-out")) outputs += e.path().extension() == ".json";
  EXPECT_EQ(outputs, static_cast<std::size_t>(kLong));
  for (int k = 0; k < kShort; ++k) {
    const std::string name = "snap-" + std::to_string(k) + ".json";
    EXPECT_EQ(read_text(dir_ / "long-out" / name), read_text(dir_ / "short-out" / name)) << name;
  }
  // Every 50th file against `pd-tool diagrams` of that file alone.
  for (int k = 0; k < kLong; k += 50) {
    const std::string stem = "snap-" + std::to_string(k);
    const Measured one = run_measured({PD_TOOL, "diagrams", (dir_ / "long" / (stem + ".contacts")).string(), "-o",
                                  (dir_ / "one.json").string()},
                                 dir_ / "stdout", dir_ / "stderr");
    ASSERT_EQ(one.exit_code, 0) << read_text(dir_ / "stderr");
    EXPECT_EQ(read_text(dir_ / "long-out" / (stem + ".json")), read_text(dir_ / "one.json")) << stem;
  }
  const auto last = "snap-" + std::to_string(kLong - 1);
  ASSERT_EQ(run_measured({PD_TOOL, "diagrams", (dir_ / "long" / (last + ".contacts")).string(), "-o",
                          (dir_ / "one.json").string()},
                         dir_ / "stdout", dir_ / "stderr")
                .exit_code,
            0);
  EXPECT_EQ(read_text(dir_ / "long-out" / (last + ".json")), read_text(dir_ / "one.json"));
}

}  // namespace
}  // namespace forcenet::testing
