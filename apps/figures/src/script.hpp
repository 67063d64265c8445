// Building the text of one figure's gnuplot script: a header, the data as
// inline datablocks, and the plot commands run once for the PNG terminal and
// once for the SVG terminal. Everything is formatted deterministically
// (numbers as %.10g), so the same tables give the same script bytes.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace forcenet::figures::detail {

// A number for gnuplot: %.10g; NaN for an undefined value.
std::string num(double value);
std::string num(std::optional<double> value);
// Text shown literally in an enhanced-mode label (escapes _ ^ { } @ & ~ \\).
std::string enhanced_literal(const std::string& text);
// A gnuplot single-quoted string literal.
std::string quoted(const std::string& text);
// Colour k of n along a dark-to-light sequential scale (viridis-like), "#rrggbb".
std::string sequential_colour(std::size_t k, std::size_t n);

struct Point {
  double x = 0;
  std::optional<double> y;   // undefined: the line breaks here
  std::optional<double> se;  // undefined: no band here
};

struct Curve {
  std::string title;   // key entry; empty: notitle
  std::string colour;  // "#rrggbb"
  std::vector<Point> points;
  std::string style = "lines";  // "lines", "linespoints" or "points"
  int point_type = 7;
  int dash = 1;
  double band_alpha = 0.22;  // opacity of the standard-error band
};

class Script {
public:
  Script(std::string name, std::string description, int width = 1200, int height = 900);

  const std::string& name() const noexcept { return name_; }
  // Adds a datablock $NAME with the given lines (each ends with '\n').
  void datablock(const std::string& block, const std::string& content);
  // Adds a curve's line and band datablocks and returns the plot elements
  // (band first, then line) to put in a `plot` command; log_y clamps the
  // lower band edge to y_floor.
  std::vector<std::string> curve(const Curve& curve, bool log_y = false, double y_floor = 0);
  // Commands before the terminal loop (styles, variables).
  void setup(const std::string& line) { setup_ += line + "\n"; }
  // Commands inside the terminal loop (set/plot/multiplot).
  void body(const std::string& line) { body_ += "  " + line + "\n"; }

  std::string text() const;
  // Writes NAME.gp into dir and runs gnuplot on it; returns the .gp, .png, .svg paths.
  std::vector<std::filesystem::path> render(const std::filesystem::path& dir) const;

private:
  std::string name_, description_;
  int width_, height_;
  std::string data_, setup_, body_;
  int blocks_ = 0;
};

// "plot A, \\\n B, ..." over elements (one per line for readability).
std::string plot_command(const std::vector<std::string>& elements, const std::string& verb = "plot");
// The axes of a force-PDF plot: log density from `floor` up, F/<F> from 0.
void pdf_axes(Script& s, double floor);

// A tic step of 1, 2 or 5 times a power of ten giving about 4 to 8 tics over range.
double tic_step(double range);

// The dashed vertical line (and its label) at rho_J, if rho_J lies within [lo, hi].
std::string rho_j_marker(std::optional<double> rho_j, double lo, double hi, const std::string& label = "ρ_J");

}  // namespace forcenet::figures::detail
