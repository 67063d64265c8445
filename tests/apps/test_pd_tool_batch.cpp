// pd-tool batch: outputs byte-identical to `pd-tool diagrams` on each file,
// whatever the thread count; directories expand to their *.contacts; a bad
// file is reported as FILE:LINE and makes the exit status non-zero without
// stopping the others.
#include <gtest/gtest.h>


#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "forcenet/io/contact_file.hpp"
#include "pd_tool_fixture.hpp"
#include "random_networks.hpp"

namespace {

namespace fs = std::filesystem;
using forcenet::testing::shell_quote;

class PdToolBatch : public forcenet::testing::PdToolTest {
protected:
  void SetUp() override {
    PdToolTest::SetUp();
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
  fs::path in(const std::string& name) const { return dir_ / "in" / (name + ".contacts"); }

  std::vector<std::string> names_;
};

TEST_F(PdToolBatch, SameBytesAsSerialDiagramsAtAnyThreadCount) {
  fs::create_directories(dir_ / "serial");
  for (const auto& n : names_) {
    const auto r = tool("diagrams '" + in(n).string() + "' --max-hom 1 -o '" + (dir_ / "serial" / (n + ".json")).string() + "'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  for (int jobs : {1, 2, 4}) {
    const fs::path out = dir_ / ("out" + std::to_string(jobs));
    const auto r = tool("batch '" + (dir_ / "in").string() + "' --max-hom 1 --out-dir '" + out.string() +
                               "' -j " + std::to_string(jobs));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err.find("files,"), std::string::npos) << r.err;  // stderr is not a terminal: no progress line
    for (const auto& n : names_) {
      const auto expected = forcenet::testing::read_text(dir_ / "serial" / (n + ".json"));
      ASSERT_FALSE(expected.empty());
      EXPECT_EQ(forcenet::testing::read_text(out / (n + ".json")), expected) << n << " with " << jobs << " jobs";
    }
  }
}

TEST_F(PdToolBatch, ExplicitFilesFormatsAndBackends) {
  for (const char* backend : {"gudhi", "native"}) {
    const fs::path out = dir_ / backend;
    const auto r = tool("batch '" + in("net1").string() + "' '" + in("net2").string() + "' --format csv --backend " +
                               backend + " --out-dir '" + out.string() + "'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(fs::exists(out / "net1.csv"));
    EXPECT_TRUE(fs::exists(out / "net2.csv"));
    EXPECT_FALSE(fs::exists(out / "net3.csv"));
  }
  // CSV holds only the points: the two backends must agree byte for byte.
  EXPECT_EQ(forcenet::testing::read_text(dir_ / "gudhi" / "net1.csv"), forcenet::testing::read_text(dir_ / "native" / "net1.csv"));
  EXPECT_EQ(forcenet::testing::read_text(dir_ / "gudhi" / "net2.csv"), forcenet::testing::read_text(dir_ / "native" / "net2.csv"));
}

TEST_F(PdToolBatch, BadFilesAreReportedWithLineAndDoNotStopTheOthers) {
  {
    std::ofstream bad(dir_ / "in" / "bad.contacts");
    bad << "# a comment\n0 1 1.5\n2 3 not-a-force\n";
  }
  const fs::path out = dir_ / "out";
  const auto r = tool("batch '" + (dir_ / "in").string() + "' '" + (dir_ / "missing.contacts").string() +
                             "' --out-dir '" + out.string() + "' -j 3");
  EXPECT_NE(r.exit_code, 0);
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
  const auto r = tool("batch '" + in("net0").string() + "' '" + (dir_ / "other" / "net0.contacts").string() +
                             "' --out-dir '" + (dir_ / "out").string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("would both write net0.json"), std::string::npos) << r.err;
}

TEST_F(PdToolBatch, EmptyDirectoryIsAnError) {
  fs::create_directories(dir_ / "empty");
  const auto r = tool("batch '" + (dir_ / "empty").string() + "' --out-dir '" + (dir_ / "out").string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no *.contacts (or *.contacts.gz) file"), std::string::npos) << r.err;
}

TEST_F(PdToolBatch, ProgressIsOneUpdatingLineOnATerminal) {
  // script(1) gives pd-tool a terminal and records what it wrote there.
  const auto typescript = dir_ / "typescript";
  const std::string command = shell_quote(forcenet::testing::pd_tool_path()) + " batch " + shell_quote((dir_ / "in").string()) +
                              " -o " + shell_quote((dir_ / "out").string()) + " -j 2";
  const auto r = forcenet::testing::run_command("script -qec " + forcenet::testing::shell_quote(command) + " " +
                               forcenet::testing::shell_quote(typescript.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto text = forcenet::testing::read_text(typescript);
  // Between script's own first and last lines: the progress line alone.
  text = text.substr(text.find('\n') + 1);
  text = text.substr(0, text.rfind("Script done"));
  EXPECT_NE(text.find("\rpd-tool batch: 1/12 files, 0 failed\033[K"), std::string::npos) << text;
  EXPECT_NE(text.find("\rpd-tool batch: 12/12 files, 0 failed\033[K"), std::string::npos) << text;
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 2) << text;  // the progress line's end, and script's
}

}  // namespace

