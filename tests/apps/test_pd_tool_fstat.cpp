// What pd-tool reports of a MercuryDPM .fstat input's signed normal forces
// and non-contact lines (issue 26): the `fstat` object of `summary` (JSON and
// text), absent for other inputs, and the single note `series` gives for a run.
#include <nlohmann/json.hpp>

#include "fstat_samples.hpp"
#include "pd_tool_fixture.hpp"

namespace forcenet::testing {
namespace {

namespace fs = std::filesystem;

// Time block t=0.5: the opening triangle with a liquid bridge (fstat_samples.hpp).
const std::string& kFirst = kFstatOpeningTriangle;
// Time block t=1: the same triangle with 1-2 and 0-2 both pulling, no bridge.
const std::string kSecond =
    "# 1 1\n# 0 0 0 4 4 0\n# 0.5 0.5 0 0 0 0\n"
    "1 0 1 1.5 1 0 0.01 0 3 4 1 0 0 0 1 0\n"
    "1 1 0 1.5 1 0 0.01 0 3 4 -1 0 0 0 -1 0\n"
    "1 1 2 2 1.5 0 0.002 0 -0.6 0.8 0 1 0 1 0 0\n"
    "1 2 1 2 1.5 0 0.002 0 -0.6 0.8 0 -1 0 -1 0 0\n"
    "1 0 2 1.5 1.5 0 0.01 0 -0.1 0.5 0 1 0 0 0 0\n"
    "1 2 0 1.5 1.5 0 0.01 0 -0.1 0.5 0 -1 0 0 0 0\n";

using PdToolFstat = PdToolTest;

nlohmann::json summary_json(const CommandResult& r) {
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return nlohmann::json::parse(r.out);
}

TEST_F(PdToolFstat, SummaryReportsNegativeNormalsAndDroppedLines) {
  const auto f = write_arg("run.fstat", kFirst);
  const auto j = summary_json(tool("summary --rattlers keep " + f));
  EXPECT_EQ(j.at("contacts"), 3);
  ASSERT_TRUE(j.contains("fstat")) << j.dump();
  const auto& s = j.at("fstat");
  EXPECT_EQ(s.at("normal"), "total");
  EXPECT_EQ(s.at("negative_normal_contacts"), 1);
  EXPECT_EQ(s.at("negative_normal_left_out"), 0);
  EXPECT_EQ(s.at("noncontact"), "drop");
  EXPECT_EQ(s.at("noncontact_lines"), 1);
  EXPECT_EQ(s.at("noncontact_lines_dropped"), 1);
  // The keys that were there before keep their order; fstat comes after them.
  EXPECT_LT(tool("summary " + f).out.find("\"b0_bins\""), tool("summary " + f).out.find("\"fstat\""));

  const auto signed_ = summary_json(tool("summary --rattlers keep --fstat-normal signed " + f)).at("fstat");
  EXPECT_EQ(signed_.at("normal"), "signed");
  EXPECT_EQ(signed_.at("negative_normal_contacts"), 1);
  EXPECT_EQ(signed_.at("negative_normal_left_out"), 1);

  // Kept, the bridge is a contact and its fn < 0 counts too.
  const auto keep = summary_json(tool("summary --rattlers keep --fstat-noncontact keep " + f));
  EXPECT_EQ(keep.at("contacts"), 4);
  EXPECT_EQ(keep.at("fstat").at("negative_normal_contacts"), 2);
  EXPECT_EQ(keep.at("fstat").at("noncontact_lines"), 1);
  EXPECT_EQ(keep.at("fstat").at("noncontact_lines_dropped"), 0);

  const auto text = tool("summary --format text --rattlers keep " + f);
  EXPECT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("\n  .fstat: 1 contacts with fn < 0 (--fstat-normal total, 0 left out), 1 non-contact lines "
                          "(--fstat-noncontact drop, 1 dropped)\n"),
            std::string::npos)
      << text.out;
}

TEST_F(PdToolFstat, SummaryOfAnFstatWithoutNegativesSaysZero) {
  // Applicable and counted: 0, not absent. Only the positive 0-1 pair.
  const auto f = write_arg("calm.fstat", kFirst.substr(0, kFirst.find("0.5 1 2")));
  const auto r = tool("summary --rattlers keep " + f);
  const auto j = summary_json(r);
  EXPECT_EQ(j.at("fstat").at("negative_normal_contacts"), 0);
  EXPECT_EQ(j.at("fstat").at("noncontact_lines"), 0);
  EXPECT_EQ(r.err, "");
}

TEST_F(PdToolFstat, SummaryOfOtherInputsHasNoFstatField) {
  const auto contacts = shell_quote((fs::path(FORCENET_SOURCE_DIR) / "examples" / "packing2d-rho080.contacts").string());
  const auto j = summary_json(tool("summary " + contacts));
  EXPECT_FALSE(j.contains("fstat")) << j.dump();
  const auto text = tool("summary --format text " + contacts);
  EXPECT_EQ(text.exit_code, 0) << text.err;
  EXPECT_EQ(text.out.find(".fstat"), std::string::npos) << text.out;
}

TEST_F(PdToolFstat, SeriesNotesTheRunOnceWhateverTheThreads) {
  const auto f = write_arg("run.fstat", kFirst + kSecond);
  for (const char* jobs : {"-j 1", "-j 2"}) {
    const auto r = tool(std::string("series -q --rattlers keep ") + jobs + " " + f);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(csv_rows(r.out).size(), 3u) << r.out;
    const std::string run = "pd-tool: " + path("run.fstat") + " (2 snapshots): ";
    EXPECT_EQ(r.err, run + "3 of 6 contacts have fn < 0 (a pulling normal force): their force is "
                           "sqrt(fn^2 + ft^2) (--fstat-normal total)\n" +
                         run + "1 interactions with a negative overlap (no contact) left out (--fstat-noncontact drop)\n")
        << jobs;
  }
  const auto signed_ = tool("series -q --rattlers keep --fstat-normal signed " + f);
  ASSERT_EQ(signed_.exit_code, 0) << signed_.err;
  EXPECT_NE(signed_.err.find("run.fstat (2 snapshots): 3 of 6 contacts have fn < 0 (a pulling normal force): left out "
                             "(--fstat-normal signed)\n"),
            std::string::npos)
      << signed_.err;
  // Nothing to say of a run without them.
  const auto calm = tool("series -q " + write_arg("calm.fstat", kFirst.substr(0, kFirst.find("0.5 1 2"))));
  EXPECT_EQ(calm.exit_code, 0) << calm.err;
  EXPECT_EQ(calm.err, "");
}

}  // namespace
}  // namespace forcenet::testing
