// compress-demo with bad parameters: exit code 2, exactly one line on stderr
// naming the parameter, nothing on stdout and no file in the output directory.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <ostream>
#include <string>

#include "run_command.hpp"

namespace forcenet::testing {
namespace {

namespace fs = std::filesystem;

struct BadCase {
  const char* args;
  const char* names;  // a word the message must contain
};

// How gtest (and so ctest) shows a case.
void PrintTo(const BadCase& c, std::ostream* os) { *os << c.args; }

class CompressDemoBadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(CompressDemoBadInput, ExitsTwoWithOneLineAndWritesNothing) {
  const BadCase& c = GetParam();
  const auto dir = scratch_dir("compress-demo-cli");
  const auto out = dir / "out";
  const auto r = run_command(std::string(COMPRESS_DEMO) + " --preset 2d-hertz --size small --no-topology --out-dir " +
                             shell_quote(out.string()) + " " + c.args);
  EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.err;
  // Exactly one error line, the last one, naming the parameter. (compress-demo
  // prints its unit banner before the simulation is built, so the errors found
  // by the simulation and the protocol follow a few banner lines.)
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.back(), '\n');
  const std::string body = r.err.substr(0, r.err.size() - 1);
  const std::string last = body.substr(body.rfind('\n') == std::string::npos ? 0 : body.rfind('\n') + 1);
  EXPECT_EQ(last.rfind("compress-demo: ", 0), 0u) << r.err;
  EXPECT_NE(last.find(c.names), std::string::npos) << r.err;
  std::size_t error_lines = 0;
  for (std::size_t at = 0; (at = r.err.find("compress-demo: ", at)) != std::string::npos; ++at)
    if (at == 0 || r.err[at - 1] == '\n') ++error_lines;
  EXPECT_EQ(error_lines, 1u) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  // No file anywhere under the output directory (an empty directory is tolerated).
  std::size_t files = 0;
  if (fs::exists(out))
    for (const auto& e : fs::recursive_directory_iterator(out))
      if (!e.is_directory()) ++files;
  EXPECT_EQ(files, 0u) << c.args;
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(
    Cli, CompressDemoBadInput,
    ::testing::Values(BadCase{"--dt -0.01", "dt"}, BadCase{"--dt nan", "dt"}, BadCase{"--dt 0.5", "stability bound"},
                      BadCase{"--mu -1", "mu"}, BadCase{"--mu nan", "mu"}, BadCase{"--restitution 2", "restitution"},
                      BadCase{"--restitution -0.5", "restitution"}, BadCase{"--rho-max 0.1", "rho_max"},
                      BadCase{"--rho-max 1.5", "rho_max"}, BadCase{"--mean-force-cap -1", "mean_force_cap"},
                      BadCase{"--zero-force-rule none", "--zero-force-rule"},
                      BadCase{"--zero-force-rule sticky", "--zero-force-rule"},
                      BadCase{"--tangential-damping -1", "--tangential-damping"},
                      BadCase{"--wall-friction maybe", "--wall-friction"},
                      BadCase{"--wall-speed-factor 0", "--wall-speed-factor"},
                      BadCase{"--wall-speed-factor x", "--wall-speed-factor"},
                      BadCase{"--start hexagonal", "--start"},
                      BadCase{"--damping-limit -0.1", "--damping-limit"},
                      BadCase{"--damping-limit of", "--damping-limit"}, BadCase{"--threads 0", "--threads"},
                      BadCase{"--threads 257", "--threads"}, BadCase{"--threads two", "--threads"},
                      BadCase{"--spring-at-cap sticky", "--spring-at-cap"},
                      BadCase{"--spring-at-cap", "--spring-at-cap"},
                      BadCase{"--slip-velocity rolling", "--slip-velocity"},
                      BadCase{"--wall-material steel", "--wall-material"}));

// "--damping-limit off", as the help says, is no cap: run.txt records 0.
// (A check-only validator once rewrote "off" where CLI11 does not keep it, so
// the option refused the word its help offers.)
TEST(CompressDemoCli, DampingLimitOffIsNoCap) {
  const auto dir = scratch_dir("compress-demo-damping-off");
  const auto out = dir / "out";
  const auto r = run_command(std::string(COMPRESS_DEMO) + " --preset 2d-hertz --size small --no-topology --stop-after 1 "
                             "--damping-limit off --dt 0.0035 --out-dir " + shell_quote(out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(read_text(out / "run.txt").find("\ndamping_limit = 0\n"), std::string::npos) << read_text(out / "run.txt");
  fs::remove_all(dir);
}

// The readings of the contact law: each is named in run.txt (a default run's
// run.txt has none of their lines), and a run started under one reading
// refuses to be resumed under another, or under the default, with one line
// and exit code 2.
TEST(CompressDemoCli, ReadingsAreRecordedAndResumeRefusesAnother) {
  const auto dir = scratch_dir("compress-demo-readings");
  const std::string base = std::string(COMPRESS_DEMO) + " --preset 2d-hertz --size small --no-topology --rho-max 0.62 "
                           "--relax-window 1000 --stop-after 1 --out-dir ";
  struct Reading {
    const char* flags;
    const char* line;
  };
  const Reading readings[] = {{"", nullptr},
                              {"--spring-at-cap none", "\nspring_at_cap = none\n"},
                              {"--spring-at-cap lammps", "\nspring_at_cap = lammps\n"},
                              {"--slip-velocity translational", "\nslip_velocity = translational\n"},
                              {"--wall-material plexiglass", "\nwall_model = own\n"}};
  for (std::size_t a = 0; a < std::size(readings); ++a) {
    const auto out = dir / ("out-" + std::to_string(a));
    const auto r = run_command(base + shell_quote(out.string()) + " " + readings[a].flags);
    ASSERT_EQ(r.exit_code, 0) << readings[a].flags << "\n" << r.err;
    const std::string run = read_text(out / "run.txt");
    for (const char* key : {"spring_at_cap", "slip_velocity", "wall_model"})
      if (readings[a].line == nullptr || std::string(readings[a].line).find(key) == std::string::npos)
        EXPECT_EQ(run.find(key), std::string::npos) << readings[a].flags << ": " << key << "\n" << run;
    if (readings[a].line != nullptr) EXPECT_NE(run.find(readings[a].line), std::string::npos) << run;
  }
  // Each run resumed under the next reading (the last under the default).
  for (std::size_t a = 0; a < std::size(readings); ++a) {
    const auto out = dir / ("out-" + std::to_string(a));
    const char* other = readings[(a + 1) % std::size(readings)].flags;
    const auto r = run_command(base + shell_quote(out.string()) + " --resume " + other);
    EXPECT_EQ(r.exit_code, 2) << readings[a].flags << " resumed with '" << other << "'\n" << r.err;
    EXPECT_NE(r.err.find("compress-demo: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("run.txt: the checkpoint was made with other parameters\n"), std::string::npos) << r.err;
    const std::string last = r.err.substr(r.err.find("compress-demo: "));
    EXPECT_EQ(std::count(last.begin(), last.end(), '\n'), 1) << r.err;
  }
  // ... and under its own reading it continues.
  const auto r = run_command(base + shell_quote((dir / "out-1").string()) + " --resume --spring-at-cap none");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  fs::remove_all(dir);
}

// --threads: the same stage files, byte for byte, and the same run.txt
// fingerprint (the count is not part of it), on 1 and 2 threads.
TEST(CompressDemoCli, TwoThreadsWriteTheFilesOfOne) {
  const auto dir = scratch_dir("compress-demo-threads");
  std::string text[2][3];
  for (int t = 0; t < 2; ++t) {
    const auto out = dir / ("out-" + std::to_string(t + 1));
    const auto r = run_command(std::string(COMPRESS_DEMO) + " --preset 2d-hertz --size small --no-topology --seed 4 "
                               "--rho-max 0.6 --relax-window 1000 --threads " + std::to_string(t + 1) +
                               " --out-dir " + shell_quote(out.string()));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    text[t][0] = read_text(out / "stage-005.contacts");
    text[t][1] = read_text(out / "stage-005.positions");
    const std::string run = read_text(out / "run.txt");
    text[t][2] = run.substr(0, run.find("build ="));
  }
  EXPECT_FALSE(text[0][0].empty());
  for (int k = 0; k < 3; ++k) EXPECT_TRUE(text[0][k] == text[1][k]) << "file " << k << " differs";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace forcenet::testing
