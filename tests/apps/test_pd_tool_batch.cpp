// pd-tool batch: outputs byte-identical to `pd-tool diagrams` on each file,
// whatever the thread count; directories expand to their *.contacts; a bad
// file is reported as FILE:LINE and makes the exit status non-zero without
// stopping the others.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "forcenet/io/contact_file.hpp"
#include "random_networks.hpp"

namespace {

namespace fs = std::filesystem;

struct Run {
  int status = -1;
  std::string err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

Run pd_tool(const std::string& args, const fs::path& dir) {
  const fs::path err = dir / "stderr.txt";
  const std::string cmd = std::string("'") + PD_TOOL + "' " + args + " 2> '" + err.string() + "'";
  const int raw = std::system(cmd.c_str());
  Run r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.err = slurp(err);
  return r;
}

class PdToolBatch : public ::testing::Test {
protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("forcenet-batch-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "in");
    // Networks of both dimensions and very different sizes, so threads finish out of order.
    for (int k = 0; k < 12; ++k) {
      forcenet::testing::RandomNetworkSpec spec;
      spec.dim = k % 2 ? 3 : 2;
      spec.particles = k % 4 == 0 ? 1500 : 40 + 30 * static_cast<std::size_t>(k);
      spec.mean_degree = spec.dim == 2 ? 4.0 : 6.0;
      spec.forces = k % 3 == 0 ? forcenet::testing::ForceLaw::Ties : forcenet::testing::ForceLaw::Exponential;
      const auto net = forcenet::testing::random_contact_network(spec, 100 + static_cast<std::uint64_t>(k));
      std::ofstream out(dir_ / "in" / ("net" + std::to_string(k) + ".contacts"));
      forcenet::io::write_contacts(out, net, "test_pd_tool_batch");
      names_.push_back("net" + std::to_string(k));
    }
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path in(const std::string& name) const { return dir_ / "in" / (name + ".contacts"); }

  fs::path dir_;
  std::vector<std::string> names_;
};

TEST_F(PdToolBatch, SameBytesAsSerialDiagramsAtAnyThreadCount) {
  fs::create_directories(dir_ / "serial");
  for (const auto& n : names_) {
    const auto r = pd_tool("diagrams '" + in(n).string() + "' --max-hom 1 -o '" + (dir_ / "serial" / (n + ".json")).string() + "'", dir_);
    ASSERT_EQ(r.status, 0) << r.err;
  }
  for (int jobs : {1, 2, 4}) {
    const fs::path out = dir_ / ("out" + std::to_string(jobs));
    const auto r = pd_tool("batch '" + (dir_ / "in").string() + "' --max-hom 1 --out-dir '" + out.string() +
                               "' -j " + std::to_string(jobs), dir_);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.err.find("12/12 files, 0 failed"), std::string::npos) << r.err;
    for (const auto& n : names_) {
      const auto expected = slurp(dir_ / "serial" / (n + ".json"));
      ASSERT_FALSE(expected.empty());
      EXPECT_EQ(slurp(out / (n + ".json")), expected) << n << " with " << jobs << " jobs";
    }
  }
}

TEST_F(PdToolBatch, ExplicitFilesFormatsAndBackends) {
  for (const char* backend : {"gudhi", "native"}) {
    const fs::path out = dir_ / backend;
    const auto r = pd_tool("batch '" + in("net1").string() + "' '" + in("net2").string() + "' --format csv --backend " +
                               backend + " --out-dir '" + out.string() + "'", dir_);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(fs::exists(out / "net1.csv"));
    EXPECT_TRUE(fs::exists(out / "net2.csv"));
    EXPECT_FALSE(fs::exists(out / "net3.csv"));
  }
  // CSV holds only the points: the two backends must agree byte for byte.
  EXPECT_EQ(slurp(dir_ / "gudhi" / "net1.csv"), slurp(dir_ / "native" / "net1.csv"));
  EXPECT_EQ(slurp(dir_ / "gudhi" / "net2.csv"), slurp(dir_ / "native" / "net2.csv"));
}

TEST_F(PdToolBatch, BadFilesAreReportedWithLineAndDoNotStopTheOthers) {
  {
    std::ofstream bad(dir_ / "in" / "bad.contacts");
    bad << "# a comment\n0 1 1.5\n2 3 not-a-force\n";
  }
  const fs::path out = dir_ / "out";
  const auto r = pd_tool("batch '" + (dir_ / "in").string() + "' '" + (dir_ / "missing.contacts").string() +
                             "' --out-dir '" + out.string() + "' -j 3", dir_);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("bad.contacts:3:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("missing.contacts"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("2 of 14 files failed"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out / "bad.json"));
  for (const auto& n : names_) EXPECT_TRUE(fs::exists(out / (n + ".json"))) << n;
  // Nothing half-written is left behind.
  for (const auto& entry : fs::directory_iterator(out))
    EXPECT_EQ(entry.path().extension(), ".json") << entry.path();
}

TEST_F(PdToolBatch, RefusesTwoInputsWithOneOutputName) {
  fs::create_directories(dir_ / "other");
  fs::copy_file(in("net0"), dir_ / "other" / "net0.contacts");
  const auto r = pd_tool("batch '" + in("net0").string() + "' '" + (dir_ / "other" / "net0.contacts").string() +
                             "' --out-dir '" + (dir_ / "out").string() + "'", dir_);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("would both write net0.json"), std::string::npos) << r.err;
}

TEST_F(PdToolBatch, EmptyDirectoryIsAnError) {
  fs::create_directories(dir_ / "empty");
  const auto r = pd_tool("batch '" + (dir_ / "empty").string() + "' --out-dir '" + (dir_ / "out").string() + "'", dir_);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("no *.contacts file"), std::string::npos) << r.err;
}

}  // namespace
