// The paper's figures of one ensemble directory: each is built as a gnuplot
// script from the tables (all of them before anything is drawn, so a broken
// table fails before any output), then drawn to PNG and SVG.
#include <algorithm>
#include <cstdio>
#include <functional>
#include <cmath>
#include <map>
#include <set>

#include "ensemble.hpp"
#include "forcenet/error.hpp"
#include "gnuplot.hpp"

namespace forcenet::figures::detail {
namespace fs = std::filesystem;

namespace {

void require_columns(const io::CsvTable& table, const std::vector<std::string>& columns) {
  for (const auto& c : columns) (void)table.column(c);  // throws InputError "FILE: no column 'c'"
}

void require_rows(const io::CsvTable& table) {
  if (table.row_count() == 0) throw InputError(table.source() + ": the table has no rows");
}

std::optional<double> transition_value(const io::CsvTable& t, const std::string& column) {
  if (!t.has_column(column)) return std::nullopt;
  auto v = t.number(0, column);
  if (v && !std::isfinite(*v)) return std::nullopt;
  return v;
}

std::string preset_title(const std::string& preset) {
  if (preset == "2d-hertz") return "2D Hertz";
  if (preset == "2d-linear") return "2D linear";
  if (preset == "3d-hertz") return "3D Hertz";
  return preset;
}

}  // namespace

bool shown(const io::CsvTable& table, std::size_t row) {
  if (!table.has_column("in_range")) return true;
  auto v = table.number(row, "in_range");
  return !v || *v != 0;
}

Ensemble load_ensemble(const fs::path& dir, const FigureOptions& options) {
  Ensemble e;
  e.dir = dir;
  const fs::path tables = dir / "tables";
  e.stages = io::read_csv_table(tables / "stages.csv");
  e.thresholds = io::read_csv_table(tables / "thresholds.csv");
  e.pdf = io::read_csv_table(tables / "pdf.csv");
  e.transitions = io::read_csv_table(tables / "transitions.csv");
  e.diagram = io::read_csv_table(tables / "diagram_example.csv");

  require_columns(e.stages, {"stage", "rho", "Z", "Z_se", "B0_N", "B1_N", "B2_N", "TP0_N", "TP0_N_se", "TP1_N",
                             "TP1_N_se", "TP2_N", "TP2_N_se", "rough_N", "rough_N_se", "weak_N", "weak_N_se",
                             "medium_N", "medium_N_se", "strong_N", "strong_N_se", "Nper_N", "Nper_N_se",
                             "in_range"});
  require_columns(e.thresholds, {"stage", "rho", "F_th", "B0_N", "B0_N_se", "B1_N", "B1_N_se", "S_N", "S_N_se",
                                 "Nper_N", "Nper_N_se", "Sp", "Sp_se", "in_range"});
  require_columns(e.pdf, {"stage", "rho", "f_mid", "density", "density_se", "in_range"});
  require_columns(e.transitions, {"preset", "dim", "particles", "realizations", "rho_J", "rho_J_width",
                                  "rho_J_base", "rho_J_amplitude"});
  require_columns(e.diagram, {"birth", "death", "bin"});
  require_rows(e.stages);
  require_rows(e.thresholds);
  require_rows(e.pdf);
  require_rows(e.transitions);

  // number() validates every field it reads; read the ones used everywhere now,
  // so a broken table fails before any figure is written.
  for (const auto* t : {&e.stages, &e.thresholds, &e.pdf})
    for (std::size_t r = 0; r < t->row_count(); ++r) {
      (void)t->required(r, "rho");
      (void)shown(*t, r);
    }
  for (std::size_t r = 0; r < e.thresholds.row_count(); ++r) (void)e.thresholds.required(r, "F_th");
  for (std::size_t r = 0; r < e.pdf.row_count(); ++r) (void)e.pdf.required(r, "f_mid");
  for (std::size_t r = 0; r < e.diagram.row_count(); ++r) {
    (void)e.diagram.required(r, "birth");
    (void)e.diagram.required(r, "death");
    const std::string& bin = e.diagram.text(r, "bin");
    if (bin != "rough" && bin != "weak" && bin != "medium" && bin != "strong")
      throw InputError(e.diagram.source() + ": row " + std::to_string(r + 1) + ": unknown bin '" + bin +
                       "' (rough, weak, medium or strong)");
  }

  auto dim = e.transitions.number(0, "dim");
  e.dim = dim && *dim == 3 ? 3 : 2;
  e.preset = options.preset.empty() ? e.transitions.text(0, "preset") : options.preset;
  e.rho_j = transition_value(e.transitions, "rho_J");
  // The tanh curve has its own centre (rho_J_tanh) in tables where rho_J is
  // the model-free inflection point; older tables have one rho_J for both.
  e.rho_j_tanh = e.transitions.has_column("rho_J_tanh") ? transition_value(e.transitions, "rho_J_tanh") : e.rho_j;
  e.rho_j_width = transition_value(e.transitions, "rho_J_width");
  e.rho_j_base = transition_value(e.transitions, "rho_J_base");
  e.rho_j_amplitude = transition_value(e.transitions, "rho_J_amplitude");
  if (!options.title.empty()) {
    e.title = options.title;
  } else {
    e.title = preset_title(e.preset);
    const std::string particles = e.transitions.text(0, "particles");
    const std::string realizations = e.transitions.text(0, "realizations");
    if (!particles.empty()) e.title += ", " + particles + " particles";
    if (!realizations.empty()) e.title += ", " + realizations + " realizations";
  }
  bool any = false;
  for (std::size_t r = 0; r < e.stages.row_count(); ++r) {
    if (!shown(e.stages, r)) continue;
    double rho = e.stages.required(r, "rho");
    if (!any) e.rho_lo = e.rho_hi = rho;
    e.rho_lo = std::min(e.rho_lo, rho);
    e.rho_hi = std::max(e.rho_hi, rho);
    any = true;
  }
  if (!any) throw InputError(e.stages.source() + ": no stage is in range (every in_range is 0)");
  if (e.rho_hi <= e.rho_lo) e.rho_hi = e.rho_lo + 0.01;
  return e;
}

namespace {

std::vector<Point> series(const io::CsvTable& t, const std::string& column, double x_shift,
                          const std::function<bool(std::size_t)>& keep) {
  const std::string se = column + "_se";
  const bool has_se = t.has_column(se);
  std::vector<Point> points;
  for (std::size_t r = 0; r < t.row_count(); ++r) {
    if (!shown(t, r) || !keep(r)) continue;
    Point p;
    p.x = t.required(r, "rho") - x_shift;
    p.y = t.number(r, column);
    if (has_se) p.se = t.number(r, se);
    points.push_back(p);
  }
  std::stable_sort(points.begin(), points.end(), [](const Point& a, const Point& b) { return a.x < b.x; });
  return points;
}

}  // namespace

std::vector<Point> stage_series(const Ensemble& e, const std::string& column, double x_shift) {
  return series(e.stages, column, x_shift, [](std::size_t) { return true; });
}

std::vector<Point> threshold_series(const Ensemble& e, double f_th, const std::string& column) {
  return series(e.thresholds, column, 0,
                [&](std::size_t r) { return std::abs(e.thresholds.required(r, "F_th") - f_th) < 1e-9; });
}

std::vector<double> threshold_values(const Ensemble& e) {
  std::vector<double> values;
  for (std::size_t r = 0; r < e.thresholds.row_count(); ++r) values.push_back(e.thresholds.required(r, "F_th"));
  std::sort(values.begin(), values.end());
  values.erase(std::unique(values.begin(), values.end(), [](double a, double b) { return std::abs(a - b) < 1e-9; }),
               values.end());
  return values;
}

std::vector<double> choose_thresholds(const std::vector<double>& available, const std::vector<double>& wanted,
                                      std::size_t fallback) {
  std::vector<double> chosen;
  if (available.empty()) return chosen;
  double step = 1e-9;
  for (std::size_t k = 1; k < available.size(); ++k) step = std::max(step, available[k] - available[k - 1]);
  for (double w : wanted) {
    auto best = std::min_element(available.begin(), available.end(),
                                 [&](double a, double b) { return std::abs(a - w) < std::abs(b - w); });
    if (std::abs(*best - w) <= 0.5 * step + 1e-9 && std::find(chosen.begin(), chosen.end(), *best) == chosen.end())
      chosen.push_back(*best);
  }
  if (chosen.size() >= 2) return chosen;
  chosen.clear();
  const std::size_t n = std::min(fallback, available.size());
  for (std::size_t k = 0; k < n; ++k) {
    std::size_t i = n == 1 ? 0 : k * (available.size() - 1) / (n - 1);
    chosen.push_back(available[i]);
  }
  chosen.erase(std::unique(chosen.begin(), chosen.end()), chosen.end());
  return chosen;
}

std::string f_th_title(double f_th) { return "F_{th} = " + num(f_th); }

namespace {

const std::string kRho = "ρ";

void common_setup(Script& s) {
  s.setup("set grid lc rgb '#e0e0e0' lw 1");
  s.setup("set border lw 1.2");
  s.setup("set tics out nomirror");
  s.setup("set key spacing 1.15 samplen 2.5");
  s.setup("set palette defined (0 '#440154', 1 '#3b528b', 2 '#21918c', 3 '#5ec962', 4 '#fde725')");
}

std::string title_of(const Ensemble& e, const std::string& what) {
  return quoted(enhanced_literal(e.title) + " — " + what);
}

void begin(Script& s, const Ensemble& e, const std::string& what, int rows = 1, int cols = 1) {
  s.body("set multiplot layout " + std::to_string(rows) + "," + std::to_string(cols) + " title " +
         title_of(e, what));
}

void x_rho(Script& s, const Ensemble& e) {
  const double pad = 0.01 * (e.rho_hi - e.rho_lo);
  s.body("set xtics " + num(tic_step(e.rho_hi - e.rho_lo)));
  s.body("set xrange [" + num(e.rho_lo - pad) + ":" + num(e.rho_hi + pad) + "]");
  s.body("set xlabel " + quoted(kRho));
  s.body(rho_j_marker(e.rho_j, e.rho_lo - pad, e.rho_hi + pad));
}

// Curves of one thresholds.csv column at several F_th, coloured dark (small F_th) to light.
std::vector<std::string> threshold_family(Script& s, const Ensemble& e, const std::vector<double>& f_ths,
                                          const std::string& column, bool log_y = false, double floor = 0) {
  std::vector<std::string> elements;
  for (std::size_t k = 0; k < f_ths.size(); ++k) {
    Curve c;
    c.title = f_th_title(f_ths[k]);
    c.colour = sequential_colour(k, f_ths.size());
    c.style = "linespoints";
    c.points = threshold_series(e, f_ths[k], column);
    auto el = s.curve(c, log_y, floor);
    elements.insert(elements.end(), el.begin(), el.end());
  }
  return elements;
}

const std::vector<double> kFamily = {0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0};
// Families of curves keep their key outside the plot, where it never hides a curve.
const std::string kFamilyKey = "outside right top vertical Left reverse";

Script fig_z_rho(const Ensemble& e) {
  // Tables with Z_all (2 contacts / N over every particle) fit rho_J to it
  // and show the non-rattler Z beside it; older tables fit Z itself.
  const bool all = e.stages.has_column("Z_all");
  Script s("z-rho", std::string("contact number against rho, the tanh fit and rho_J (tables/stages.csv ") +
                        (all ? "Z_all, Z_all_se, Z, Z_se" : "Z, Z_se") +
                        "; tables/transitions.csv rho_J, rho_J_width, rho_J_base, rho_J_amplitude)");
  common_setup(s);
  begin(s, e, "contact number");
  x_rho(s, e);
  s.body(all ? "set ylabel 'contact number'" : "set ylabel 'Z'");
  s.body("set key top left");
  Curve c;
  c.title = all ? "Z_{all} = 2C/N, every particle (fitted)" : "Z (mean ± s.e.)";
  c.colour = "#1f4e9c";
  c.style = "linespoints";
  c.points = stage_series(e, all ? "Z_all" : "Z");
  auto elements = s.curve(c);
  if (all) {
    Curve z;
    z.title = "Z, non-rattlers (mean ± s.e.)";
    z.colour = "#2e8b57";
    z.style = "linespoints";
    z.point_type = 5;
    z.dash = 2;
    z.points = stage_series(e, "Z");
    const auto more = s.curve(z);
    elements.insert(elements.end(), more.begin(), more.end());
  }
  if (e.rho_j_tanh && e.rho_j_width && e.rho_j_base && e.rho_j_amplitude && *e.rho_j_width > 0) {
    s.setup("rho_J_tanh = " + num(*e.rho_j_tanh) + "; rho_J_width = " + num(*e.rho_j_width) + "; rho_J_base = " +
            num(*e.rho_j_base) + "; rho_J_amplitude = " + num(*e.rho_j_amplitude));
    s.setup("z_fit(x) = rho_J_base + rho_J_amplitude * tanh((x - rho_J_tanh) / rho_J_width)");
    s.body("set samples 400");
    elements.push_back("z_fit(x) with lines lw 2 dt 3 lc rgb '#c0392b' title sprintf('tanh fit, centre %.4f', rho_J_tanh)");
  }
  if (e.rho_j) s.body("set label 99 sprintf('ρ_J = %.4f', " + num(*e.rho_j) + ") at graph 0.62, graph 0.08");
  s.body(plot_command(elements));
  s.body("unset multiplot");
  return s;
}

Script fig_b0_surface(const Ensemble& e, const std::string& column, const std::string& name,
                      const std::string& what, const std::string& zlabel, bool with_surface) {
  Script s(name, what + " over (rho, F_th) (tables/thresholds.csv rho, F_th, " + column + ")",
           with_surface ? 1800 : 1200, with_surface ? 800 : 900);
  common_setup(s);
  // pm3d wants a grid: one block per stage (constant rho), F_th ascending within it.
  std::map<long, std::vector<std::pair<double, std::pair<double, std::optional<double>>>>> by_stage;
  for (std::size_t r = 0; r < e.thresholds.row_count(); ++r) {
    if (!shown(e.thresholds, r)) continue;
    long stage = static_cast<long>(e.thresholds.required(r, "stage"));
    by_stage[stage].push_back({e.thresholds.required(r, "F_th"),
                               {e.thresholds.required(r, "rho"), e.thresholds.number(r, column)}});
  }
  std::vector<std::pair<double, std::string>> blocks;  // sorted by rho
  double f_lo = 0, f_hi = 0;
  bool first = true;
  for (auto& [stage, rows] : by_stage) {
    std::sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    std::string block;
    for (const auto& [f, v] : rows) {
      block += num(v.first) + " " + num(f) + " " + num(v.second) + "\n";
      if (first) f_lo = f_hi = f;
      f_lo = std::min(f_lo, f);
      f_hi = std::max(f_hi, f);
      first = false;
    }
    blocks.push_back({rows.front().second.first, block});
  }
  std::stable_sort(blocks.begin(), blocks.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::string grid;
  for (std::size_t k = 0; k < blocks.size(); ++k) grid += (k ? "\n" : "") + blocks[k].second;
  s.datablock("grid", grid);
  begin(s, e, what, 1, with_surface ? 2 : 1);
  s.body("set xrange [" + num(e.rho_lo) + ":" + num(e.rho_hi) + "]");
  s.body("set xtics " + num(tic_step(e.rho_hi - e.rho_lo)));
  s.body("set yrange [" + num(f_lo) + ":" + num(f_hi > f_lo ? f_hi : f_lo + 1) + "]");
  s.body("set xlabel " + quoted(kRho));
  s.body("set ylabel 'F_{th}'");
  s.body("set cblabel " + quoted(zlabel));
  if (with_surface) {
    s.body("set view 58, 32");
    s.body("set zlabel " + quoted(zlabel) + " rotate by 90");
    s.body("set pm3d depthorder border lc rgb '#40000000' lw 0.4");
    s.body("set xyplane relative 0");
    s.body("unset colorbox");
    s.body("splot $grid using 1:2:3 with pm3d notitle");
    s.body("set colorbox");
  }
  s.body("set view map");
  s.body("set xtics " + num(tic_step(e.rho_hi - e.rho_lo)));
  s.body("unset zlabel");
  s.body("set pm3d noborder");
  if (e.rho_j && *e.rho_j >= e.rho_lo && *e.rho_j <= e.rho_hi)
    s.body("set arrow 1 from " + num(*e.rho_j) + ", graph 0, graph 1 to " + num(*e.rho_j) +
           ", graph 1, graph 1 nohead dt 2 lw 2 lc rgb '#ffffff' front; set label 1 " + quoted("ρ_J") + " at " +
           num(*e.rho_j) + ", graph 0.95, graph 1 offset character 0.4,0 left textcolor rgb '#ffffff' front");
  s.body("splot $grid using 1:2:3 with pm3d notitle");
  s.body("unset multiplot");
  return s;
}

Script fig_pdf(const Ensemble& e) {
  Script s("fig03-pdf", "PDF of F/<F> at every shown rho >= rho_J, coloured by rho (tables/pdf.csv f_mid, density, "
                        "density_se)");
  common_setup(s);
  std::map<long, std::vector<std::size_t>> rows_of_stage;
  for (std::size_t r = 0; r < e.pdf.row_count(); ++r)
    if (shown(e.pdf, r)) rows_of_stage[static_cast<long>(e.pdf.required(r, "stage"))].push_back(r);
  // Below jamming a stage has few contacts and a PDF of a handful of spikes;
  // the paper's Fig. 3 shows compressed states. Keep the stages from rho_J on
  // (all of them when fewer than two are there).
  std::size_t jammed = 0;
  if (e.rho_j)
    for (const auto& [stage, rows] : rows_of_stage)
      if (e.pdf.required(rows.front(), "rho") >= *e.rho_j) ++jammed;
  const bool from_rho_j = jammed >= 2;
  double floor = 0, rho_lo = 0, rho_hi = 0;
  bool first = true;
  for (auto it = rows_of_stage.begin(); it != rows_of_stage.end();) {
    const double rho = e.pdf.required(it->second.front(), "rho");
    if (from_rho_j && rho < *e.rho_j) {
      it = rows_of_stage.erase(it);
      continue;
    }
    if (first) rho_lo = rho_hi = rho;
    rho_lo = std::min(rho_lo, rho);
    rho_hi = std::max(rho_hi, rho);
    first = false;
    for (std::size_t r : it->second) {
      auto d = e.pdf.number(r, "density");
      if (d && *d > 0 && (floor == 0 || *d < floor)) floor = *d;
    }
    ++it;
  }
  if (rho_hi <= rho_lo) rho_hi = rho_lo + 0.01;
  floor = floor > 0 ? floor * 0.5 : 1e-4;
  std::vector<std::string> bands, lines;
  for (const auto& [stage, rows] : rows_of_stage) {
    double rho = e.pdf.required(rows.front(), "rho");
    Curve c;
    for (std::size_t r : rows) c.points.push_back({e.pdf.required(r, "f_mid"), e.pdf.number(r, "density"),
                                                   e.pdf.number(r, "density_se")});
    std::stable_sort(c.points.begin(), c.points.end(), [](const Point& a, const Point& b) { return a.x < b.x; });
    c.colour = "#000000";
    c.band_alpha = 0.12;
    auto el = s.curve(c, true, floor);
    // recolour by rho on the palette, so the colour bar reads off rho
    for (auto& x : el) {
      auto at = x.find("lc rgb '#000000'");
      if (at != std::string::npos) x.replace(at, 16, "lc palette cb " + num(rho));
      (x.find("filledcurves") != std::string::npos ? bands : lines).push_back(x);
    }
  }
  std::vector<std::string> elements = bands;
  elements.insert(elements.end(), lines.begin(), lines.end());
  begin(s, e, from_rho_j ? "force PDF, ρ ≥ ρ_J" : "force PDF");
  pdf_axes(s, floor);
  s.body("set cbrange [" + num(rho_lo) + ":" + num(rho_hi) + "]");
  s.body("set cblabel " + quoted(kRho));
  s.body("set colorbox");
  s.body(plot_command(elements));
  s.body("unset multiplot");
  return s;
}

// The F_th at which some shown row has a value of column.
std::vector<double> thresholds_with_data(const Ensemble& e, const std::string& column) {
  std::vector<double> values;
  for (double f : threshold_values(e))
    for (const Point& p : threshold_series(e, f, column))
      if (p.y) {
        values.push_back(f);
        break;
      }
  return values;
}

// wanted empty: up to seven F_th evenly spread over those with data.
Script fig_threshold_lines(const Ensemble& e, const std::string& name, const std::string& column,
                           const std::string& what, const std::string& ylabel, const std::vector<double>& wanted,
                           const std::string& key = "top right") {
  Script s(name, what + " against rho at several F_th (tables/thresholds.csv rho, F_th, " + column + ", " +
                     column + "_se)");
  common_setup(s);
  auto f_ths = wanted.empty() ? choose_thresholds(thresholds_with_data(e, column), {}, 7)
                              : choose_thresholds(threshold_values(e), wanted);
  auto elements = threshold_family(s, e, f_ths, column);
  begin(s, e, what);
  x_rho(s, e);
  s.body("set ylabel " + quoted(ylabel));
  s.body("set key " + key);
  s.body(plot_command(elements));
  s.body("unset multiplot");
  return s;
}

Script fig_b0(const Ensemble& e) {
  Script s("fig06-b0", std::string("B0/N against rho at several F_th") +
                           (e.dim == 3 ? ", and a zoom at small F_th" : "") +
                           " (tables/thresholds.csv rho, F_th, B0_N, B0_N_se)",
           e.dim == 3 ? 1800 : 1200, e.dim == 3 ? 800 : 900);
  common_setup(s);
  auto values = threshold_values(e);
  auto f_ths = choose_thresholds(values, kFamily);
  auto elements = threshold_family(s, e, f_ths, "B0_N");
  begin(s, e, "clusters B_0/N", 1, e.dim == 3 ? 2 : 1);
  x_rho(s, e);
  s.body("set ylabel 'B_0/N'");
  s.body("set key " + kFamilyKey);
  s.body(plot_command(elements));
  if (e.dim == 3) {
    // the paper's panel (d): the peak of B0/N near rho_J at the smallest thresholds
    std::vector<double> small;
    for (double f : values)
      if (f <= 0.3 + 1e-9 && small.size() < 4) small.push_back(f);
    for (std::size_t k = small.size(); k < std::min<std::size_t>(2, values.size()); ++k) small.push_back(values[k]);
    auto zoom = threshold_family(s, e, small, "B0_N");
    double lo = e.rho_j ? std::max(e.rho_lo, *e.rho_j - 0.04) : e.rho_lo;
    s.body("set xrange [" + num(lo) + ":" + num(e.rho_hi) + "]");
    s.body("set xtics " + num(tic_step(e.rho_hi - lo)));
    s.body("set yrange [0:*]");
    s.body(rho_j_marker(e.rho_j, lo, e.rho_hi));
    s.body("set title 'small F_{th} (zoom)'");
    s.body(plot_command(zoom));
    s.body("unset title");
  }
  s.body("unset multiplot");
  return s;
}

// The persistence bins (rough, weak, medium, strong) and their colours, the same in Figs. 10 and 11.
const std::vector<std::pair<std::string, std::string>> kBinColours = {
    {"rough", "#8c8c8c"}, {"weak", "#1f77b4"}, {"medium", "#2ca02c"}, {"strong", "#d62728"}};

Script fig_diagram(const Ensemble& e) {
  Script s("fig10-diagram", "the H0 persistence diagram of one snapshot, points coloured by bin, bin boundaries "
                            "(tables/diagram_example.csv birth, death, bin)");
  common_setup(s);
  const auto& bins = kBinColours;
  double b_max = 3;
  std::vector<std::string> elements;
  for (const auto& [bin, colour] : bins) {
    std::string data;
    std::size_t count = 0;
    for (std::size_t r = 0; r < e.diagram.row_count(); ++r) {
      if (e.diagram.text(r, "bin") != bin) continue;
      double b = e.diagram.required(r, "birth"), d = e.diagram.required(r, "death");
      b_max = std::max(b_max, b);
      data += num(b) + " " + num(d) + "\n";
      ++count;
    }
    if (count == 0) {
      elements.push_back("NaN with points pt 7 lc rgb '" + colour + "' title " + quoted(bin + " (0)"));
      continue;
    }
    s.datablock("bin_" + bin, data);
    elements.push_back("$bin_" + bin + " using 1:2 with points pt 7 ps 0.8 lc rgb '" + colour + "' title " +
                       quoted(bin + " (" + std::to_string(count) + ")"));
  }
  std::string where;
  if (e.transitions.has_column("example_rho")) {
    auto rho = e.transitions.number(0, "example_rho");
    if (rho) where = ", ρ = " + num(std::round(*rho * 1e4) / 1e4);
  }
  const std::string top = num(std::ceil(b_max * 1.05 * 10) / 10);
  begin(s, e, "H_0 persistence diagram" + where);
  s.body("set size ratio -1");
  s.body("set xrange [0:" + top + "]");
  s.body("set yrange [0:" + top + "]");
  s.body("set xlabel 'birth θ_b (F/⟨F⟩)'");
  s.body("set ylabel 'death θ_d (F/⟨F⟩)'");
  s.body("set key top left opaque box");
  s.body("set arrow 2 from first 1, graph 0 to first 1, first 0.9 nohead dt 2 lw 1.5 lc rgb '#444444'");
  s.body("set arrow 3 from first 2.5, graph 0 to first 2.5, first 2.4 nohead dt 2 lw 1.5 lc rgb '#444444'");
  s.body("set label 2 'θ_b = 1' at first 1, graph 0.02 offset character 0.4,0 left");
  s.body("set label 3 'θ_b = 2.5' at first 2.5, graph 0.02 offset character 0.4,0 left");
  elements.insert(elements.begin(), "x with lines lw 1 lc rgb '#000000' title 'θ_d = θ_b'");
  elements.insert(elements.begin() + 1, "x - 0.1 with lines lw 1.5 dt 2 lc rgb '#8c8c8c' title 'lifespan 0.1'");
  s.body(plot_command(elements));
  s.body("unset multiplot");
  return s;
}

Script fig_bins(const Ensemble& e) {
  Script s("fig11-bins", "persistence-bin counts N0/N against rho: rough, weak, medium, strong "
                         "(tables/stages.csv rough_N, weak_N, medium_N, strong_N and their _se)");
  common_setup(s);
  const auto& bins = kBinColours;
  std::vector<std::vector<std::string>> panels;
  for (const auto& [bin, colour] : bins) {
    Curve c;
    c.colour = colour;
    c.style = "linespoints";
    c.points = stage_series(e, bin + "_N");
    panels.push_back(s.curve(c));
  }
  begin(s, e, "persistence bins", 2, 2);
  x_rho(s, e);
  for (std::size_t k = 0; k < bins.size(); ++k) {
    s.body("set title " + quoted(bins[k].first));
    s.body("set ylabel 'N_0/N'");
    s.body(plot_command(panels[k]));
  }
  s.body("unset title");
  s.body("unset multiplot");
  return s;
}

Script fig_total_persistence(const Ensemble& e) {
  Script s("fig12-total-persistence", "total persistence TP0/N, TP1/N (and TP2/N in 3D) against rho "
                                      "(tables/stages.csv TP0_N, TP1_N, TP2_N and their _se)");
  common_setup(s);
  std::vector<std::string> elements;
  const std::vector<std::string> colours = {"#1f4e9c", "#d35400", "#27ae60"};
  for (int k = 0; k <= e.dim - 1; ++k) {
    Curve c;
    c.title = "TP_" + std::to_string(k) + "/N";
    c.colour = colours[static_cast<std::size_t>(k)];
    c.style = "linespoints";
    c.point_type = 5 + 2 * k;
    c.points = stage_series(e, "TP" + std::to_string(k) + "_N");
    auto el = s.curve(c);
    elements.insert(elements.end(), el.begin(), el.end());
  }
  if (e.dim == 3 && e.stages.has_column("TP2_skel_N")) {
    Curve c;
    c.title = "TP_2/N, 2-skeleton";
    c.colour = colours[2];
    c.dash = 2;
    c.style = "linespoints";
    c.point_type = 11;
    c.points = stage_series(e, "TP2_skel_N");
    auto el = s.curve(c);
    elements.insert(elements.end(), el.begin(), el.end());
  }
  begin(s, e, "total persistence");
  x_rho(s, e);
  s.body("set ylabel 'TP/N'");
  s.body("set key top left");
  s.body(plot_command(elements));
  s.body("unset multiplot");
  return s;
}

// The snapshot of run-01 for Fig. 1: that of the last stage with in_range = 1
// (stage k of the tables is run-01/stage-(k-1), the run numbering from 0),
// else the highest-numbered one.
std::optional<std::pair<fs::path, fs::path>> last_snapshot(const Ensemble& e) {
  const fs::path run = e.dir / "run-01";
  std::error_code ec;
  if (!fs::is_directory(run, ec)) return std::nullopt;
  auto with_positions = [&](const fs::path& contacts) -> std::optional<std::pair<fs::path, fs::path>> {
    fs::path positions = contacts;
    positions.replace_extension(".positions");
    if (!fs::exists(contacts, ec) || !fs::exists(positions, ec)) return std::nullopt;
    return std::make_pair(contacts, positions);
  };
  long last_shown = -1;
  for (std::size_t r = 0; r < e.stages.row_count(); ++r)
    if (shown(e.stages, r))
      if (auto k = e.stages.number(r, "stage")) last_shown = std::max(last_shown, static_cast<long>(*k));
  if (last_shown >= 1) {
    char name[48];
    std::snprintf(name, sizeof name, "stage-%03ld.contacts", last_shown - 1);
    if (auto found = with_positions(run / name)) return found;
  }
  long best = -1;
  fs::path best_path;
  for (const auto& entry : fs::directory_iterator(run, ec)) {
    // stage-DIGITS.contacts
    const std::string name = entry.path().filename().string();
    const std::string head = "stage-", tail = ".contacts";
    if (name.size() <= head.size() + tail.size() || name.compare(0, head.size(), head) != 0 ||
        name.compare(name.size() - tail.size(), tail.size(), tail) != 0)
      continue;
    const std::string digits = name.substr(head.size(), name.size() - head.size() - tail.size());
    if (digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos) continue;
    long k = std::stol(digits);
    if (k > best) {
      best = k;
      best_path = entry.path();
    }
  }
  if (best < 0) return std::nullopt;
  return with_positions(best_path);
}

}  // namespace

}  // namespace forcenet::figures::detail

namespace forcenet::figures {
namespace fs = std::filesystem;
using namespace detail;

std::vector<fs::path> render_ensemble_figures(const fs::path& ensemble_dir, const FigureOptions& options) {
  const Ensemble e = load_ensemble(ensemble_dir, options);
  (void)find_gnuplot();  // before anything is written
  std::vector<Script> scripts;
  scripts.push_back(fig_b0_surface(e, "B0_N", "fig02-b0-surface", "clusters B_0/N", "B_0/N", true));
  scripts.push_back(fig_pdf(e));
  scripts.push_back(fig_threshold_lines(e, "fig04-mean-cluster-size", "S_N", "mean cluster size ⟨S⟩/N",
                                        "⟨S⟩/N", kFamily, kFamilyKey));
  scripts.push_back(fig_threshold_lines(e, "fig05-percolating", "Nper_N", "percolating cluster N_{per}/N",
                                        "N_{per}/N", {}, kFamilyKey));
  scripts.push_back(fig_b0(e));
  scripts.push_back(fig_threshold_lines(e, "fig07-b1", "B1_N", "loops B_1/N", "B_1/N", kFamily, kFamilyKey));
  scripts.push_back(fig_b0_surface(e, "Sp", "fig08-shape-map", "shape parameter S_p", "S_p", false));
  scripts.push_back(fig_threshold_lines(e, "fig09-shape", "Sp", "shape parameter S_p", "S_p",
                                        {0.5, 1.0, 1.5, 2.0, 2.5}, kFamilyKey));
  scripts.push_back(fig_diagram(e));
  scripts.push_back(fig_bins(e));
  scripts.push_back(fig_total_persistence(e));
  scripts.push_back(fig_z_rho(e));

  const fs::path out = options.out_dir.empty() ? ensemble_dir / "figures" : options.out_dir;
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw Error("cannot create " + out.string() + ": " + ec.message());
  std::vector<fs::path> written;
  if (auto snapshot = last_snapshot(e)) {
    auto files = render_network(snapshot->first, snapshot->second, out / "fig01-network",
                                e.title + " — " + snapshot->first.stem().string() + " of run-01");
    written.insert(written.end(), files.begin(), files.end());
  }
  for (const auto& s : scripts) {
    auto files = s.render(out);
    written.insert(written.end(), files.begin(), files.end());
  }
  return written;
}

}  // namespace forcenet::figures
