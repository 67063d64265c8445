// forcenet-plot: the paper's figures from an ensemble directory, a picture of
// any force network, and several ensembles compared on one plot (gnuplot).
// Exit codes: 0 success, 2 bad input or usage, 1 anything else (gnuplot
// missing or failing, a failed write).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <optional>

#include "forcenet/error.hpp"
#include "forcenet/io/atomic_file.hpp"
#include "forcenet/figures/figures.hpp"
#include "forcenet/io/contact_file.hpp"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  CLI::App app{"forcenet-plot: figures of force networks and ensembles, drawn with gnuplot (forcenet)"};
  app.require_subcommand(1);

  std::string ensemble_dir;
  forcenet::figures::FigureOptions options;
  auto* ensemble = app.add_subcommand("ensemble", "every figure of an ensemble directory (OUT_DIR/figures/)");
  ensemble->add_option("OUT_DIR", ensemble_dir, "ensemble directory (with tables/*.csv)")->required();
  ensemble->add_option("--title", options.title, "title above every figure (default: from transitions.csv)");
  ensemble->add_option("--preset", options.preset, "2d-hertz | 2d-linear | 3d-hertz (default: from the tables)");

  std::string contacts, positions, stem, title;
  auto* network = app.add_subcommand("network", "a force network (the paper's Fig. 1): STEM.png, .svg, .gp");
  network->add_option("FILE", contacts, "contact file")->required();
  network->add_option("--positions", positions, "positions file (default: FILE.positions)");
  network->add_option("--out", stem, "output stem, e.g. figs/network")->required();
  network->add_option("--title", title, "title (default: the file name)");

  std::vector<std::string> systems;
  std::string out_dir;
  auto* compare = app.add_subcommand("compare", "several ensembles on one plot (cmp-*.png, .svg, .gp)");
  compare->add_option("SYSTEMS", systems, "LABEL=ENSEMBLE_DIR, one per system")->required();
  compare->add_option("--out-dir", out_dir, "output directory")->required();

  try {
    app.parse(argc, argv);
    std::vector<fs::path> written;
    if (ensemble->parsed()) {
      written = forcenet::figures::render_ensemble_figures(ensemble_dir, options);
    } else if (network->parsed()) {
      fs::path p = positions;
      if (p.empty()) {
        auto companion = forcenet::io::companion_positions(contacts);
        if (!companion) throw forcenet::InputError(contacts + ": no positions file (give --positions)");
        p = *companion;
      }
      written = forcenet::figures::render_network(contacts, p, stem, title.empty() ? fs::path(contacts).filename().string() : title);
    } else {
      std::vector<std::pair<std::string, fs::path>> list;
      for (const auto& s : systems) {
        auto eq = s.find('=');
        if (eq == std::string::npos || eq == 0 || eq + 1 == s.size())
          throw forcenet::InputError("'" + s + "' is not LABEL=ENSEMBLE_DIR");
        list.emplace_back(s.substr(0, eq), s.substr(eq + 1));
      }
      written = forcenet::figures::render_comparison_figures(list, out_dir);
    }
    for (const auto& f : written) std::printf("%s\n", f.string().c_str());
    forcenet::io::check_standard_output();
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "forcenet-plot: %s (see --help)\n", e.what());
    return 2;
  } catch (const forcenet::InputError& e) {
    std::fprintf(stderr, "forcenet-plot: %s\n", e.what());
    return 2;
  } catch (const forcenet::Error& e) {
    std::fprintf(stderr, "forcenet-plot: %s\n", e.what());
    return 1;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "forcenet-plot: out of memory\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "forcenet-plot: internal error: %s\n", e.what());
    return 1;
  }
  return 0;
}
