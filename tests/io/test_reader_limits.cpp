// A count read from a file cannot make a reader allocate (issue 27): every
// reader is given a header count of 10^18 (and 5e9) in a file of a few
// hundred bytes, and pd-tool runs under `ulimit -v 1000000` (1 GB of address
// space). It must exit 2 with one line naming the file, the line and the
// problem, in under a second. Before, `ITEM: NUMBER OF ENTRIES` went straight
// into reserve(): "out of memory" or "vector::reserve", exit 1. Now no reader
// reserves more rows than the rest of the file can hold (bytes left over the
// smallest row; a small cap for gzip data), and the block ends early.
#include <gtest/gtest.h>

#include <zlib.h>

#include <chrono>
#include <fstream>

#include "run_command.hpp"
#include "scratch_test.hpp"

namespace {

namespace fs = std::filesystem;
using forcenet::testing::run_command;
using forcenet::testing::shell_quote;

class ReaderLimits : public forcenet::testing::ScratchTest {
protected:
  fs::path write_gz(const std::string& name, const std::string& text) {
    const auto p = dir / name;
    gzFile f = gzopen(p.string().c_str(), "wb");
    gzwrite(f, text.data(), static_cast<unsigned>(text.size()));
    gzclose(f);
    return p;
  }

  struct Limited {
    forcenet::testing::CommandResult r;
    double seconds;
  };
  // `arguments` (already quoted) run with 1 GB of address space at most. Not
  // under AddressSanitizer, whose shadow memory alone needs terabytes of address
  // space: there a reserve() from a header count fails instead as an allocation
  // beyond ASan's largest (it aborts), so the test still catches it.
#if defined(__SANITIZE_ADDRESS__)
  static constexpr const char* kLimit = "";
  static constexpr double kSeconds = 5.0;
#else
  static constexpr const char* kLimit = "ulimit -v 1000000; ";
  static constexpr double kSeconds = 1.0;
#endif
  static Limited limited(const std::string& program, const std::string& arguments, const std::string& input = "") {
    const std::string inner = std::string(kLimit) + "exec " + shell_quote(program) + " " + arguments +
                              (input.empty() ? "" : " <" + shell_quote(input));
    const auto start = std::chrono::steady_clock::now();
    auto r = run_command("sh -c " + shell_quote(inner));
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return {r, s};
  }
  static void expect_refused(const Limited& l, const std::string& message) {
    EXPECT_EQ(l.r.exit_code, 2) << l.r.err;
    EXPECT_EQ(std::count(l.r.err.begin(), l.r.err.end(), '\n'), 1) << "one line: " << l.r.err;
    EXPECT_NE(l.r.err.find(message), std::string::npos) << l.r.err;
    EXPECT_LT(l.seconds, kSeconds);
    EXPECT_TRUE(l.r.out.empty());
  }
};

std::string local_dump(const std::string& count) {
  return "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ENTRIES\n" + count +
         "\nITEM: BOX BOUNDS pp pp pp\n0 10\n0 10\n-0.5 0.5\nITEM: ENTRIES index c_cid[1] c_cid[2] c_cpf[1] "
         "c_cpf[2] c_cpf[3] c_cpf[4] c_cpf[5]\n1 5 17 3 0 4 0 4\n";
}

std::string atom_dump(const std::string& count) {
  return "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n" + count +
         "\nITEM: BOX BOUNDS pp ff pp\n0 10\n0 10\n-0.5 0.5\nITEM: ATOMS id type x y z radius\n"
         "5 1 1.0 0.4 0 0.5\n17 1 2.0 0.45 0 0.5\n";
}

TEST_F(ReaderLimits, LammpsDumpLocalCount) {
  for (const std::string count : {"1000000000000000000", "5000000000", "9000000000000000000"}) {
    const auto p = write("huge.local", local_dump(count));
    // Nothing is reserved beyond what the file's size allows; the block ends early.
    const std::string message = ":10: truncated block: timestep 0 declares " + count + " rows (line 4) but the file ends after 1";
    expect_refused(limited(PD_TOOL, "summary " + shell_quote(p.string())), p.string() + message);
    // Standard input is held in memory: its size is known too.
    expect_refused(limited(PD_TOOL, "summary -", p.string()), "<stdin>" + message);
  }
}

TEST_F(ReaderLimits, LammpsDumpLocalCountGzip) {
  // The size of gzip data is not known before it is read: the reader reserves
  // little and finds the block short.
  const auto p = write_gz("huge.local.gz", local_dump("1000000000000000000"));
  expect_refused(limited(PD_TOOL, "summary " + shell_quote(p.string())),
                 p.string() + ":10: truncated block: timestep 0 declares 1000000000000000000 rows (line 4) but the file ends after 1");
}

TEST_F(ReaderLimits, LammpsAtomDumpCount) {
  const auto local = write("run.local", local_dump("1"));
  write("run.atoms", atom_dump("1000000000000000000"));
  expect_refused(limited(PD_TOOL, "summary " + shell_quote(local.string())),
                 (dir / "run.atoms").string() + ":11: truncated block: timestep 0 declares 1000000000000000000 rows (line 4) but the file ends after 2");
  // Gzip: the size is unknown, and an id of 10^12 must not size a flat id
  // table from the declared count.
  const auto gz_local = write("gz.local", local_dump("1"));
  write_gz("gz.atoms.gz", "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1000000000000000000\nITEM: BOX BOUNDS pp ff pp\n"
                          "0 10\n0 10\n-0.5 0.5\nITEM: ATOMS id type x y z radius\n1000000000000 1 1.0 0.4 0 0.5\n"
                          "17 1 2.0 0.45 0 0.5\n");
  expect_refused(limited(PD_TOOL, "summary " + shell_quote(gz_local.string())),
                 (dir / "gz.atoms.gz").string() + ":11: truncated block: timestep 0 declares 1000000000000000000 rows (line 4) but the file ends after 2");
}

TEST_F(ReaderLimits, FstatHugeNumbers) {
  // A .fstat block has no count; its numbers (time, indices) allocate nothing.
  const auto p = write("huge.fstat", "# 1e18 1\n# 0 0 0 1 1 1\n# 1 1 0 0 0 0\n"
                                     "1e18 1000000000000000 5000000000 0 0 0 0.1 0 1 0 1 0 0 0 0 0\n"
                                     "1e18 5000000000 1000000000000000 0 0 0 0.1 0 2 0 -1 0 0 0 0 0\n");
  expect_refused(limited(PD_TOOL, "summary " + shell_quote(p.string())),
                 p.string() + ":5: the two listings of the contact between particles 5000000000 and 1000000000000000 "
                              "disagree on the normal force");
}

TEST_F(ReaderLimits, ContactFileHugeIds) {
  // Contact files carry no count; ids of 10^18 go to a hash table, not a
  // table of 10^18 slots.
  const auto p = write("huge.contacts", "# forcenet contacts\n# dim 2\n1000000000000000000 5000000000 1\n"
                                        "5000000000 1000000000000000000 2\n");
  expect_refused(limited(PD_TOOL, "summary " + shell_quote(p.string())),
                 p.string() + ":4: contact between particles 1000000000000000000 and 5000000000 appears twice (first on line 3)");
}

TEST_F(ReaderLimits, ContactTableHugeIds) {
  const auto p = write("huge.csv", "a,b,f\n1000000000000000000,5000000000,1\n5000000000,1000000000000000000,2\n");
  expect_refused(limited(PD_TOOL, "summary --columns i=a,j=b,force=f " + shell_quote(p.string())),
                 p.string() + ":3: contact between particles 1000000000000000000 and 5000000000 appears twice (first on line 2)");
}

TEST_F(ReaderLimits, DiagramJsonCounts) {
  // Counts in a diagram file are metadata; nothing is sized by them, and one
  // that cannot be right is refused.
  const auto good = write("a.json", R"({"format": "forcenet-diagrams", "version": 1, "particles": 1000000000000000000,
    "contacts": 5000000000, "dim": 2, "diagrams": [{"dim": 0, "pairs": [[2, 1]], "essential": [3]}]})");
  const auto ok = limited(PD_TOOL, "distance " + shell_quote(good.string()) + " " + shell_quote(good.string()));
  EXPECT_EQ(ok.r.exit_code, 0) << ok.r.err;
  EXPECT_LT(ok.seconds, kSeconds);
  const auto bad = write("b.json", R"({"format": "forcenet-diagrams", "version": 1, "particles": 1e18,
    "dim": 2, "diagrams": [{"dim": 0, "pairs": [[2, 1]], "essential": [3]}]})");
  expect_refused(limited(PD_TOOL, "distance " + shell_quote(bad.string()) + " " + shell_quote(good.string())),
                 "particles: 1e+18 is not a non-negative integer");
}

}  // namespace
