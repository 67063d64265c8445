// The README tells the truth about pd-tool (issue 13):
// - every code block marked `<!-- tested by tests/apps/test_readme.cpp -->`
//   runs, command by command, from a clean copy of examples/ and scripts/;
//   each exits 0, prints what its `#>` lines quote (`...` matches anything,
//   a trailing `  <- note` is a note), and writes nothing outside out/;
// - the table "Options shared by every subcommand" says, for each option,
//   exactly which subcommands' --help list it.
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
const std::string kMarker = "<!-- tested by tests/apps/test_readme.cpp -->";

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

struct Command {
  std::string text;
  std::vector<std::string> quoted;  // the #> lines after it
  std::size_t line = 0;             // in README.md
};

// The commands of every marked block, in order.
std::vector<Command> marked_commands(const std::vector<std::string>& readme, std::size_t& blocks) {
  std::vector<Command> commands;
  blocks = 0;
  for (std::size_t k = 0; k < readme.size(); ++k) {
    if (readme[k].find(kMarker) == std::string::npos) continue;
    std::size_t open = k + 1;
    while (open < readme.size() && readme[open].rfind("```", 0) != 0) ++open;
    ++blocks;
    for (std::size_t j = open + 1; j < readme.size() && readme[j].rfind("```", 0) != 0; ++j) {
      const std::string& line = readme[j];
      if (line.rfind("#>", 0) == 0) {
        if (commands.empty()) ADD_FAILURE() << "README.md:" << j + 1 << ": #> before any command";
        else commands.back().quoted.push_back(line.size() > 3 ? line.substr(3) : std::string());
        continue;
      }
      if (line.empty() || line[0] == '#' || line.rfind("pd=", 0) == 0) continue;
      Command c{line, {}, j + 1};
      while (!c.text.empty() && c.text.back() == '\\' && j + 1 < readme.size()) c.text.back() = ' ', c.text += readme[++j];
      commands.push_back(std::move(c));
    }
  }
  return commands;
}

// A quoted line, as a pattern: `...` is anything, `  <- note` is dropped.
bool matches(const std::string& line, std::string pattern) {
  if (const auto note = pattern.find("  <-"); note != std::string::npos) pattern.erase(note);
  while (!pattern.empty() && pattern.back() == ' ') pattern.pop_back();
  std::string re;
  for (std::size_t k = 0; k < pattern.size(); ++k) {
    if (pattern.compare(k, 3, "...") == 0) {
      re += ".*";
      k += 2;
    } else if (std::string("\\^$.|?*+()[]{}").find(pattern[k]) != std::string::npos) {
      re += std::string("\\") + pattern[k];
    } else {
      re += pattern[k];
    }
  }
  return std::regex_match(line, std::regex(re));
}

std::set<std::string> files_under(const fs::path& root) {
  std::set<std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (!e.is_directory()) files.insert(fs::relative(e.path(), root).string());
  return files;
}

using Readme = PdToolTest;

TEST_F(Readme, MarkedBlocksRunFromACleanCopyAndPrintWhatTheyQuote) {
  const auto readme = lines_of(read_text(kSource / "README.md"));
  std::size_t blocks = 0;
  const auto commands = marked_commands(readme, blocks);
  ASSERT_GE(blocks, 2u) << "README.md lost its tested blocks";
  ASSERT_GE(commands.size(), 20u);
  const fs::path copy = dir_ / "clone";
  fs::create_directories(copy);
  for (const char* part : {"examples", "scripts"}) fs::copy(kSource / part, copy / part, fs::copy_options::recursive);
  const auto before = files_under(copy);
  for (const auto& c : commands) {
    const auto r = run_command("cd " + shell_quote(copy.string()) + " && pd=" + shell_quote(pd_tool_path()) +
                               " bash -c " + shell_quote("set -o pipefail; " + c.text));
    ASSERT_EQ(r.exit_code, 0) << "README.md:" << c.line << ": " << c.text << "\n" << r.err;
    const auto out = lines_of(r.out);
    ASSERT_GE(out.size(), c.quoted.size()) << "README.md:" << c.line << ": " << c.text << "\n" << r.out;
    for (std::size_t k = 0; k < c.quoted.size(); ++k)
      EXPECT_TRUE(matches(out[k], c.quoted[k])) << "README.md:" << c.line << ": " << c.text << "\n  quoted: "
                                                << c.quoted[k] << "\n  printed: " << out[k];
  }
  for (const auto& f : files_under(copy))
    if (!before.count(f)) EXPECT_EQ(f.rfind("out/", 0), 0u) << f << " is written outside out/ (the .gitignored folder)";
  EXPECT_NE(read_text(kSource / ".gitignore").find("/out/"), std::string::npos);
}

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
  const auto readme = lines_of(read_text(kSource / "README.md"));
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
            << short_name << " " << long_name << " in `pd-tool " << s << " --help` (README row: " << *it << ")";
      }
  }
  EXPECT_GE(rows, 12u);
}

}  // namespace
}  // namespace forcenet::testing
