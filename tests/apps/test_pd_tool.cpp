// End-to-end tests of pd-tool: outputs, options, exit codes, and a one-line
// error with file:line (and no output file) for every kind of bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "pd_tool_fixture.hpp"

namespace forcenet::testing {
namespace {

const std::string kTool = pd_tool_path();

using PdTool = PdToolTest;

const char* kSquare =
    "# dim 2\n"
    "10 20 1.0\n20 30 2.0\n30 40 3.0\n40 10 4.0\n"
    "50 60 6.0\n60 70 5.0\n70 50 0.5\n";

TEST_F(PdTool, DiagramsJson) {
  const auto file = write("square.contacts", kSquare);
  const auto r = tool("diagrams " + shell_quote(file) + " --normalize none --rattlers keep");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["format"], "forcenet-diagrams");
  EXPECT_EQ(j["normalization"], "none");
  EXPECT_EQ(j["particles"], 7);
  EXPECT_EQ(j["contacts"], 7);
  ASSERT_EQ(j["diagrams"].size(), 2u);
  // Two components: the square (born 4) and the triangle (born 6): both essential.
  EXPECT_EQ(j["diagrams"][0]["essential"], nlohmann::json::parse("[6.0, 4.0]"));
  EXPECT_EQ(j["diagrams"][1]["essential"], nlohmann::json::parse("[1.0]"));
}

TEST_F(PdTool, DiagramsCsvAndGudhiToAFile) {
  const auto file = write("square.contacts", kSquare);
  const auto out = (dir_ / "d.csv").string();
  auto r = tool("diagrams " + shell_quote(file) + " --normalize none --format csv -o " + shell_quote(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(read_text(out), "dim,birth,death\n0,6,inf\n0,4,inf\n1,1,inf\n");
  r = tool("diagrams " + shell_quote(file) + " --normalize none --format gudhi --three-cycles keep");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "0 6 inf\n0 4 inf\n1 1 inf\n1 0.5 inf\n");
}

TEST_F(PdTool, BettiCsvOnAGrid) {
  const auto file = write("square.contacts", kSquare);
  const auto r = tool("betti " + shell_quote(file) + " --normalize none --thresholds 0:6:1.5");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "threshold,B0,B1\n0,2,1\n1.5,2,0\n3,2,0\n4.5,1,0\n6,0,0\n");
  const auto list = tool("betti " + shell_quote(file) + " --normalize none -t 0.99,1");
  EXPECT_EQ(list.out, "threshold,B0,B1\n0.99,2,1\n1,2,0\n");
}

TEST_F(PdTool, Summary) {
  const auto file = write("square.contacts", kSquare + std::string("10 x- 2\n"));
  const auto r = tool("summary " + shell_quote(file));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["particles"], 7);
  EXPECT_EQ(j["rattlers_removed"], 0);
  EXPECT_EQ(j["contacts"], 7);
  EXPECT_EQ(j["wall_contacts"], 1);
  EXPECT_DOUBLE_EQ(j["mean_force"].get<double>(), 21.5 / 7);
  EXPECT_EQ(j["betti_at_0"], nlohmann::json::parse("[2, 1]"));
  const double m = 21.5 / 7;
  EXPECT_NEAR(j["total_persistence"][0].get<double>(), 10.0 / m, 1e-12);
  EXPECT_NEAR(j["total_persistence"][1].get<double>(), 1.0 / m, 1e-12);
  // Births 6/m = 1.95 (medium) and 4/m = 1.30 (medium).
  EXPECT_EQ(j["b0_bins"]["medium"], 2);
  EXPECT_DOUBLE_EQ(j["b0_bins"]["medium_per_particle"].get<double>(), 2.0 / 7);
  const auto text = tool("summary --format text " + shell_quote(file));
  EXPECT_NE(text.out.find("B0 = 2, B1 = 1"), std::string::npos) << text.out;
}

TEST_F(PdTool, PositionsCompanionIsFoundAndSetsTheDimension) {
  const auto file = write("cage.contacts", "1 2 1\n2 3 1\n3 1 1\n");
  write("cage.positions", "1 0 0 0 0.5\n2 1 0 0 0.5\n3 0 1 0 0.5\n");
  auto r = tool("diagrams " + shell_quote(file));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["dim"], 3);
  r = tool("diagrams --no-positions " + shell_quote(file));
  EXPECT_EQ(nlohmann::json::parse(r.out)["dim"], 2);
}

TEST_F(PdTool, HelpOnEverySubcommand) {
  for (const char* sub : {"", "diagrams ", "betti ", "summary "}) {
    const auto r = tool(std::string(sub) + "--help");
    EXPECT_EQ(r.exit_code, 0) << sub;
    EXPECT_NE(r.out.find("--"), std::string::npos) << sub;
  }
  EXPECT_EQ(tool("--version").exit_code, 0);
}

struct BadInput {
  const char* name;
  const char* text;
  const char* message;  // expected stderr after "pd-tool: <file>"
};

TEST_F(PdTool, EveryBadInputGivesOneLineExitTwoAndNoOutput) {
  const BadInput cases[] = {
      {"non-numeric", "1 2 1\n1 3 abc\n", ":2: field 3: force 'abc' is not a number"},
      {"nan", "1 2 nan\n", ":1: field 3: force is NaN"},
      {"inf", "1 2 1\n2 3 inf\n", ":2: field 3: force 'inf' is infinite or out of range"},
      {"negative", "1 2 -1\n", ":1: field 3: force '-1' is negative"},
      {"self-contact", "1 2 1\n4 4 1\n", ":2: particle 4 is in contact with itself"},
      {"duplicate", "1 2 1\n2 1 3\n", ":2: contact between particles 1 and 2 appears twice (first on line 1)"},
      {"too-few-columns", "1 2\n", ":1: expected at least 3 fields (i j force), got 2"},
      {"empty", "", ": no contacts and no '# forcenet contacts' header (the file is empty or only comments); a network without contacts needs the header or a positions file"},
      {"unknown-wall", "1 2 1\n1 q+ 1\n", ":2: field 2: unknown wall name 'q+' (walls are x- x+ y- y+ z- z+)"},
  };
  for (const auto& c : cases) {
    const auto file = write(std::string(c.name) + ".contacts", c.text);
    for (const char* sub : {"diagrams", "betti", "summary"}) {
      const auto out = dir_ / (std::string(c.name) + "-" + sub + ".out");
      const auto r = tool(std::string(sub) + " " + shell_quote(file) + " -o " + shell_quote(out.string()));
      EXPECT_EQ(r.exit_code, 2) << c.name << " " << sub;
      EXPECT_EQ(r.err, "pd-tool: " + file + c.message + "\n") << c.name << " " << sub;
      EXPECT_EQ(r.out, "");
      EXPECT_FALSE(std::filesystem::exists(out)) << c.name << " " << sub;
    }
  }
  // Only the inputs are left: no output and no temporary file.
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir_), {}), static_cast<long>(std::size(cases)));
}

TEST_F(PdTool, UnreadableFileAndBadOptions) {
  auto r = tool("summary /nonexistent/x.contacts");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "pd-tool: /nonexistent/x.contacts: cannot open: No such file or directory\n");
  const auto file = write("ok.contacts", kSquare);
  for (const std::string& args : std::vector<std::string>{"diagrams " + shell_quote(file) + " --normalize median",
                                 "diagrams " + shell_quote(file) + " --dim 4",
                                 "diagrams " + shell_quote(file) + " --backend nonesuch",
                                 "diagrams " + shell_quote(file) + " --max-hom 3",
                                 "betti " + shell_quote(file) + " -t 0:1",
                                 "betti " + shell_quote(file) + " -t -1,2",
                                 std::string("diagrams"), std::string("frobnicate"), std::string()}) {
    r = tool(args);
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
  }
  r = tool("diagrams " + shell_quote(file) + " -o /nonexistent/dir/out.json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.rfind("pd-tool: /nonexistent/dir/out.json: cannot write", 0), 0u) << r.err;
}

}  // namespace
}  // namespace forcenet::testing
