// pd-tool's reader options (issue 26): --fstat-normal, --fstat-noncontact and
// --columns from the command line, their notes on stderr, and their place in
// every subcommand's --help next to --fstat-wall.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "fstat_samples.hpp"
#include "run_command.hpp"
#include "scratch_test.hpp"

namespace {

using forcenet::testing::run_command;
using forcenet::testing::shell_quote;

class PdToolReaders : public forcenet::testing::ScratchTest {
protected:
  // The file, shell-quoted for a command line.
  std::string write_arg(const std::string& name, const std::string& text) const {
    return shell_quote(write(name, text).string());
  }
  static forcenet::testing::CommandResult pd(const std::string& arguments) {
    return run_command(shell_quote(PD_TOOL) + " " + arguments);
  }
  static std::size_t contacts(const forcenet::testing::CommandResult& r) {
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return nlohmann::json::parse(r.out).at("contacts").get<std::size_t>();
  }
};

// The opening triangle with a liquid bridge (fstat_samples.hpp).
const std::string& kFstat = forcenet::testing::kFstatOpeningTriangle;

TEST_F(PdToolReaders, FstatNormalAndNoncontactChoices) {
  const auto f = write_arg("run.fstat", kFstat);
  const auto base = pd("summary --rattlers keep " + f);
  EXPECT_EQ(contacts(base), 3u);
  EXPECT_NE(base.err.find("run.fstat t=0.5: 1 of 3 contacts have fn < 0 (a pulling normal force): their force is "
                          "sqrt(fn^2 + ft^2) (--fstat-normal total)"),
            std::string::npos)
      << base.err;
  EXPECT_NE(base.err.find("run.fstat t=0.5: 1 interactions with a negative overlap (no contact) left out "
                          "(--fstat-noncontact drop)"),
            std::string::npos)
      << base.err;
  EXPECT_EQ(contacts(pd("summary --rattlers keep --fstat-normal signed " + f)), 2u);
  EXPECT_EQ(contacts(pd("summary --rattlers keep --fstat-normal clip " + f)), 3u);
  EXPECT_EQ(contacts(pd("summary --rattlers keep --fstat-noncontact keep " + f)), 4u);
  const auto refused = pd("summary --fstat-normal refuse " + f);
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("run.fstat:6: field 9: normal force '-0.6' is negative"), std::string::npos) << refused.err;
  EXPECT_EQ(std::count(refused.err.begin(), refused.err.end(), '\n'), 1);
  const auto bad = pd("summary --fstat-normal abs " + f);
  EXPECT_NE(bad.exit_code, 0);
  // A file without negative forces or bridges gets no note.
  const auto quiet = pd("summary " + write_arg("quiet.fstat", kFstat.substr(0, kFstat.find("0.5 1 2"))));
  EXPECT_EQ(quiet.exit_code, 0) << quiet.err;
  EXPECT_EQ(quiet.err, "");
}

TEST_F(PdToolReaders, ColumnsReadsAContactTable) {
  const auto csv = write_arg("lab.csv", "frame,ft,b,fn,a\n1,0.3,7,0.4,3\n1,0,9,1.5,7\n1,0.2,3,1,9\n");
  const auto r = pd("summary --rattlers keep --columns i=a,j=b,normal=fn,tangential=ft " + csv);
  EXPECT_EQ(contacts(r), 3u);
  // Without --columns the header line is no contact.
  EXPECT_EQ(pd("summary " + csv).exit_code, 2);
  const auto missing = pd("summary --columns i=a,j=c,force=fn " + csv);
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("lab.csv:1: no column 'c' (j) in the header (columns: frame, ft, b, fn, a)"),
            std::string::npos)
      << missing.err;
  const auto run = pd("series --columns i=a,j=b,force=fn " + write_arg("run.fstat", kFstat));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--columns: reads one contact table (FILE)"), std::string::npos) << run.err;
}

TEST_F(PdToolReaders, EverySubcommandWithFstatWallListsTheNewOptions) {
  std::size_t with_readers = 0;
  for (const char* sub : {"diagrams", "betti", "summary", "stats", "pdf", "batch", "series", "vtk", "distance",
                          "locate", "track"}) {
    const auto help = pd(std::string(sub) + " --help").out;
    if (help.find("--fstat-wall") == std::string::npos) continue;
    ++with_readers;
    for (const char* option : {"--fstat-normal TEXT:{total,signed,clip,refuse}=total", "--fstat-noncontact TEXT:{drop,keep}=drop",
                               "--columns TEXT ..."})
      EXPECT_NE(help.find(option), std::string::npos) << sub << " --help lacks " << option;
  }
  EXPECT_GE(with_readers, 8u);
}

}  // namespace
