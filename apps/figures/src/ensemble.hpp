// The tables of an ensemble directory (docs/ensembles.md), read and checked
// once, and the series the figures draw from them.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "forcenet/figures/figures.hpp"
#include "forcenet/io/csv_table.hpp"
#include "script.hpp"

namespace forcenet::figures::detail {

struct Ensemble {
  std::filesystem::path dir;
  io::CsvTable stages, thresholds, pdf, transitions, diagram;
  int dim = 2;
  std::string preset, title;
  std::optional<double> rho_j, rho_j_tanh, rho_j_width, rho_j_base, rho_j_amplitude;
  double rho_lo = 0, rho_hi = 1;  // range of the shown (in_range) stages
};

// Reads the five tables and checks every column a figure uses; throws
// InputError naming the file (and the column) on the first problem.
Ensemble load_ensemble(const std::filesystem::path& dir, const FigureOptions& options);

bool shown(const io::CsvTable& table, std::size_t row);
// X (and X_se when the table has it) against rho, from stages.csv, shown rows only.
std::vector<Point> stage_series(const Ensemble& e, const std::string& column, double x_shift = 0);
// The same from thresholds.csv at one F_th.
std::vector<Point> threshold_series(const Ensemble& e, double f_th, const std::string& column);
// The distinct F_th of thresholds.csv, ascending.
std::vector<double> threshold_values(const Ensemble& e);
// The F_th of `available` closest to each wanted value (within half a step),
// without repeats; if fewer than two match, up to `fallback` evenly spaced ones.
std::vector<double> choose_thresholds(const std::vector<double>& available, const std::vector<double>& wanted,
                                      std::size_t fallback = 6);
// "F_{th} = 0.5"
std::string f_th_title(double f_th);

}  // namespace forcenet::figures::detail
