// One vocabulary for every pd-tool subcommand (issue 13): --dim spatial and
// --hom-dim homological, old spellings refused with a hint, -j everywhere
// threads exist, one threshold syntax, "did you mean", errors that name the
// option as typed; gzip and standard input; the dimension of a file without
// a header.
#include "pd_tool_fixture.hpp"

namespace forcenet::testing {
namespace {

const std::string kPacking2d = std::string(FORCENET_SOURCE_DIR) + "/examples/packing2d-rho085.contacts";
const std::string kPacking3d = std::string(FORCENET_SOURCE_DIR) + "/examples/packing3d-rho064.contacts";
const char* kSquare = "# dim 2\n10 20 1.0\n20 30 2.0\n30 40 3.0\n40 10 4.0\n";

using PdToolCli = PdToolTest;

// A contact file without its header: every line that starts with '#' dropped.
std::string without_comments(const std::string& text) {
  std::string kept;
  for (std::size_t k = 0; k < text.size();) {
    const auto end = std::min(text.find('\n', k), text.size() - 1);
    if (text[k] != '#') kept += text.substr(k, end - k + 1);
    k = end + 1;
  }
  return kept;
}

TEST_F(PdToolCli, MistypedSubcommandsAndOptionsGetDidYouMean) {
  expect_one_line_error(tool("summry x"), "unknown subcommand 'summry'; did you mean 'summary'?");
  expect_one_line_error(tool("dagrams x"), "did you mean 'diagrams'?");
  const auto file = write_arg("sq.contacts", kSquare);
  expect_one_line_error(tool("betti " + file + " --threshold 0,1"), "unknown option --threshold; did you mean --thresholds?");
  expect_one_line_error(tool("betti " + file + " --thresholds=0,1 --nromalize none"), "did you mean --normalize?");
}

TEST_F(PdToolCli, OldSpellingsAreRefusedWithTheNewOnes) {
  const auto file = write_arg("sq.contacts", kSquare);
  expect_one_line_error(tool("distance " + file + " " + file + " --serial"), "-j 1");
  expect_one_line_error(tool("locate " + file + " --space-dim 2 --top 1"), "--space-dim is now --dim");
  for (const std::string& command : {"locate " + file + " --dim 0 --top 1", "distance " + file + " " + file + " --dim 1",
                                     "diagrams " + file + " --dim 1"})
    expect_one_line_error(tool(command), "--hom-dim");
  // The new ones work: --hom-dim and a spatial --dim together.
  auto r = tool("distance " + file + " " + file + " --hom-dim 1 --dim 2");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "dim,distance\n1,0\n");
  r = tool("locate " + file + " --hom-dim 1 --top 1 --dim 2");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  // --hom-dim beyond the network is named as typed, not as --max-hom.
  expect_one_line_error(tool("distance " + file + " " + file + " --hom-dim 2"), "--hom-dim 2: ");
  r = tool("distance " + file + " " + file + " --hom-dim 2");
  EXPECT_EQ(r.err.find("--max-hom"), std::string::npos) << r.err;
}

TEST_F(PdToolCli, OneThresholdSyntaxEverywhereAndNoHugeNumbers) {
  const auto file = write_arg("sq.contacts", kSquare);
  for (const std::string& sub : {"betti", "stats", "series"}) {
    auto r = tool(sub + " " + file + " --normalize none --thresholds 0:3:1.5");
    EXPECT_EQ(r.exit_code, 0) << sub << ": " << r.err;
    r = tool(sub + " " + file + " -t 0.5,2");
    EXPECT_EQ(r.exit_code, 0) << sub << ": " << r.err;
    // The option as typed: -t stays -t, --thresholds stays --thresholds.
    expect_one_line_error(tool(sub + " " + file + " -t 0:x:1"), "-t: 'x' is not a number");
    expect_one_line_error(tool(sub + " " + file + " --thresholds 0:3:-1"), "--thresholds 0:3:-1: ");
    expect_one_line_error(tool(sub + " " + file + " --thresholds -1"), "non-negative");
  }
  // CLI11's own messages also name the option as typed.
  expect_one_line_error(tool("series " + file + " -j x"), "-j: ");
  expect_one_line_error(tool("series " + file + " --jobs x"), "--jobs: ");
  for (const std::string& bad : {"batch " + file + " -o " + shell_quote(path("o")) + " -j -1", "series " + file + " -j x",
                                 "vtk " + file + " -o x.vtp --snapshot -1"}) {
    const auto r = tool(bad);
    EXPECT_EQ(r.exit_code, 2) << bad;
    EXPECT_EQ(r.err.find("179769313486231570"), std::string::npos) << r.err;  // no DBL_MAX in full
    EXPECT_LT(r.err.size(), 200u) << r.err;
  }
}

TEST_F(PdToolCli, JobsAndTimingWhereverTheyApply) {
  const auto file = write_arg("sq.contacts", kSquare);
  const auto a = tool("distance " + file + " " + file + " " + file + " -j 1 --timing");
  const auto b = tool("distance " + file + " " + file + " " + file + " -j 3");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_EQ(a.out, b.out);
  EXPECT_NE(a.err.find("persistence"), std::string::npos) << a.err;
  for (const std::string& sub : {std::string("stats"), std::string("pdf"), std::string("locate --top 1"),
                                 "vtk -o " + shell_quote(path("n.vtp")), std::string("series")}) {
    const auto r = tool(sub + " " + file + " --timing --positions " + write_arg("sq.positions", "10 0 0 .5\n20 1 0 .5\n30 1 1 .5\n40 0 1 .5\n"));
    EXPECT_EQ(r.exit_code, 0) << sub << ": " << r.err;
    EXPECT_NE(r.err.find(" ms"), std::string::npos) << sub << ": " << r.err;
  }
}

TEST_F(PdToolCli, GzipAndStandardInputInEveryReader) {
  // Standard input has no companion positions: compare with --no-positions.
  const auto plain = tool("diagrams --no-positions " + shell_quote(kPacking2d));
  ASSERT_EQ(plain.exit_code, 0);
  const auto gz = path("p.contacts.gz");
  ASSERT_EQ(std::system(("gzip -c " + shell_quote(kPacking2d) + " > " + shell_quote(gz)).c_str()), 0);
  EXPECT_EQ(tool("diagrams --no-positions " + shell_quote(gz)).out, plain.out);
  // (run_command redirects the whole line's standard input: parentheses keep the pipe's.)
  const auto piped = run_command("(gzip -c " + shell_quote(kPacking2d) + " | " + shell_quote(pd_tool_path()) + " diagrams -)");
  EXPECT_EQ(piped.out, plain.out) << piped.err;
  const auto redirected = run_command("(" + shell_quote(pd_tool_path()) + " diagrams - < " + shell_quote(kPacking2d) + ")");
  EXPECT_EQ(redirected.out, plain.out) << redirected.err;
  // Diagram JSON from a pipe, into distance.
  const auto json = run_command("(" + shell_quote(pd_tool_path()) + " diagrams " + shell_quote(kPacking2d) + " | " +
                                shell_quote(pd_tool_path()) + " distance - " + shell_quote(kPacking2d) + ")");
  EXPECT_EQ(json.out, "dim,distance\n0,0\n1,0\n") << json.err;
  // A LAMMPS dump on standard input.
  const auto lammps = std::string(FORCENET_SOURCE_DIR) + "/examples/lammps-dump/steps/contacts.9000.local";
  const auto from_file = tool("summary " + shell_quote(lammps) + " --atoms " + shell_quote(lammps.substr(0, lammps.size() - 6) + ".atoms"));
  const auto from_pipe = run_command("(gzip -c " + shell_quote(lammps) + " | " + shell_quote(pd_tool_path()) +
                                     " summary - --atoms " + shell_quote(lammps.substr(0, lammps.size() - 6) + ".atoms") + ")");
  ASSERT_EQ(from_pipe.exit_code, 0) << from_pipe.err;
  EXPECT_EQ(from_pipe.out.substr(from_pipe.out.find("\"dim\"")), from_file.out.substr(from_file.out.find("\"dim\"")));
  // Bad gzip: one line naming the file.
  const auto cut = write("cut.contacts.gz", read_text(gz).substr(0, 4000));
  expect_one_line_error(tool("summary " + shell_quote(cut)), cut + ": truncated gzip data");
  const auto bad = run_command("(printf '\\037\\213garbage' | " + shell_quote(pd_tool_path()) + " summary -)");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("<stdin>: "), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("gzip"), std::string::npos) << bad.err;
}

TEST_F(PdToolCli, WithoutAHeaderTwoDimensionsAreAssumedAndSaidOrRefused) {
  // The 2D packing without its header or positions: analysed as 2D, one note.
  const auto flat = write_arg("flat.contacts", without_comments(read_text(kPacking2d)));
  auto r = tool("betti " + flat + " -t 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "threshold,B0,B1\n1,33,257\n");
  EXPECT_EQ(r.err, "pd-tool: note: " + path("flat.contacts") +
                       " has no '# dim' header or positions: analysed as 2D (--dim 3 for 3D)\n");
  // The 3D packing the same way: it cannot be planar, so pd-tool asks.
  const auto deep = write_arg("deep.contacts", without_comments(read_text(kPacking3d)));
  expect_one_line_error(tool("summary " + deep), "the network cannot be 2D");
  r = tool("summary " + deep + " --dim 3");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  // A K5 among five particles: 10 contacts > 3*5 - 6.
  std::string k5;
  for (int i = 1; i <= 5; ++i)
    for (int j = i + 1; j <= 5; ++j) k5 += std::to_string(i) + " " + std::to_string(j) + " 1\n";
  expect_one_line_error(tool("diagrams " + write_arg("k5.contacts", k5)), "10 contacts among 5 particles");
}

}  // namespace
}  // namespace forcenet::testing
