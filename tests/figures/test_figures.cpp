// Rendering the paper's figures from the fixture ensembles: every figure is
// written (PNG signature, SVG root, the .gp beside), byte-identical on a
// second run, rows that must not be drawn are not, and bad tables, a missing
// or failing gnuplot give the documented errors without leaving files behind.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <algorithm>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <string>

#include "forcenet/error.hpp"
#include "forcenet/figures/figures.hpp"

namespace fs = std::filesystem;
using forcenet::figures::FigureOptions;
using forcenet::figures::render_comparison_figures;
using forcenet::figures::render_ensemble_figures;
using forcenet::figures::render_network;

namespace {

const fs::path kFixture = fs::path(FORCENET_TEST_DATA_DIR) / "ensemble-fixture";

const std::vector<std::string> kFigures = {"fig01-network",    "fig02-b0-surface",  "fig03-pdf",
                                           "fig04-mean-cluster-size", "fig05-percolating", "fig06-b0",
                                           "fig07-b1",         "fig08-shape-map",   "fig09-shape",
                                           "fig10-diagram",    "fig11-bins",        "fig12-total-persistence",
                                           "z-rho"};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void spit(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

// A fresh copy of a fixture ensemble in the test's own scratch directory.
fs::path copy_fixture(const std::string& which, const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("forcenet-figures-" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir.parent_path());
  fs::copy(kFixture / which, dir, fs::copy_options::recursive);
  return dir;
}

void expect_png(const fs::path& p) {
  const std::string bytes = slurp(p);
  ASSERT_GE(bytes.size(), 8u) << p;
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << p;
  EXPECT_GT(bytes.size(), 8000u) << p;
  EXPECT_LT(bytes.size(), 5u << 20) << p;
}

void expect_svg(const fs::path& p) {
  const std::string text = slurp(p);
  EXPECT_EQ(text.rfind("<?xml", 0), 0u) << p;
  const auto root = text.find("<svg");
  ASSERT_NE(root, std::string::npos) << p;
  EXPECT_NE(text.find("xmlns=\"http://www.w3.org/2000/svg\"", root), std::string::npos) << p;
  const auto end = text.rfind("</svg>");
  ASSERT_NE(end, std::string::npos) << p;
  EXPECT_EQ(text.find_first_not_of(" \n", end + 6), std::string::npos) << p;
  EXPECT_GT(text.size(), 3000u) << p;
}

// The data lines of datablock $NAME in a script.
std::vector<std::string> datablock(const std::string& script, const std::string& name) {
  std::vector<std::string> lines;
  const auto at = script.find("$" + name + " << EOD\n");
  if (at == std::string::npos) return lines;
  std::istringstream in(script.substr(script.find('\n', at) + 1));
  std::string line;
  while (std::getline(in, line) && line != "EOD")
    if (!line.empty()) lines.push_back(line);
  return lines;
}

std::set<std::string> leftovers(const fs::path& dir) {
  std::set<std::string> names;
  if (!fs::exists(dir)) return names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

class ScopedPath {
public:
  explicit ScopedPath(const std::string& path) : old_(std::getenv("PATH") ? std::getenv("PATH") : "") {
    ::setenv("PATH", path.c_str(), 1);
  }
  ~ScopedPath() { ::setenv("PATH", old_.c_str(), 1); }

private:
  std::string old_;
};

}  // namespace

TEST(Figures, EveryFigureOfA2DEnsemble) {
  // a directory name and a title with characters special to gnuplot's strings and enhanced text
  const fs::path dir = copy_fixture("2d", "all 2d 'q'");
  const auto written = render_ensemble_figures(dir, FigureOptions{"fixture 2D_{x} 'q' & ~^@\\", "2d-hertz"});
  EXPECT_EQ(written.size(), 3 * kFigures.size());
  for (const auto& name : kFigures) {
    const fs::path base = dir / "figures" / name;
    SCOPED_TRACE(name);
    expect_png(fs::path(base.string() + ".png"));
    expect_svg(fs::path(base.string() + ".svg"));
    const std::string gp = slurp(base.string() + ".gp");
    EXPECT_NE(gp.find("set terminal pngcairo"), std::string::npos);
    EXPECT_NE(gp.find("set terminal svg"), std::string::npos);
    EXPECT_NE(gp.find("<< EOD"), std::string::npos);
  }
  // no temporary file is left in the figures directory
  for (const auto& f : leftovers(dir / "figures")) EXPECT_NE(f.front(), '.') << f;
  const std::string z = slurp(dir / "figures" / "z-rho.gp");
  EXPECT_NE(z.find("'fixture 2D\\_\\{x\\} ''q'' \\& \\~\\^\\@\\\\ — "), std::string::npos);
  EXPECT_NE(z.find("tanh((x - rho_J_tanh) / rho_J_width)"), std::string::npos);
  EXPECT_NE(z.find("set arrow 1 from first 0.83,"), std::string::npos) << "rho_J marked";
  // Fig. 1 draws the last shown stage (6 -> stage-005), not stage-006 (in_range = 0)
  const std::string net = slurp(dir / "figures" / "fig01-network.gp");
  EXPECT_EQ(net.rfind("# fig01-network:", 0), 0u);
  EXPECT_NE(net.substr(0, net.find('\n')).find("stage-005.contacts"), std::string::npos) << net.substr(0, 200);
}

TEST(Figures, SecondRenderIsByteIdentical) {
  const fs::path a = copy_fixture("2d", "repeat");
  render_ensemble_figures(a, FigureOptions{});
  std::vector<std::string> first;
  for (const auto& name : kFigures)
    for (const char* ext : {".svg", ".gp"}) first.push_back(slurp(a / "figures" / (name + ext)));
  render_ensemble_figures(a, FigureOptions{});  // over its own previous output
  std::size_t k = 0;
  for (const auto& name : kFigures) {
    for (const char* ext : {".svg", ".gp"}) {
      const std::string again = slurp(a / "figures" / (name + ext));
      EXPECT_FALSE(again.empty());
      EXPECT_EQ(first[k++], again) << name << ext;
    }
  }
}

TEST(Figures, RowsOutOfRangeAndUndefinedPercolationAreNotDrawn) {
  const fs::path dir = copy_fixture("2d", "rows");
  // an empty S_p (undefined) in the middle of the (rho, F_th) grid
  {
    std::string t = slurp(dir / "tables" / "thresholds.csv");
    std::istringstream in(t);
    std::string header, line, out;
    std::getline(in, header);
    out = header + "\n";
    std::vector<std::string> names;
    std::stringstream hs(header);
    for (std::string x; std::getline(hs, x, ',');) names.push_back(x);
    const auto sp = static_cast<std::size_t>(std::find(names.begin(), names.end(), "Sp") - names.begin());
    ASSERT_LT(sp, names.size());
    for (int row = 0; std::getline(in, line); ++row) {
      if (row == 10) {  // stage 2, F_th = 1.5
        std::vector<std::string> f;
        std::stringstream ls(line);
        for (std::string x; std::getline(ls, x, ',');) f.push_back(x);
        if (line.back() == ',') f.push_back("");
        f[sp] = "";
        line.clear();
        for (std::size_t k = 0; k < f.size(); ++k) line += (k ? "," : "") + f[k];
      }
      out += line + "\n";
    }
    spit(dir / "tables" / "thresholds.csv", out);
  }
  render_ensemble_figures(dir, FigureOptions{});
  const auto grid = datablock(slurp(dir / "figures" / "fig08-shape-map.gp"), "grid");
  EXPECT_EQ(std::count_if(grid.begin(), grid.end(), [](const std::string& l) { return l.find("NaN") != std::string::npos; }), 1);
  EXPECT_EQ(grid.size(), 6u * 7u);  // the shown stages times the thresholds: the grid stays whole
  // stage 7 of the fixture has in_range = 0 (rho 0.9021): in no figure
  for (const auto& name : kFigures) {
    if (name == "fig01-network" || name == "fig10-diagram") continue;
    EXPECT_EQ(slurp(dir / "figures" / (name + ".gp")).find("0.9021"), std::string::npos) << name;
  }
  // N_per/N at F_th = 0: only the shown stages with a defined value
  std::ifstream in(dir / "tables" / "thresholds.csv");
  std::string header, line;
  std::getline(in, header);
  std::size_t expected = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string x;
    while (std::getline(ss, x, ',')) f.push_back(x);
    while (f.size() < 21) f.push_back("");
    // columns: stage rho F_th ... Nper_N is the 15th (index 14), in_range the last
    if (std::stod(f[2]) == 0 && !f[14].empty() && f[20] == "1") ++expected;
  }
  ASSERT_GT(expected, 0u);
  const std::string gp = slurp(dir / "figures" / "fig05-percolating.gp");
  EXPECT_EQ(datablock(gp, "line0").size(), expected);
  // an undefined standard error leaves a hole in the band, not a zero-width band
  const std::string z = slurp(dir / "figures" / "z-rho.gp");
  EXPECT_EQ(datablock(z, "line0").size(), 6u);
  EXPECT_EQ(datablock(z, "band0").size(), 5u);  // stage 1 has one realization
}

// Appends columns to every line of a table: the header gets `names`, each row `values`.
void append_columns(const fs::path& table, const std::string& names, const std::string& values) {
  std::ifstream in(table);
  std::string line, out;
  bool header = true;
  while (std::getline(in, line)) {
    out += line + "," + (header ? names : values) + "\n";
    header = false;
  }
  in.close();
  spit(table, out);
}

TEST(Figures, ThreeDimensionalEnsembleHasZoomAndTP2) {
  const fs::path dir = copy_fixture("3d", "all3d");
  // Tables as compress-demo writes them now: Z_all beside Z, and the tanh's own centre.
  append_columns(dir / "tables" / "stages.csv", "Z_all,Z_all_se", "1.5,0.1");
  append_columns(dir / "tables" / "transitions.csv", "rho_J_tanh", "0.581");
  const auto written = render_ensemble_figures(dir, FigureOptions{});
  EXPECT_EQ(written.size(), 3 * kFigures.size());
  for (const auto& name : kFigures) {
    expect_png(dir / "figures" / (name + ".png"));
    expect_svg(dir / "figures" / (name + ".svg"));
  }
  EXPECT_NE(slurp(dir / "figures" / "fig06-b0.gp").find("zoom"), std::string::npos);
  EXPECT_NE(slurp(dir / "figures" / "fig12-total-persistence.gp").find("TP_2/N"), std::string::npos);
  EXPECT_NE(slurp(dir / "figures" / "fig01-network.gp").find("splot"), std::string::npos);
  EXPECT_NE(slurp(dir / "figures" / "fig01-network.gp").find("3D Hertz"), std::string::npos);
  // z-rho: both contact numbers, the tanh about its own centre, rho_J from rho_J.
  const std::string z = slurp(dir / "figures" / "z-rho.gp");
  EXPECT_NE(z.find("Z_{all}"), std::string::npos);
  EXPECT_NE(z.find("Z, non-rattlers"), std::string::npos);
  EXPECT_NE(z.find("rho_J_tanh = 0.581"), std::string::npos) << z.substr(0, 2000);
}

// Keeps the header and the rows `keep` accepts.
void filter_table(const fs::path& table, const std::function<bool(const std::string&)>& keep) {
  std::ifstream in(table);
  std::string line, out;
  std::getline(in, line);
  out = line + "\n";
  while (std::getline(in, line))
    if (keep(line)) out += line + "\n";
  in.close();
  spit(table, out);
}

TEST(Figures, DegenerateEnsembleStillDrawsEveryFigure) {
  // one stage, one threshold, an empty diagram: nothing to autoscale on in
  // several plots, a single pm3d scan; gnuplot must still draw every figure
  const fs::path dir = copy_fixture("2d", "degenerate");
  const fs::path t = dir / "tables";
  filter_table(t / "stages.csv", [](const std::string& l) { return l.rfind("2,", 0) == 0; });
  filter_table(t / "pdf.csv", [](const std::string& l) { return l.rfind("2,", 0) == 0; });
  filter_table(t / "thresholds.csv", [](const std::string& l) {
    return l.rfind("2,", 0) == 0 && l.find(",0,", 2) == l.find(',', 2);
  });
  filter_table(t / "diagram_example.csv", [](const std::string&) { return false; });
  const auto written = render_ensemble_figures(dir, FigureOptions{});
  EXPECT_EQ(written.size(), 3 * kFigures.size());
  for (const auto& name : kFigures) expect_svg(dir / "figures" / (name + ".svg"));
  EXPECT_NE(slurp(dir / "figures" / "fig05-percolating.gp").find("'no data'"), std::string::npos);
}

TEST(Figures, MissingTableNamesTheFile) {
  const fs::path dir = copy_fixture("2d", "missing");
  fs::remove(dir / "tables" / "pdf.csv");
  try {
    render_ensemble_figures(dir, FigureOptions{});
    FAIL() << "no error";
  } catch (const forcenet::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("pdf.csv"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
  }
  EXPECT_FALSE(fs::exists(dir / "figures"));
}

TEST(Figures, MissingColumnNamesTheColumn) {
  const fs::path dir = copy_fixture("2d", "column");
  // drop Sp from thresholds.csv (keep the rest consistent)
  std::ifstream in(dir / "tables" / "thresholds.csv");
  std::string out, line;
  std::size_t drop = 0;
  bool header = true;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string x;
    while (std::getline(ss, x, ',')) f.push_back(x);
    if (!line.empty() && line.back() == ',') f.push_back("");
    if (header) {
      for (std::size_t k = 0; k < f.size(); ++k)
        if (f[k] == "Sp") drop = k;
      header = false;
    }
    f.erase(f.begin() + static_cast<long>(drop));
    for (std::size_t k = 0; k < f.size(); ++k) out += (k ? "," : "") + f[k];
    out += "\n";
  }
  in.close();
  spit(dir / "tables" / "thresholds.csv", out);
  try {
    render_ensemble_figures(dir, FigureOptions{});
    FAIL() << "no error";
  } catch (const forcenet::InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("thresholds.csv"), std::string::npos) << m;
    EXPECT_NE(m.find("'Sp'"), std::string::npos) << m;
  }
}

TEST(Figures, BrokenNumberIsAnInputError) {
  const fs::path dir = copy_fixture("2d", "broken");
  std::string t = slurp(dir / "tables" / "stages.csv");
  t.replace(t.find(",0.7803,"), 8, ",0.78o3,");  // rho of stage 1
  spit(dir / "tables" / "stages.csv", t);
  try {
    render_ensemble_figures(dir, FigureOptions{});
    FAIL() << "no error";
  } catch (const forcenet::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("stages.csv:2:"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "figures"));
}

TEST(Figures, GnuplotNotOnPathIsAClearError) {
  const fs::path dir = copy_fixture("2d", "nognuplot");
  const fs::path empty = dir / "empty-bin";
  fs::create_directories(empty);
  ScopedPath path(empty.string());
  try {
    render_ensemble_figures(dir, FigureOptions{});
    FAIL() << "no error";
  } catch (const forcenet::InputError& e) {
    FAIL() << "an InputError: " << e.what();
  } catch (const forcenet::Error& e) {
    EXPECT_NE(std::string(e.what()).find("gnuplot not found on PATH"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "figures"));
}

TEST(Figures, FailingGnuplotLeavesNoHalfFiles) {
  const fs::path dir = copy_fixture("2d", "badgnuplot");
  const fs::path bin = dir / "bin";
  fs::create_directories(bin);
  // a "gnuplot" that writes half a PNG, then fails the way gnuplot does
  const fs::path fake = bin / "gnuplot";
  spit(fake,
       "#!/bin/sh\n"
       "for a in \"$@\"; do case \"$a\" in out_png=*) f=${a#out_png=\\'}; f=${f%%\\'*}; printf 'half' > \"$f\";; esac; done\n"
       "echo '\"fig.gp\" line 3: undefined variable: nonsense' >&2\nexit 1\n");
  fs::permissions(fake, fs::perms::owner_all);
  ScopedPath path(bin.string() + ":/usr/bin:/bin");
  try {
    render_ensemble_figures(dir, FigureOptions{});
    FAIL() << "no error";
  } catch (const forcenet::Error& e) {
    EXPECT_NE(std::string(e.what()).find("line 3: undefined variable: nonsense"), std::string::npos) << e.what();
  }
  for (const auto& f : leftovers(dir / "figures")) {
    EXPECT_EQ(f.find(".png"), std::string::npos) << f;
    EXPECT_EQ(f.find(".svg"), std::string::npos) << f;
  }
}

TEST(Figures, NetworkOfAnyContactFile) {
  const fs::path dir = copy_fixture("2d", "network");
  const auto files = render_network(dir / "run-01" / "stage-005.contacts", dir / "run-01" / "stage-005.positions",
                                    dir / "pictures" / "net", "a tiny network");
  ASSERT_EQ(files.size(), 3u);
  expect_png(dir / "pictures" / "net.png");
  expect_svg(dir / "pictures" / "net.svg");
  const std::string gp = slurp(dir / "pictures" / "net.gp");
  EXPECT_NE(gp.find("with circles"), std::string::npos);
  EXPECT_NE(gp.find("with vectors"), std::string::npos);
  EXPECT_THROW(render_network(dir / "run-01" / "nothing.contacts", dir / "run-01" / "stage-005.positions",
                              dir / "pictures" / "bad", "x"),
               forcenet::InputError);
  EXPECT_FALSE(fs::exists(dir / "pictures" / "bad.png"));
}

TEST(Figures, ComparisonOfSystems) {
  const fs::path a = copy_fixture("2d", "cmp-2d");
  const fs::path b = copy_fixture("3d", "cmp-3d");
  const fs::path out = a.parent_path() / "cmp-out";
  fs::remove_all(out);
  const auto files = render_comparison_figures({{"2D", a}, {"3D", b}}, out);
  EXPECT_EQ(files.size(), 18u);
  for (const char* name : {"cmp-pdf-rhomax", "cmp-total-persistence", "cmp-b1", "cmp-percolating", "cmp-bins", "cmp-z-rho"}) {
    expect_png(out / (std::string(name) + ".png"));
    expect_svg(out / (std::string(name) + ".svg"));
  }
  EXPECT_NE(slurp(out / "cmp-z-rho.gp").find("ρ − ρ_J"), std::string::npos);
}

TEST(Figures, CommandLineExitsTwoOnBadInput) {
  const fs::path dir = copy_fixture("2d", "cli");
  const fs::path err = dir / "stderr.txt";
  auto run = [&](const std::string& args) {
    const std::string cmd = std::string("'") + FORCENET_PLOT + "' " + args + " > /dev/null 2> '" + err.string() + "'";
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  EXPECT_EQ(run("ensemble '" + (dir / "no-such-dir").string() + "'"), 2);
  std::string message = slurp(err);
  EXPECT_EQ(message.rfind("forcenet-plot: ", 0), 0u) << message;
  EXPECT_EQ(std::count(message.begin(), message.end(), '\n'), 1) << message;
  EXPECT_EQ(run("compare nolabel --out-dir '" + (dir / "o").string() + "'"), 2);
  EXPECT_EQ(run("frobnicate"), 2);
  fs::remove(dir / "tables" / "transitions.csv");
  EXPECT_EQ(run("ensemble '" + dir.string() + "' --title 'CLI run'"), 2);
  EXPECT_NE(slurp(err).find("transitions.csv"), std::string::npos);
  EXPECT_EQ(run("network '" + (dir / "run-01" / "stage-005.contacts").string() + "' --out '" +
                (dir / "cli-net").string() + "'"),
            0);
  EXPECT_TRUE(fs::exists(dir / "cli-net.png"));
}
