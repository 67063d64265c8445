// The paper's figures (Figs. 1-12 of Kovalcinova, Taranto & Kondic, and Z(rho))
// drawn by gnuplot from the tables of an ensemble directory (docs/ensembles.md).
// Each figure is one self-contained gnuplot script (its data inline as
// datablocks) written beside the PNG and SVG it produced, so a figure can be
// restyled by editing its .gp and running `gnuplot NAME.gp` in that directory.
// docs/figures.md lists the figures and the table columns each one uses.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace forcenet::figures {

struct FigureOptions {
  // Shown above every figure, e.g. "2D Hertz, 500 particles, 20 realizations".
  // Empty: built from tables/transitions.csv (preset, particles, realizations).
  std::string title;
  // 2d-hertz | 2d-linear | 3d-hertz; empty: the preset of tables/transitions.csv.
  std::string preset;
  // Where the figures go; empty: ensemble_dir/figures. Lets a reader draw the
  // figures of a read-only or committed ensemble (docs/data) somewhere else.
  std::filesystem::path out_dir{};  // (a default initializer: brace-initialised options may leave it out)
};

// Reads ensemble_dir/tables/*.csv (and the last stage snapshot of
// ensemble_dir/run-01 for fig01-network, which is skipped when run-01 has no
// snapshot) and writes ensemble_dir/figures/NAME.png, NAME.svg and NAME.gp (or
// into options.out_dir) for every figure. Returns the files written, in a fixed order.
// Throws forcenet::InputError (one line, naming the file and, if it applies,
// the column) for a missing or broken table, and forcenet::Error when gnuplot
// is not on PATH or fails (the message carries gnuplot's first error line).
std::vector<std::filesystem::path> render_ensemble_figures(const std::filesystem::path& ensemble_dir,
                                                           const FigureOptions& options);

// The paper's Fig. 1 for any contact file and its positions file: particles
// (2D: disks at their radii; 3D: a perspective view of their centres), contacts
// as segments coloured and sized by F/<F> (mean over the particle-particle
// contacts of the file). Writes out_stem.png, out_stem.svg and out_stem.gp.
std::vector<std::filesystem::path> render_network(const std::filesystem::path& contacts,
                                                  const std::filesystem::path& positions,
                                                  const std::filesystem::path& out_stem,
                                                  const std::string& title);

// Several systems on one plot (label, ensemble directory): cmp-pdf-rhomax (the
// force PDF at each system's largest shown rho), cmp-total-persistence,
// cmp-b1, cmp-percolating (F_th = 0), cmp-bins and cmp-z-rho, against rho - rho_J so
// that 2D and 3D systems share an axis. Writes into out_dir (created if needed).
std::vector<std::filesystem::path> render_comparison_figures(
    const std::vector<std::pair<std::string, std::filesystem::path>>& systems,
    const std::filesystem::path& out_dir);

}  // namespace forcenet::figures
