// The pages about pd-tool tell the truth about it:
// - their code blocks run as every page's do (tests/docs, ctest docs.README,
//   docs.cli, ...: each command exits 0 and prints what its `#>` lines quote);
// - docs/cli.md's table "Options shared by every subcommand" says, for each
//   option, exactly which subcommands' --help list it;
// - docs/how-to-compare.md says why `--essential match` is the default, and
//   the default's inf is explained on stderr.
#include <algorithm>
#include <map>
#include <regex>
#include <set>
#include <utility>
#include <sstream>

#include "pd_tool_fixture.hpp"

namespace forcenet::testing {
namespace {

namespace fs = std::filesystem;

const fs::path kSource = FORCENET_SOURCE_DIR;
const std::vector<std::string> kSubcommands{"diagrams", "betti", "summary", "stats", "pdf",
                                            "batch",    "series", "vtk",    "distance", "locate", "track"};

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

using Readme = PdToolTest;

// Splits a Markdown table row on the | that are not escaped.
std::vector<std::string> cells(const std::string& row) {
  std::vector<std::string> out;
  std::string cell;
  for (std::size_t k = 1; k < row.size(); ++k) {
    if (row[k] == '|' && row[k - 1] != '\\') {
      out.push_back(cell);
      cell.clear();
    } else {
      cell += row[k];
    }
  }
  return out;
}

std::set<std::string> subcommands_of(std::string text) {
  text.erase(std::remove(text.begin(), text.end(), '`'), text.end());
  text.erase(0, text.find_first_not_of(' '));
  text.erase(text.find_last_not_of(' ') + 1);
  std::set<std::string> all(kSubcommands.begin(), kSubcommands.end());
  std::set<std::string> listed;
  const bool but = text.rfind("all but ", 0) == 0;
  if (text == "all") return all;
  std::istringstream in(but ? text.substr(8) : text);
  for (std::string word; std::getline(in, word, ',');) {
    word.erase(0, word.find_first_not_of(' '));
    word.erase(word.find_last_not_of(' ') + 1);
    EXPECT_TRUE(all.count(word)) << "'" << word << "' is not a subcommand";
    listed.insert(word);
  }
  if (!but) return listed;
  for (const auto& s : listed) all.erase(s);
  return all;
}

TEST_F(Readme, SharedOptionsTableMatchesEveryHelp) {
  // The real subcommands first: the table's universe is theirs.
  const auto main_help = tool("--help");
  ASSERT_EQ(main_help.exit_code, 0);
  for (const auto& s : kSubcommands) EXPECT_NE(main_help.out.find("  " + s), std::string::npos) << s;
  std::map<std::string, std::string> help;
  for (const auto& s : kSubcommands) {
    const auto r = tool(s + " --help");
    ASSERT_EQ(r.exit_code, 0) << s;
    help[s] = r.out;
  }
  const auto readme = lines_of(read_text(kSource / "docs" / "cli.md"));
  auto start = std::find_if(readme.begin(), readme.end(),
                            [](const std::string& l) { return l.rfind("Options shared by every subcommand", 0) == 0; });
  ASSERT_NE(start, readme.end());
  std::size_t rows = 0;
  for (auto it = start + 1; it != readme.end(); ++it) {
    if (it->rfind("|", 0) != 0) {
      if (rows > 0) break;
      continue;
    }
    const auto c = cells(*it);
    if (c.size() < 4 || c[0].find("option") != std::string::npos || c[0].find("---") != std::string::npos) continue;
    ++rows;
    // Every option in the first cell: --long, with its -x when the cell gives one ("-o, --output").
    std::vector<std::pair<std::string, std::string>> names;  // (short or "", long)
    static const std::regex option(R"((^|[`\s/,])(-[a-z]|--[a-z][a-z0-9-]*))");
    std::string pending_short;
    for (std::sregex_iterator m(c[0].begin(), c[0].end(), option), end; m != end; ++m) {
      const std::string n = (*m)[2];
      if (n.size() == 2) pending_short = n;
      else names.emplace_back(std::exchange(pending_short, std::string()), n);
    }
    ASSERT_FALSE(names.empty()) << *it;
    const auto where = subcommands_of(c[3].substr(0, c[3].find('(')));
    for (const auto& s : kSubcommands)
      for (const auto& [short_name, long_name] : names) {
        // CLI11 lists "-o,--output TEXT" and "--normalize TEXT:..." at the start of a line.
        const std::string prefix = short_name.empty() ? "(-[a-z],)?" : short_name + ",";
        const std::regex listed("(^|\\n)\\s+" + prefix + long_name + "[ ,=\\n]");
        const bool in_help = std::regex_search(help[s], listed);
        EXPECT_EQ(in_help, where.count(s) == 1)
            << short_name << " " << long_name << " in `pd-tool " << s << " --help` (docs/cli.md row: " << *it << ")";
      }
  }
  EXPECT_GE(rows, 12u);
}


// The distance default a newcomer meets first (docs/how-to-compare.md, "Why
// the first distance is inf"): `match` stays the default; its inf is explained on stderr
// with the numbers of essential classes and the option that gives a number.
TEST_F(Readme, EssentialMatchIsTheDefaultAndItsInfIsExplained) {
  const std::string a = (kSource / "examples" / "packing2d-rho080.contacts").string();
  const std::string b = (kSource / "examples" / "packing2d-rho085.contacts").string();
  EXPECT_NE(tool("distance --help").out.find("--essential TEXT:{match,cap}=match"), std::string::npos);
  const auto match = tool("distance " + shell_quote(a) + " " + shell_quote(b));
  ASSERT_EQ(match.exit_code, 0) << match.err;
  EXPECT_EQ(match.out, "dim,distance\n0,inf\n1,inf\n");
  EXPECT_NE(match.err.find("note: H0 is inf: 15 essential classes against 1 cannot be matched (--essential match, "
                           "the default); --essential cap compares each as the point (birth, 0)"),
            std::string::npos)
      << match.err;
  EXPECT_NE(match.err.find("note: H1 is inf: 42 essential classes against 1124"), std::string::npos) << match.err;
  const auto cap = tool("distance " + shell_quote(a) + " " + shell_quote(b) + " --essential cap");
  ASSERT_EQ(cap.exit_code, 0) << cap.err;
  EXPECT_EQ(cap.out.find("inf"), std::string::npos) << cap.out;
  EXPECT_EQ(cap.err, "");
  // Equal numbers of essential classes: a finite distance and no note.
  const auto same = tool("distance " + shell_quote(b) + " " + shell_quote(b));
  EXPECT_EQ(same.out, "dim,distance\n0,0\n1,0\n");
  EXPECT_EQ(same.err, "");
  // A matrix with an inf says so once.
  const auto matrix = tool("distance " + shell_quote(a) + " " + shell_quote(b) + " " + shell_quote(b) + " --hom-dim 1");
  ASSERT_EQ(matrix.exit_code, 0) << matrix.err;
  EXPECT_NE(matrix.err.find("note: an inf is a pair whose numbers of essential H1 classes differ"), std::string::npos)
      << matrix.err;
  const std::string page = read_text(kSource / "docs" / "how-to-compare.md");
  EXPECT_NE(page.find("`match` stays the default because"), std::string::npos);
}


// Not computed is never a number: a stage without contacts has no mean
// force and no Z, so the summary JSON says null (and the text nan).
TEST_F(Readme, SummaryOfANetworkWithoutContactsHasNullMeans) {
  const auto r = tool("summary " + shell_quote((kSource / "examples" / "compress-2d-hertz-small" / "stage-003.contacts.gz").string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\"contacts\": 0,"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"mean_force\": null,"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"mean_contact_number\": null,"), std::string::npos) << r.out;
  const auto some = tool("summary " + shell_quote((kSource / "examples" / "packing2d-rho085.contacts").string()));
  EXPECT_NE(some.out.find("\"mean_force\": 2.19491"), std::string::npos) << some.out;
}

}  // namespace
}  // namespace forcenet::testing
