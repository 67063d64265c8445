// The text of a figure's gnuplot script: number formatting, datablocks, curves with bands, terminals.
#include "script.hpp"

#include <array>
#include <cmath>
#include <cstdio>

#include "forcenet/io/atomic_file.hpp"
#include "gnuplot.hpp"

namespace forcenet::figures::detail {

std::string num(double value) {
  if (std::isnan(value)) return "NaN";
  if (std::isinf(value)) return value > 0 ? "1e308" : "-1e308";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.10g", value);
  return buffer;
}

std::string num(std::optional<double> value) { return value ? num(*value) : std::string("NaN"); }

std::string enhanced_literal(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '_' || c == '^' || c == '{' || c == '}' || c == '@' || c == '&' || c == '~' || c == '\\') out += '\\';
    out += c;
  }
  return out;
}

std::string quoted(const std::string& text) {
  std::string out = "'";
  for (char c : text) {
    if (c == '\'') out += "''";
    else if (c == '\n') out += ' ';
    else out += c;
  }
  return out + "'";
}

std::string sequential_colour(std::size_t k, std::size_t n) {
  // Anchors of matplotlib's viridis, stopping short of its pale yellow end.
  static const std::array<std::array<double, 3>, 6> anchors = {{{68, 1, 84},
                                                                 {65, 68, 135},
                                                                 {42, 120, 142},
                                                                 {34, 168, 132},
                                                                 {122, 209, 81},
                                                                 {200, 200, 30}}};
  double t = n <= 1 ? 0.0 : static_cast<double>(k) / static_cast<double>(n - 1);
  double pos = t * static_cast<double>(anchors.size() - 1);
  std::size_t i = static_cast<std::size_t>(std::floor(pos));
  if (i >= anchors.size() - 1) i = anchors.size() - 2;
  double f = pos - static_cast<double>(i);
  char buffer[8];
  int rgb[3];
  for (int c = 0; c < 3; ++c)
    rgb[c] = static_cast<int>(std::lround(anchors[i][c] * (1 - f) + anchors[i + 1][c] * f));
  std::snprintf(buffer, sizeof buffer, "#%02x%02x%02x", rgb[0], rgb[1], rgb[2]);
  return buffer;
}

Script::Script(std::string name, std::string description, int width, int height)
    : name_(std::move(name)), description_(std::move(description)), width_(width), height_(height) {}

void Script::datablock(const std::string& block, const std::string& content) {
  data_ += "$" + block + " << EOD\n" + content + "EOD\n";
}

std::vector<std::string> Script::curve(const Curve& c, bool log_y, double y_floor) {
  const int id = blocks_++;
  const std::string line_name = "line" + std::to_string(id);
  const std::string band_name = "band" + std::to_string(id);
  std::string line_data, band_data;
  bool any_band = false, any_line = false;
  bool line_gap = false, band_gap = false;
  for (const Point& p : c.points) {
    if (p.y && std::isfinite(*p.y) && (!log_y || *p.y > 0)) {
      if (line_gap && !line_data.empty()) line_data += "\n";
      line_gap = false;
      line_data += num(p.x) + " " + num(*p.y) + "\n";
      any_line = true;
    } else {
      line_gap = true;
    }
    if (p.y && p.se && std::isfinite(*p.y) && std::isfinite(*p.se) && (!log_y || *p.y > 0)) {
      double lo = *p.y - *p.se, hi = *p.y + *p.se;
      if (log_y && lo < y_floor) lo = y_floor;
      if (band_gap && !band_data.empty()) band_data += "\n";
      band_gap = false;
      band_data += num(p.x) + " " + num(lo) + " " + num(hi) + "\n";
      any_band = true;
    } else {
      band_gap = true;
    }
  }
  std::vector<std::string> elements;
  if (any_band) {
    datablock(band_name, band_data);
    elements.push_back("$" + band_name + " using 1:2:3 with filledcurves fillstyle transparent solid " + num(c.band_alpha) + " noborder lc rgb '" +
                       c.colour + "' notitle");
  }
  if (any_line) {
    datablock(line_name, line_data);
    std::string style = c.style;
    std::string e = "$" + line_name + " using 1:2 with " + style + " lw 2 dt " + std::to_string(c.dash) + " lc rgb '" +
                    c.colour + "'";
    if (style != "lines") e += " pt " + std::to_string(c.point_type) + " ps 0.9";
    e += c.title.empty() ? std::string(" notitle") : " title " + quoted(c.title);
    elements.push_back(e);
  } else if (!c.title.empty()) {
    // keep the key entry so every requested curve is listed, even when it has no point
    elements.push_back("NaN with lines lw 2 dt " + std::to_string(c.dash) + " lc rgb '" + c.colour + "' title " +
                       quoted(c.title + " (no data)"));
  }
  return elements;
}

std::string Script::text() const {
  std::string t;
  t += "# " + name_ + ": " + description_ + "\n";
  t += "# Written by forcenet (apps/figures). Redraw or restyle: edit this file, then run\n";
  t += "#   gnuplot " + name_ + ".gp\n";
  t += "# in its directory; it writes " + name_ + ".png and " + name_ + ".svg there. The data are inline below.\n";
  t += "if (!exists(\"out_png\")) out_png = '" + name_ + ".png'\n";
  t += "if (!exists(\"out_svg\")) out_svg = '" + name_ + ".svg'\n";
  t += "set encoding utf8\n";
  t += data_;
  t += setup_;
  t += "do for [term_k = 1:2] {\n";
  t += "  if (term_k == 1) {\n";
  t += "    set terminal pngcairo size " + std::to_string(width_) + "," + std::to_string(height_) +
       " enhanced font 'DejaVu Sans,18' linewidth 1.4 background '#ffffff'\n";
  t += "    set output out_png\n";
  t += "  } else {\n";
  t += "    set terminal svg size " + std::to_string(width_) + "," + std::to_string(height_) +
       " enhanced font 'DejaVu Sans,18' linewidth 1.4 background '#ffffff'\n";
  t += "    set output out_svg\n";
  t += "  }\n";
  t += body_;
  t += "  unset output\n";
  t += "}\n";
  return t;
}

std::vector<std::filesystem::path> Script::render(const std::filesystem::path& dir) const {
  const auto gp = dir / (name_ + ".gp");
  const std::string content = text();
  io::write_file_atomically(gp, [&](std::ostream& out) { out << content; });
  const auto png = dir / (name_ + ".png");
  const auto svg = dir / (name_ + ".svg");
  run_gnuplot(gp, {png, svg});
  return {gp, png, svg};
}

std::string plot_command(const std::vector<std::string>& elements, const std::string& verb) {
  std::string s = verb + " ";
  bool data = false;
  for (std::size_t k = 0; k < elements.size(); ++k) {
    if (k) s += ", \\\n    ";
    s += elements[k];
    // a datablock, or a function of x (drawn over a fixed x range), gives points; "NaN ..." does not
    if (elements[k].rfind("NaN", 0) != 0) data = true;
  }
  if (elements.empty()) s += "NaN notitle";
  if (data) return s;
  // Nothing to draw (e.g. no stage has a value): an empty frame saying so,
  // since autoscaling an axis without a point is an error in gnuplot.
  return "set yrange [0:1]; set label 9 'no data' at graph 0.5, 0.5 center front; " + s +
         "; unset label 9; set autoscale y";
}

// A tic step of 1, 2 or 5 times a power of ten giving about 4 to 8 tics over range.
double tic_step(double range) {
  const double raw = range / 8;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw) return m * p;
  return 10 * p;
}

std::string rho_j_marker(std::optional<double> rho_j, double lo, double hi, const std::string& label) {
  if (!rho_j || !std::isfinite(*rho_j) || *rho_j < lo || *rho_j > hi) return "unset arrow 1; unset label 1";
  const std::string x = num(*rho_j);
  return "set arrow 1 from first " + x + ", graph 0 to first " + x +
         ", graph 1 nohead dt 2 lw 1.5 lc rgb '#555555' front; set label 1 " + quoted(label) + " at first " + x +
         ", graph 0.95 offset character 0.4,0 left textcolor rgb '#555555' front";
}

void pdf_axes(Script& s, double floor) {
  s.body("set logscale y");
  s.body("set format y '10^{%L}'");
  s.body("set yrange [" + num(floor) + ":*]");
  s.body("set xrange [0:*]");
  s.body("set xlabel 'F/⟨F⟩'");
  s.body("set ylabel 'PDF'");
}

}  // namespace forcenet::figures::detail
