// The docs' examples run (doc_blocks.hpp): ctest runs DocPage.ExamplesRun
// once per page as docs.PAGE, with FORCENET_DOC_PAGE naming the page
// (tests/docs/CMakeLists.txt); DocBlocks.* check the harness itself on
// small pages; DocsIndex.* check docs/README.md against docs/; DocsLinks.*
// check that every relative link of README.md and docs/ resolves.
#include <gtest/gtest.h>

#include <cstdlib>
#include <algorithm>
#include <cctype>
#include <iostream>
#include <map>
#include <regex>

#include "doc_blocks.hpp"

namespace forcenet::testing::docs {
namespace {

const fs::path kSource = FORCENET_SOURCE_DIR;
const fs::path kBuild = FORCENET_BINARY_DIR;

fs::path work_dir(const std::string& name) {
  return fs::temp_directory_path() / ("forcenet-docs-" + name + "-" + std::to_string(::getpid()));
}

TEST(DocPage, ExamplesRun) {
  const char* page = std::getenv("FORCENET_DOC_PAGE");
  ASSERT_NE(page, nullptr) << "set FORCENET_DOC_PAGE to a page relative to the source tree (ctest does)";
  const fs::path path = kSource / page;
  ASSERT_TRUE(fs::exists(path)) << path;
  std::string tag = page;
  for (char& c : tag)
    if (c == '/' || c == '.') c = '-';
  const fs::path work = work_dir(tag);
  const auto run = run_page(path, page, {kSource, kBuild, "/usr/bin/python3"}, work);
  std::cout << page << ": " << run.sh_blocks << " sh blocks (" << run.commands << " commands), " << run.python_blocks
            << " python blocks run; " << run.fragments << " fragments skipped\n";
  for (const auto& f : run.failures) ADD_FAILURE() << f;
  if (run.failures.empty()) fs::remove_all(work);
}

// --- the harness on small pages ---------------------------------------------

fs::path write_page(const fs::path& dir, const std::string& text) {
  fs::create_directories(dir);
  std::ofstream(dir / "page.md") << text;
  return dir / "page.md";
}

TEST(DocBlocks, FindsBlocksFragmentsAndCommands) {
  const auto blocks = blocks_of(lines_of(
      "# t\n"
      "```sh\n"
      "a=1   # set\n"
      "echo $a \\\n"
      "  two\n"
      "#> 1 two\n"
      "for x in 1 2; do\n"
      "  echo $x\n"
      "done\n"
      "```\n"
      "<!-- fragment: needs a day -->\n"
      "```sh\n"
      "sleep 86400\n"
      "```\n"
      "```text\n"
      "not run\n"
      "```\n"));
  ASSERT_EQ(blocks.size(), 3u);
  EXPECT_EQ(blocks[0].info, "sh");
  EXPECT_EQ(blocks[0].line, 2u);
  EXPECT_TRUE(runs(blocks[0]));
  EXPECT_TRUE(blocks[1].is_fragment);
  EXPECT_EQ(blocks[1].fragment, "needs a day");
  EXPECT_FALSE(runs(blocks[1]));
  EXPECT_FALSE(runs(blocks[2]));
  std::vector<std::string> problems;
  const auto commands = commands_of(blocks[0], problems);
  EXPECT_TRUE(problems.empty());
  ASSERT_EQ(commands.size(), 3u);
  EXPECT_EQ(commands[1].text, "echo $a \\\n  two");
  EXPECT_EQ(commands[1].line, 4u);
  ASSERT_EQ(commands[1].quoted.size(), 1u);
  EXPECT_EQ(commands[2].text, "for x in 1 2; do\n  echo $x\ndone");
}

TEST(DocBlocks, QuotedLinesArePatterns) {
  EXPECT_TRUE(matches("dim,distance", "dim,distance"));
  EXPECT_TRUE(matches("0,inf", "0,inf        <- a note"));
  EXPECT_TRUE(matches("{\"a\":1,\"b\":[2]}", "{\"a\":1,...}"));
  EXPECT_FALSE(matches("0,8.3", "0,inf"));
  EXPECT_FALSE(matches("x(1)", "x(2)"));
}

TEST(DocBlocks, PassingPageRunsEveryKind) {
  const fs::path dir = work_dir("harness-pass");
  fs::create_directories(dir / "src" / "examples");
  std::ofstream(dir / "src" / "examples" / "a.txt") << "hello\n";
  const auto page = write_page(dir / "src",
                               "```sh\n"
                               "v=examples/a.txt\n"
                               "mkdir -p out\n"
                               "```\n"
                               "```sh\n"
                               "cat $v\n"          // v carries over from the block above
                               "#> hello\n"
                               "cp $v out/b.txt\n"
                               "```\n"
                               "```python\n"
                               "x = open('examples/a.txt').read()\n"
                               "```\n"
                               "```python\n"
                               "assert x == 'hello\\n'\n"  // x carries over too
                               "```\n"
                               "<!-- fragment: not here -->\n"
                               "```sh\n"
                               "false\n"
                               "```\n");
  const auto run = run_page(page, "page.md", {dir / "src", dir / "src", "/usr/bin/python3"}, dir / "work");
  EXPECT_EQ(run.sh_blocks, 2u);
  EXPECT_EQ(run.python_blocks, 2u);
  EXPECT_EQ(run.fragments, 1u);
  EXPECT_EQ(run.commands, 4u);
  for (const auto& f : run.failures) ADD_FAILURE() << f;
  fs::remove_all(dir);
}

TEST(DocBlocks, FailuresNameThePageTheBlockAndTheCommand) {
  const fs::path dir = work_dir("harness-fail");
  fs::create_directories(dir / "src" / "examples");
  const auto page = write_page(dir / "src",
                               "text\n"
                               "```sh\n"
                               "echo one\n"
                               "#> two\n"
                               "ls no-such-file\n"
                               "echo never\n"
                               "```\n"
                               "```sh\n"
                               "touch stray.txt\n"
                               "```\n"
                               "```python\n"
                               "pass\n"
                               "```\n"
                               "```python\n"
                               "undefined_name\n"
                               "```\n");
  const auto run = run_page(page, "page.md", {dir / "src", dir / "src", "/usr/bin/python3"}, dir / "work");
  ASSERT_EQ(run.failures.size(), 4u) << ::testing::PrintToString(run.failures);
  EXPECT_EQ(run.failures[0].rfind("page.md:3 (sh block at line 2): echo one\n  quoted: two\n  printed: one", 0), 0u)
      << run.failures[0];
  EXPECT_EQ(run.failures[1].rfind("page.md:5 (sh block at line 2): ls no-such-file\n  exit code 2", 0), 0u)
      << run.failures[1];
  EXPECT_EQ(run.failures[2].rfind("page.md:14 (python block at line 14): undefined_name", 0), 0u) << run.failures[2];
  EXPECT_NE(run.failures[2].find("line 15"), std::string::npos) << "the traceback uses the page's lines";
  EXPECT_EQ(run.failures[3], "page.md: stray.txt is written outside out/");
  fs::remove_all(dir);
}

// --- docs/README.md, the map of the docs -------------------------------------

TEST(DocsIndex, ListsEveryPageOnceUnderTheFourKinds) {
  const std::string index = read_text(kSource / "docs" / "README.md");
  for (const char* kind : {"## Tutorial", "## How-to guides", "## Reference", "## Explanation"})
    EXPECT_NE(index.find(kind), std::string::npos) << kind;
  for (const auto& e : fs::directory_iterator(kSource / "docs")) {
    const std::string name = e.path().filename().string();
    if (e.path().extension() != ".md" || name == "README.md") continue;
    const std::regex link("\\]\\(" + std::regex_replace(name, std::regex("\\."), "\\.") + "\\)");
    const auto n = std::distance(std::sregex_iterator(index.begin(), index.end(), link), std::sregex_iterator());
    EXPECT_EQ(n, 1) << "docs/README.md should link docs/" << name << " once";
  }
  // and every page it links exists, but for the ones other branches add
  static const std::regex any(R"(\]\(([a-z0-9-]+\.md)\))");
  for (std::sregex_iterator m(index.begin(), index.end(), any), end; m != end; ++m)
    if ((*m)[1] != "interop.md") EXPECT_TRUE(fs::exists(kSource / "docs" / (*m)[1].str())) << (*m)[1];
  EXPECT_NE(read_text(kSource / "README.md").find("(docs/README.md)"), std::string::npos)
      << "the README points to the map";
}

// --- every relative link of README.md and docs/ resolves ---------------------

// The anchor GitHub gives a heading: lower case, punctuation dropped (letters
// beyond ASCII kept), spaces as '-', and "-1", "-2", ... for repeats.
std::string anchor_of(std::string heading) {
  // Punctuation beyond ASCII that headings here use: dashes, quotes, ellipsis, ×, →, ·.
  for (const char* p : {"\u2013", "\u2014", "\u2018", "\u2019", "\u201C", "\u201D", "\u2026", "\u00D7", "\u2192",
                        "\u00B7"})
    for (std::size_t at; (at = heading.find(p)) != std::string::npos;) heading.erase(at, std::string(p).size());
  std::string a;
  for (unsigned char c : heading) {
    if (c >= 0x80 || std::isalnum(c) || c == '-' || c == '_') a.push_back(static_cast<char>(std::tolower(c)));
    else if (c == ' ') a.push_back('-');
  }
  return a;
}

// A page's text outside fenced blocks and inline code, where links live.
std::string prose_of(const std::string& text) {
  std::string out;
  bool fenced = false;
  for (const auto& line : lines_of(text)) {
    if (line.rfind("```", 0) == 0) {
      fenced = !fenced;
      out += "\n";
      continue;
    }
    if (fenced) {
      out += "\n";
      continue;
    }
    bool code = false;
    for (char c : line) {
      if (c == '`') code = !code;
      else if (!code) out.push_back(c);
    }
    out += "\n";
  }
  return out;
}

std::set<std::string> anchors_of(const fs::path& page) {
  std::set<std::string> anchors;
  std::map<std::string, int> seen;
  bool fenced = false;
  for (const auto& line : lines_of(read_text(page))) {
    if (line.rfind("```", 0) == 0) fenced = !fenced;
    if (fenced || line.rfind("#", 0) != 0) continue;
    const auto text = line.find_first_not_of('#');
    if (text == std::string::npos || line[text] != ' ') continue;
    std::string h = line.substr(text + 1);
    while (!h.empty() && (h.back() == ' ' || h.back() == '#')) h.pop_back();
    const std::string a = anchor_of(h);
    const int n = seen[a]++;
    anchors.insert(n == 0 ? a : a + "-" + std::to_string(n));
  }
  return anchors;
}

// The pages checked: README.md and every .md under docs/.
std::vector<fs::path> linked_pages() {
  std::vector<fs::path> pages{kSource / "README.md"};
  for (const auto& e : fs::recursive_directory_iterator(kSource / "docs"))
    if (e.is_regular_file() && e.path().extension() == ".md") pages.push_back(e.path());
  std::sort(pages.begin(), pages.end());
  return pages;
}

// Every link [text](target) whose target is not a URL: the file exists
// (relative to the page), and a #fragment names a heading of the target page.
std::vector<std::string> broken_links(const fs::path& page, std::size_t& links) {
  std::vector<std::string> broken;
  static const std::regex link(R"(\]\(([^)\s]+)(\s+"[^"]*")?\))");
  const std::string prose = prose_of(read_text(page));
  const std::string name = page.lexically_relative(kSource).string();
  for (std::sregex_iterator m(prose.begin(), prose.end(), link), end; m != end; ++m) {
    const std::string target = (*m)[1];
    if (target.find("://") != std::string::npos || target.rfind("mailto:", 0) == 0) continue;
    ++links;
    const auto hash = target.find('#');
    const std::string file = target.substr(0, hash);
    const fs::path resolved = file.empty() ? page : (page.parent_path() / file).lexically_normal();
    if (!fs::exists(resolved)) {
      broken.push_back(name + ": " + target + ": no such file");
      continue;
    }
    if (hash == std::string::npos) continue;
    if (resolved.extension() != ".md") {
      broken.push_back(name + ": " + target + ": a fragment of a page that is not Markdown");
      continue;
    }
    if (!anchors_of(resolved).count(target.substr(hash + 1)))
      broken.push_back(name + ": " + target + ": no heading with that anchor in " +
                       resolved.lexically_relative(kSource).string());
  }
  return broken;
}

TEST(DocsLinks, AnchorsAreGithubs) {
  EXPECT_EQ(anchor_of("Output safety: write only what you own"), "output-safety-write-only-what-you-own");
  EXPECT_EQ(anchor_of("`pd-tool distance`"), "pd-tool-distance");
  EXPECT_EQ(anchor_of("What moves ρ_J: the sensitivity study"), "what-moves-ρ_j-the-sensitivity-study");
  EXPECT_EQ(anchor_of("Stability — why Verlet"), "stability--why-verlet");
  const fs::path dir = work_dir("links");
  fs::create_directories(dir / "sub");
  std::ofstream(dir / "a.md") << "# Top\n## Same\n## Same\n```sh\n# not a heading\n```\n"
                                 "[ok](sub/b.md) [ok](#same-1) [ok](sub/b.md#b-page) `[code](nowhere.md)`\n"
                                 "```text\n[fenced](nowhere.md)\n```\n[bad](sub/c.md) [bad](#not-here)\n"
                                 "[web](https://example.org/x.md) [bad\nacross lines](sub/b.md#nope)\n";
  std::ofstream(dir / "sub" / "b.md") << "# B page\n[up](../a.md#top)\n";
  std::size_t links = 0;
  const auto a = broken_links(dir / "a.md", links);
  EXPECT_EQ(links, 6u);
  ASSERT_EQ(a.size(), 3u) << ::testing::PrintToString(a);
  EXPECT_NE(a[0].find("sub/c.md: no such file"), std::string::npos) << a[0];
  EXPECT_NE(a[1].find("#not-here: no heading"), std::string::npos) << a[1];
  EXPECT_NE(a[2].find("sub/b.md#nope: no heading"), std::string::npos) << a[2];
  EXPECT_TRUE(broken_links(dir / "sub" / "b.md", links).empty());
  fs::remove_all(dir);
}

TEST(DocsLinks, EveryRelativeLinkResolves) {
  std::size_t links = 0, pages = 0;
  for (const auto& page : linked_pages()) {
    ++pages;
    for (const auto& b : broken_links(page, links)) ADD_FAILURE() << b;
  }
  std::cout << links << " relative links on " << pages << " pages\n";
  EXPECT_GE(pages, 15u);
  EXPECT_GE(links, 100u);
}

// The pages say what holds now; which issue a change came from belongs to the
// commit log and CHANGES.md.
TEST(DocsIndex, NoIssueNumbersInThePages) {
  static const std::regex issue(R"(\b[Ii]ssues?\b)");
  std::vector<fs::path> pages{kSource / "README.md"};
  for (const auto& e : fs::directory_iterator(kSource / "docs"))
    if (e.path().extension() == ".md") pages.push_back(e.path());
  std::size_t checked = 0;
  for (const auto& page : pages) {
    const std::string text = read_text(page);
    ++checked;
    const auto lines = lines_of(text);
    for (std::size_t k = 0; k < lines.size(); ++k)
      if (std::regex_search(lines[k], issue))
        ADD_FAILURE() << page.lexically_relative(kSource).string() << ": names an issue: " << lines[k];
  }
  EXPECT_GE(checked, 20u);
}

// CITATION.cff cites the version the build is.
TEST(DocsIndex, CitationVersionIsTheProjects) {
  const std::string cff = read_text(kSource / "CITATION.cff");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(cff, m, std::regex(R"re((^|\n)version: *"?([0-9.]+)"?)re"))) << "CITATION.cff has no version";
  EXPECT_EQ(m[2].str(), FORCENET_PROJECT_VERSION) << "CITATION.cff's version against project(forcenet VERSION ...)";
}

// --- docs/dem.md's stage table against what compress-demo writes ------------

std::vector<std::string> split_commas(const std::string& line) {
  std::vector<std::string> out(1);
  for (char c : line) {
    if (c == ',') out.emplace_back();
    else out.back().push_back(c);
  }
  return out;
}

// The columns docs/dem.md's table "The stage table" names, in order.
std::vector<std::string> documented_stage_columns() {
  const auto page = lines_of(read_text(kSource / "docs" / "dem.md"));
  std::vector<std::string> columns;
  bool in = false;
  static const std::regex name("`([A-Za-z0-9_]+)`");
  for (const auto& l : page) {
    if (l.rfind("### The stage table", 0) == 0) in = true;
    else if (in && l.rfind("#", 0) == 0) break;
    if (!in || l.rfind("| `", 0) != 0) continue;
    const std::string first = l.substr(0, l.find(" |", 2));
    for (std::sregex_iterator m(first.begin(), first.end(), name), end; m != end; ++m) columns.push_back((*m)[1]);
  }
  return columns;
}

// compress-demo's stages.csv: every column documented, and B0..TP2 empty
// where not computed (no contact; B2, TP2 in 2D; --no-topology), never 0.
TEST(DemStageTable, EveryColumnDocumentedAndNotComputedIsEmpty) {
  const std::string demo = (kBuild / "apps" / "compress-demo" / "compress-demo").string();
  const fs::path dir = work_dir("stage-table");
  fs::remove_all(dir);
  auto run = [&](const std::string& name, const std::string& args) {
    const auto r = run_command(shell_quote(demo) + " --preset 2d-hertz --size small --seed 1 --rho-max 0.56 " + args +
                               " --out-dir " + shell_quote((dir / name).string()));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return lines_of(read_text(dir / name / "stages.csv"));
  };
  const auto with = run("topology", "");
  ASSERT_EQ(with.size(), 5u);  // header + stages 0..3
  const auto header = split_commas(with[0]);
  EXPECT_EQ(header, documented_stage_columns()) << "docs/dem.md, \"The stage table\", lists every column in order";
  const auto col = [&](const std::string& c) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), c) - header.begin());
  };
  for (std::size_t k = 1; k < with.size(); ++k) {
    const auto row = split_commas(with[k]);
    ASSERT_EQ(row.size(), header.size()) << with[k];
    const bool contacts = row[col("contacts")] != "0";
    for (const char* c : {"B0", "B1", "TP0", "TP1"})
      EXPECT_EQ(row[col(c)].empty(), !contacts) << c << " at stage " << row[0] << ": " << with[k];
    EXPECT_EQ(row[col("B2")], "") << "2D: B2 is not computed";
    EXPECT_EQ(row[col("TP2")], "") << "2D: TP2 is not computed";
  }
  EXPECT_NE(with[4].find(",,,,,,"), std::string::npos) << "stage 3 has no contact: " << with[4];
  EXPECT_EQ(split_commas(with[1])[col("B0")], "0") << "computed: the one contact's particles are rattlers";
  const auto without = run("no-topology", "--no-topology");
  ASSERT_EQ(without.size(), with.size());
  for (std::size_t k = 1; k < without.size(); ++k)
    EXPECT_EQ(without[k].substr(without[k].size() - 6), ",,,,,,") << without[k];
  fs::remove_all(dir);
}

// --- the README's three lines on the reproduction ----------------------------

std::string one(const std::string& text, const std::regex& re, int group, const std::string& what) {
  std::smatch m;
  if (!std::regex_search(text, m, re)) {
    ADD_FAILURE() << "not found: " << what;
    return {};
  }
  return m[group];
}

// The README restates docs/reproduction.md (generated by repro-report): the
// score, ρ_J of each system with its particle count, the verdicts that another
// size changes; docs/how-to-reproduce.md F3's verdict under the Fig. 6 caption. Each number must be
// the page's.
TEST(DocsIndex, ReadmeReproductionSummaryIsThePages) {
  const std::string page = read_text(kSource / "docs" / "reproduction.md");
  const std::string readme = read_text(kSource / "README.md");

  static const std::regex page_score(
      R"(Summary \(the paper's ρ range\): (\d+) hold, (\d+) do not hold, (\d+) are not measurable here \(of (\d+);)");
  static const std::regex readme_score(
      R"(of the paper's (\d+) qualitative findings, \*\*(\d+) hold and (\d+) do not\*\* \((\d+) not measurable\))");
  EXPECT_EQ(one(readme, readme_score, 1, "README score"), one(page, page_score, 4, "page score"));
  EXPECT_EQ(one(readme, readme_score, 2, "README score"), one(page, page_score, 1, "page score"));
  EXPECT_EQ(one(readme, readme_score, 3, "README score"), one(page, page_score, 2, "page score"));
  EXPECT_EQ(one(readme, readme_score, 4, "README score"), one(page, page_score, 3, "page score"));

  // "0.8108 against 0.842 (2d-hertz, 2000 disks)": the page's headline rho_J
  // (the refined one, in bold, where sub-stages refined it).
  static const std::regex readme_rho(R"(([0-9.]+) against ([0-9.]+) \(([23]d-[a-z]+), (\d+) (disks|spheres)\))");
  std::size_t systems = 0;
  for (std::sregex_iterator m(readme.begin(), readme.end(), readme_rho), end; m != end; ++m, ++systems) {
    const std::string sys = (*m)[3];
    const std::regex row("\\| " + sys + " \\| ρ_J \\| (?:\\*\\*)?([0-9.]+) ± [^|]*\\| ([0-9.]+) \\|");
    EXPECT_EQ((*m)[1].str(), one(page, row, 1, sys + " rho_J row")) << sys;
    EXPECT_EQ((*m)[2].str(), one(page, row, 2, sys + " rho_J row")) << sys;
    // The particle count: the main system's, the first of its rows in the size table.
    const std::regex size_row("\\| " + sys + " \\| (\\d+) \\| \\d+ \\| [0-9.]+ \\|");
    EXPECT_EQ((*m)[4].str(), one(page, size_row, 1, sys + " size row")) << sys << " at " << (*m)[4] << " particles";
  }
  EXPECT_EQ(systems, 3u);

  // "2d-hertz at 500 disks makes F1 and F3 hold", or with both directions
  // "2d-hertz at 500 disks makes F1 hold and F3 fail": every verdict that the
  // size check changes, and a clause for every size check that changes one.
  static const std::regex readme_size(
      R"(([23]d-[a-z]+) at (\d+) (?:disks|spheres) makes ((?:F\d+(?: and F\d+)* (?:hold|fail))(?: and F\d+(?: and F\d+)* (?:hold|fail))*))");
  static const std::regex group(R"((F\d+(?: and F\d+)*) (hold|fail))");
  static const std::regex finding(R"(F\d+)");
  std::size_t checks = 0;
  for (std::sregex_iterator m(readme.begin(), readme.end(), readme_size), end; m != end; ++m, ++checks) {
    const std::regex row("\\| " + (*m)[1].str() + " at " + (*m)[2].str() + " particles \\([^|]*\\| ([^|\\n]*) \\|");
    const std::string changes = one(page, row, 1, (*m)[1].str() + " size row");
    const std::string clause = (*m)[3];
    std::size_t named = 0;
    for (std::sregex_iterator g(clause.begin(), clause.end(), group); g != end; ++g) {
      const std::string ids = (*g)[1];
      const std::string verdict = (*g)[2] == "hold" ? "\\*\\*holds\\*\\*" : "\\*\\*does not hold\\*\\*";
      for (std::sregex_iterator f(ids.begin(), ids.end(), finding); f != end; ++f, ++named)
        EXPECT_TRUE(std::regex_search(changes, std::regex(f->str() + ": [a-z ]+ → " + verdict)))
            << f->str() << " in: " << changes;
    }
    EXPECT_EQ(static_cast<std::size_t>(std::count(changes.begin(), changes.end(), ';')) + 1, named)
        << "the README names every verdict that changes: " << changes;
  }
  // As many clauses as the page has size checks that change a verdict.
  static const std::regex changing_row(R"(\| [23]d-[a-z]+ at \d+ particles \([^|]*\| (F\d+: [^|\n]*) \|)");
  const auto rows = static_cast<std::size_t>(
      std::distance(std::sregex_iterator(page.begin(), page.end(), changing_row), std::sregex_iterator()));
  EXPECT_GT(rows, 0u);
  EXPECT_EQ(checks, rows);

  // The Fig. 6 caption (docs/how-to-reproduce.md) states F3's verdict as the page does.
  const std::string f3 = one(page, std::regex(R"(\| F3 \| [^|]* \| \*\*([a-z ]+)\*\* \|)"), 1, "F3 row");
  EXPECT_NE(read_text(kSource / "docs" / "how-to-reproduce.md").find("that finding, F3, " + f3), std::string::npos)
      << "F3 " << f3;
}

}  // namespace
}  // namespace forcenet::testing::docs
