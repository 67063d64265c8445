// End-to-end tests of `pd-tool distance` (pairs, matrices, series, contact
// and JSON inputs, errors), `pd-tool locate`, and the series plot script.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <set>

#include "pd_tool_fixture.hpp"

namespace forcenet::testing {
namespace {

const std::string kTool = pd_tool_path();
const std::string kPlot = std::string(FORCENET_SOURCE_DIR) + "/scripts/plot-distance-series.sh";
const std::string kRaw = " --normalize none --rattlers keep";

using PdToolDistance = PdToolTest;

// A: one cluster born at 3 (the third particle joins at once: no pair).
// B: clusters born at 2 and 1.5, the younger dying at 0.5.
const char* kA = "# dim 2\n1 2 3.0\n2 3 1.0\n";
const char* kB = "# dim 2\n1 2 2.0\n3 4 1.5\n2 3 0.5\n";

TEST_F(PdToolDistance, PairOfContactFilesMatchesTheClosedForm) {
  const auto a = write_arg("a.contacts", kA), b = write_arg("b.contacts", kB);
  // H0: essential 3 vs 2 (gap 1); the pair (1.5, 0.5) goes to the diagonal (0.5). H1 empty.
  auto r = tool("distance " + a + " " + b + kRaw);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "dim,distance\n0,1\n1,0\n");
  r = tool("distance " + a + " " + b + kRaw + " --metric wasserstein --p 1 --hom-dim 0");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "dim,distance\n0,1.5\n");
  r = tool("distance " + a + " " + b + kRaw + " --metric wasserstein --hom-dim 0");
  EXPECT_EQ(r.out, "dim,distance\n0,1.118033988749895\n");  // sqrt(1 + 0.25)
  // Capped: (3, 0) against (2, 0) and (1.5, 0.5): bottleneck 1 still.
  r = tool("distance " + a + " " + b + kRaw + " --essential cap --hom-dim 0");
  EXPECT_EQ(r.out, "dim,distance\n0,1\n");
}

TEST_F(PdToolDistance, DifferentEssentialCountsAreInfiniteUnlessCapped) {
  const auto a = write_arg("a.contacts", kA);
  const auto c = write_arg("c.contacts", "# dim 2\n1 2 3.0\n4 5 2.0\n");  // two clusters that never merge
  auto r = tool("distance " + a + " " + c + kRaw + " --hom-dim 0");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "dim,distance\n0,inf\n");
  r = tool("distance " + a + " " + c + kRaw + " --hom-dim 0 --essential cap");
  EXPECT_EQ(r.out, "dim,distance\n0,1\n");  // (2, 0) to the diagonal
}

TEST_F(PdToolDistance, DiagramJsonInputsGiveTheSameDistances) {
  const auto a = write_arg("a.contacts", kA), b = write_arg("b.contacts", kB);
  const auto aj = shell_quote((dir_ / "a.json").string()), bj = shell_quote((dir_ / "b.json").string());
  ASSERT_EQ(tool("diagrams " + a + kRaw + " -o " + aj).exit_code, 0);
  ASSERT_EQ(tool("diagrams " + b + kRaw + " -o " + bj).exit_code, 0);
  for (const std::string metric : {"bottleneck", "wasserstein"}) {
    const auto direct = tool("distance " + a + " " + b + kRaw + " --metric " + metric);
    const auto json = tool("distance " + aj + " " + bj + " --metric " + metric);
    const auto mixed = tool("distance " + aj + " " + b + kRaw + " --metric " + metric);
    ASSERT_EQ(direct.exit_code, 0) << direct.err;
    EXPECT_EQ(json.out, direct.out) << json.err;
    EXPECT_EQ(mixed.out, direct.out) << mixed.err;
  }
}

TEST_F(PdToolDistance, MatrixIsSymmetricAndParallelEqualsSerial) {
  std::string files;
  for (int k = 0; k < 6; ++k) {
    std::string net = "# dim 2\n";
    // A ring of 30 with chords i -- i+5 from even i, forces varying with k.
    for (int i = 0; i < 30; ++i) {
      net += std::to_string(i) + " " + std::to_string((i + 1) % 30) + " " + std::to_string(1.0 + ((i * (k + 3)) % 11) * 0.37) + "\n";
      if (i % 2 == 0)
        net += std::to_string(i) + " " + std::to_string((i + 5) % 30) + " " + std::to_string(0.5 + ((i + k) % 7) * 0.21) + "\n";
    }
    files += " " + write_arg("m" + std::to_string(k) + ".contacts", net);
  }
  const auto parallel = tool("distance" + files + " --metric wasserstein --essential cap --hom-dim 1");
  const auto serial = tool("distance" + files + " --metric wasserstein --essential cap --hom-dim 1 -j 1");
  ASSERT_EQ(parallel.exit_code, 0) << parallel.err;
  EXPECT_EQ(parallel.out, serial.out);
  const auto cells = csv_rows(parallel.out);
  ASSERT_EQ(cells.size(), 7u);
  EXPECT_EQ(cells[0][0], "file");
  for (std::size_t i = 1; i <= 6; ++i) {
    ASSERT_EQ(cells[i].size(), 7u);
    EXPECT_EQ(cells[i][i], "0");
    for (std::size_t j = 1; j <= 6; ++j) EXPECT_EQ(cells[i][j], cells[j][i]);
  }
  // Each entry is the pair distance.
  const auto pair = tool("distance" + files.substr(0, files.find(" ", 1)) + " " +
                         write_arg("m1.contacts", read_text(dir_ / "m1.contacts")) +
                         " --metric wasserstein --essential cap --hom-dim 1");
  EXPECT_EQ(pair.out, "dim,distance\n1," + cells[1][2] + "\n");
}

TEST_F(PdToolDistance, SeriesInNaturalOrderToPreviousAndFirst) {
  // Names sort as 1, 2, 10 naturally (as text: 1, 10, 2).
  write_arg("run/snap10.contacts", "# dim 2\n1 2 1.0\n2 3 0.5\n3 1 0.25\n");
  write_arg("run/snap2.contacts", kB);
  write_arg("run/snap1.contacts", kA);
  write_arg("run/notes.txt", "not a snapshot");
  const auto run = shell_quote((dir_ / "run").string());
  const auto r = tool("distance --series " + run + kRaw + " --three-cycles keep");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream in(r.out);
  std::string header, row0, row1, row2, extra;
  std::getline(in, header);
  std::getline(in, row0);
  std::getline(in, row1);
  std::getline(in, row2);
  EXPECT_FALSE(std::getline(in, extra));
  EXPECT_EQ(header, "index,file,H0_previous,H0_first,H1_previous,H1_first");
  EXPECT_EQ(row0, "0,snap1.contacts,,0,,0");
  EXPECT_EQ(row1, "1,snap2.contacts,1,1,0,0");
  // snap10: one cluster born at 1 (essential), one loop born at 0.25 (essential).
  // To snap2: essential 2 vs 1 (gap 1), (1.5, 0.5) to the diagonal: 1; H1: 1 vs 0 essential: inf.
  EXPECT_EQ(row2, "2,snap10.contacts,1,2,inf,inf");
  // The same pairs by the pair mode.
  const auto pair = tool("distance " + shell_quote((dir_ / "run/snap1.contacts").string()) + " " +
                         shell_quote((dir_ / "run/snap10.contacts").string()) + kRaw + " --three-cycles keep --hom-dim 0");
  EXPECT_EQ(pair.out, "dim,distance\n0,2\n");
}

TEST_F(PdToolDistance, SeriesPlot) {
  write_arg("run/s1.contacts", kA);
  write_arg("run/s2.contacts", kB);
  write_arg("run/s3.contacts", "# dim 2\n1 2 1.0\n2 3 0.5\n3 4 0.7\n4 1 0.25\n");
  const auto csv = shell_quote((dir_ / "series.csv").string());
  ASSERT_EQ(tool("distance --series " + shell_quote((dir_ / "run").string()) + kRaw + " -o " + csv).exit_code, 0);
  const auto png = dir_ / "series.png";
  const auto r = run_command("bash " + shell_quote(kPlot) + " " + csv + " " + shell_quote(png.string()) + " test");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto bytes = read_text(png);
  ASSERT_GT(bytes.size(), 1000u);
  EXPECT_EQ(bytes.substr(1, 3), "PNG");
  const auto bad = run_command("bash " + shell_quote(kPlot) + " " + write_arg("x.csv", "a,b\n1,2\n") + " " +
                               shell_quote((dir_ / "x.png").string()));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir_ / "x.png"));
}

TEST_F(PdToolDistance, BadInputIsOneLineAndExitTwo) {
  const auto a = write_arg("a.contacts", kA), b = write_arg("b.contacts", kB);
  expect_one_line_error(tool("distance " + a), "at least two inputs");
  expect_one_line_error(tool("distance " + a + " " + b + " --metric wasserstein --p 0.5"), "--p must be");
  expect_one_line_error(tool("distance " + a + " " + b + " --p 3"), "the bottleneck distance has none");
  expect_one_line_error(tool("distance " + a + " " + write_arg("bad.json", "{\"format\":\"forcenet-diagrams\",\n\"version\":1,\n]")),
                        "bad.json:3: invalid JSON");
  expect_one_line_error(tool("distance " + a + " " + write_arg("bad.contacts", "1 2 abc\n")), "bad.contacts:1: field 3");
  const auto aj = shell_quote((dir_ / "a.json").string());
  ASSERT_EQ(tool("diagrams " + a + kRaw + " -o " + aj).exit_code, 0);
  expect_one_line_error(tool("distance " + aj + " " + aj + " --hom-dim 2"), "has no H2 diagram");
  // Raw forces against mean-normalised ones.
  expect_one_line_error(tool("distance " + aj + " " + b), "compare like with like");
  expect_one_line_error(tool("distance --series " + shell_quote(dir_.string()) + " " + a), "not both");
  expect_one_line_error(tool("distance --series " + shell_quote((dir_ / "nothing").string())), "cannot open");
}

TEST_F(PdToolDistance, LocateClustersAndLoopsByOriginalId) {
  // Square 10-20-30-40 (forces 1..4) and the triangle 50-60-70 (6, 5, 0.5).
  const auto f = write_arg("sq.contacts", "# dim 2\n10 20 1.0\n20 30 2.0\n30 40 3.0\n40 10 4.0\n50 60 6.0\n60 70 5.0\n70 50 0.5\n");
  auto r = tool("locate " + f + kRaw + " --hom-dim 0 --top 5");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["format"], "forcenet-representatives");
  EXPECT_EQ(j["diagram_size"], 2);
  ASSERT_EQ(j["points"].size(), 2u);
  EXPECT_EQ(j["points"][0]["birth"], 6.0);
  EXPECT_EQ(j["points"][0]["essential"], true);
  EXPECT_EQ(j["points"][0]["cluster_at_birth"], nlohmann::json::parse("[50, 60]"));
  EXPECT_EQ(j["points"][0]["cluster_before_death"], nlohmann::json::parse("[50, 60, 70]"));
  EXPECT_EQ(j["points"][1]["cluster_before_death"], nlohmann::json::parse("[10, 20, 30, 40]"));
  r = tool("locate " + f + kRaw + " --hom-dim 1 --point 0");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["points"].size(), 1u);
  EXPECT_EQ(j["points"][0]["birth"], 1.0);
  const auto cycle = j["points"][0]["cycle"].get<std::vector<long long>>();
  EXPECT_EQ(std::set<long long>(cycle.begin(), cycle.end()), (std::set<long long>{10, 20, 30, 40}));
  // Consecutive ids around the square: 10-20-30-40 in one direction or the other.
  const auto at = std::find(cycle.begin(), cycle.end(), 10) - cycle.begin();
  const auto next = cycle[static_cast<std::size_t>((at + 1) % 4)];
  EXPECT_TRUE(next == 20 || next == 40);
  expect_one_line_error(tool("locate " + f + kRaw + " --hom-dim 1 --point 1"), "does not exist");
  expect_one_line_error(tool("locate " + f + kRaw), "give --point I or --top N");
}

}  // namespace
}  // namespace forcenet::testing
