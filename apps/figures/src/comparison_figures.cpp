// Several systems on one plot, against rho - rho_J so 2D and 3D share an axis.
#include <algorithm>
#include <cmath>

#include "ensemble.hpp"
#include "forcenet/error.hpp"
#include "gnuplot.hpp"

namespace forcenet::figures {
namespace fs = std::filesystem;
using namespace detail;

namespace {

const std::string kKey = "outside right top vertical Left reverse";
const std::vector<std::string> kColours = {"#1f4e9c", "#d35400", "#27ae60", "#8e44ad", "#c0392b", "#16a085"};

struct System {
  std::string label;
  Ensemble e;
  double shift = 0;  // rho_J, or 0 when it is not known
};

void setup(Script& s) {
  s.setup("set grid lc rgb '#e0e0e0' lw 1");
  s.setup("set border lw 1.2");
  s.setup("set tics out nomirror");
  s.setup("set key spacing 1.15 samplen 2.5");
}

// The x range over every system's shown stages (shifted by rho_J).
std::pair<double, double> x_range(const std::vector<System>& systems) {
  double lo = 0, hi = 0;
  bool first = true;
  for (const auto& sys : systems) {
    const double a = sys.e.rho_lo - sys.shift, b = sys.e.rho_hi - sys.shift;
    lo = first ? a : std::min(lo, a);
    hi = first ? b : std::max(hi, b);
    first = false;
  }
  if (hi <= lo) hi = lo + 0.01;
  return {lo, hi};
}

void x_axis(Script& s, bool shifted, const std::vector<System>& systems) {
  const auto [lo, hi] = x_range(systems);
  const double pad = 0.01 * (hi - lo);
  s.body("set xrange [" + num(lo - pad) + ":" + num(hi + pad) + "]");
  s.body("set xtics " + num(tic_step(hi - lo)));
  s.body(std::string("set xlabel ") + quoted(shifted ? "ρ − ρ_J" : "ρ"));
  if (shifted)
    s.body("set arrow 1 from first 0, graph 0 to first 0, graph 1 nohead dt 2 lw 1.5 lc rgb '#555555' front; "
           "set label 1 'ρ_J' at first 0, graph 0.95 offset character 0.4,0 left textcolor rgb '#555555' front");
}

Script stage_comparison(const std::vector<System>& systems, bool shifted, const std::string& name,
                        const std::string& what, const std::vector<std::pair<std::string, std::string>>& columns,
                        const std::string& ylabel, const std::string& key) {
  std::string cols;
  for (const auto& c : columns) cols += (cols.empty() ? "" : ", ") + c.first;
  Script s(name, what + " of several systems (tables/stages.csv " + cols + " and their _se)");
  setup(s);
  std::vector<std::string> elements;
  for (std::size_t k = 0; k < systems.size(); ++k) {
    for (std::size_t j = 0; j < columns.size(); ++j) {
      Curve c;
      c.title = enhanced_literal(systems[k].label) + columns[j].second;
      c.colour = kColours[k % kColours.size()];
      c.dash = static_cast<int>(j) + 1;
      c.style = "linespoints";
      c.point_type = 5 + 2 * static_cast<int>(k % 4);  // systems differ by marker as well as colour
      c.points = stage_series(systems[k].e, columns[j].first, systems[k].shift);
      auto el = s.curve(c);
      elements.insert(elements.end(), el.begin(), el.end());
    }
  }
  s.body("set multiplot layout 1,1 title " + quoted(what));
  x_axis(s, shifted, systems);
  s.body("set ylabel " + quoted(ylabel));
  s.body("set key " + key);
  s.body(plot_command(elements));
  s.body("unset multiplot");
  return s;
}

// The paper's Fig. 11 across systems: one panel per persistence bin.
Script bins_comparison(const std::vector<System>& systems, bool shifted) {
  Script s("cmp-bins", "persistence-bin counts N0/N of several systems, one panel per bin (tables/stages.csv "
                       "rough_N, weak_N, medium_N, strong_N and their _se)");
  setup(s);
  const std::vector<std::string> bins = {"rough", "weak", "medium", "strong"};
  std::vector<std::vector<std::string>> panels;
  for (const auto& bin : bins) {
    std::vector<std::string> elements;
    for (std::size_t k = 0; k < systems.size(); ++k) {
      Curve c;
      c.title = enhanced_literal(systems[k].label);
      c.colour = kColours[k % kColours.size()];
      c.style = "linespoints";
      c.point_type = 5 + 2 * static_cast<int>(k % 4);
      c.points = stage_series(systems[k].e, bin + "_N", systems[k].shift);
      auto el = s.curve(c);
      elements.insert(elements.end(), el.begin(), el.end());
    }
    panels.push_back(elements);
  }
  s.body("set multiplot layout 2,2 title 'persistence bins N_0/N'");
  x_axis(s, shifted, systems);
  s.body("set ylabel 'N_0/N'");
  for (std::size_t k = 0; k < bins.size(); ++k) {
    s.body("set title " + quoted(bins[k]));
    s.body(k == 0 ? "set key top left" : "unset key");
    s.body(plot_command(panels[k]));
  }
  s.body("unset multiplot");
  return s;
}

Script pdf_comparison(const std::vector<System>& systems) {
  Script s("cmp-pdf-rhomax", "the force PDF of each system at its largest shown rho (tables/pdf.csv f_mid, "
                             "density, density_se)");
  setup(s);
  double floor = 0;
  std::vector<std::vector<Point>> curves;
  std::vector<double> rhos;
  for (const auto& sys : systems) {
    const auto& t = sys.e.pdf;
    double rho_max = -1;
    for (std::size_t r = 0; r < t.row_count(); ++r)
      if (shown(t, r)) rho_max = std::max(rho_max, t.required(r, "rho"));
    std::vector<Point> points;
    for (std::size_t r = 0; r < t.row_count(); ++r) {
      if (!shown(t, r) || t.required(r, "rho") != rho_max) continue;
      Point p{t.required(r, "f_mid"), t.number(r, "density"), t.number(r, "density_se")};
      if (p.y && *p.y > 0 && (floor == 0 || *p.y < floor)) floor = *p.y;
      points.push_back(p);
    }
    std::stable_sort(points.begin(), points.end(), [](const Point& a, const Point& b) { return a.x < b.x; });
    curves.push_back(points);
    rhos.push_back(rho_max);
  }
  floor = floor > 0 ? floor * 0.5 : 1e-4;
  std::vector<std::string> elements;
  for (std::size_t k = 0; k < systems.size(); ++k) {
    Curve c;
    c.title = enhanced_literal(systems[k].label) + ", ρ = " + num(std::round(rhos[k] * 1e4) / 1e4);
    c.colour = kColours[k % kColours.size()];
    c.points = curves[k];
    auto el = s.curve(c, true, floor);
    elements.insert(elements.end(), el.begin(), el.end());
  }
  s.body("set multiplot layout 1,1 title 'force PDF at the largest ρ'");
  pdf_axes(s, floor);
  s.body("set key top right");
  s.body(plot_command(elements));
  s.body("unset multiplot");
  return s;
}

}  // namespace

std::vector<fs::path> render_comparison_figures(const std::vector<std::pair<std::string, fs::path>>& systems,
                                                const fs::path& out_dir) {
  if (systems.empty()) throw InputError("no system to compare");
  (void)find_gnuplot();  // before anything is written
  std::vector<System> loaded;
  bool shifted = true;
  for (const auto& [label, dir] : systems) {
    System s{label, load_ensemble(dir, FigureOptions{label, ""}), 0};
    if (!s.e.rho_j) shifted = false;
    loaded.push_back(std::move(s));
  }
  for (auto& s : loaded) s.shift = shifted ? *s.e.rho_j : 0;
  std::vector<Script> scripts;
  scripts.push_back(pdf_comparison(loaded));
  scripts.push_back(stage_comparison(loaded, shifted, "cmp-total-persistence", "total persistence",
                                     {{"TP0_N", ": TP_0/N"}, {"TP1_N", ": TP_1/N"}}, "TP/N", kKey));
  scripts.push_back(stage_comparison(loaded, shifted, "cmp-b1", "loops B_1/N at F_{th} = 0", {{"B1_N", ""}},
                                     "B_1/N", kKey));
  scripts.push_back(stage_comparison(loaded, shifted, "cmp-percolating", "percolating cluster N_{per}/N at F_{th} = 0",
                                     {{"Nper_N", ""}}, "N_{per}/N", kKey));
  scripts.push_back(bins_comparison(loaded, shifted));
  scripts.push_back(stage_comparison(loaded, shifted, "cmp-z-rho", "contact number Z", {{"Z", ""}}, "Z", kKey));
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw Error("cannot create " + out_dir.string() + ": " + ec.message());
  std::vector<fs::path> written;
  for (const auto& s : scripts) {
    auto files = s.render(out_dir);
    written.insert(written.end(), files.begin(), files.end());
  }
  return written;
}

}  // namespace forcenet::figures
