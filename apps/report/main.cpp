// repro-report: writes docs/reproduction.md from the ensemble tables of the
// three systems (docs/ensembles.md). Exit codes: 0 success, 2 bad input or
// usage (one line naming the file and problem, no output written), 1 anything else.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>

#include "forcenet/error.hpp"
#include "forcenet/io/atomic_file.hpp"
#include "report.hpp"

namespace fr = forcenet::report;

int main(int argc, char** argv) {
  CLI::App app{"repro-report: the reproduction report (docs/reproduction.md) from ensemble tables"};
  std::vector<std::string> system_args;
  std::string out;
  std::string figures_dir;
  std::vector<std::string> figures;
  fr::Options options;
  bool print_fmax = false;
  app.add_option("--system", system_args, "NAME=DIR: an ensemble directory (NAME: 2d-hertz, 2d-linear, 3d-hertz)")
      ->required();
  std::vector<std::string> capped_args;
  std::vector<std::string> size_args;
  app.add_option("--capped", capped_args, "NAME=DIR: the same ensemble analysed with --mean-force-max F_max (optional)");
  app.add_option("--size-check", size_args,
                 "NAME=DIR: the same preset run at another size (e.g. --size paper, fewer realizations); its rho_J "
                 "and contact numbers are shown beside the main ensemble's (optional, repeatable)");
  std::vector<std::string> refined_args;
  app.add_option("--refined", refined_args,
                 "NAME=DIR: an ensemble run with the refinement of rho_J (DIR/tables/refine.csv); it refines the "
                 "--system or --size-check of that name with the same particle count (optional, repeatable)");
  std::string sensitivity;
  app.add_option("--sensitivity", sensitivity,
                 "DIR: the sensitivity study, one 2d-hertz ensemble per setting in DIR/SETTING as "
                 "apps/compress-demo/sensitivity.sh copies them (optional): the section \"What moves rho_J\"");
  app.add_option("--out", out, "the markdown file to write");
  app.add_option("--figures-dir", figures_dir, "where the PNGs go (default: OUT's directory/figures/reproduction)");
  app.add_option("--figure", figures, "a figure name to copy from DIR/figures/NAME.png (repeatable; default: "
                                      "z-rho, fig06-b0, fig11-bins, fig12-total-persistence)");
  app.add_option("--command", options.commands, "a command that made the data, shown verbatim (repeatable)");
  std::string commands_file;
  app.add_option("--commands-file", commands_file,
                 "a file of the commands that made the data, one per line, shown verbatim after any --command");
  app.add_flag("--draw-figures", options.draw_figures,
               "draw the figures from each DIR's tables (gnuplot) instead of copying DIR/figures/NAME.png");
  auto* bootstrap_opt = app.add_option("--bootstrap", options.bootstrap, "replicates of the rho_J bootstrap")->check(CLI::Range(2, 100000));
  auto* max_kb_opt = app.add_option("--max-figure-kb", options.max_figure_kb, "do not copy PNGs larger than this (kB)")
      ->check(CLI::PositiveNumber);
  app.add_flag("--print-fmax", print_fmax, "print F_max (N) of the paper's rule and exit");
  try {
    app.parse(argc, argv);
    if (!print_fmax && out.empty()) throw CLI::ValidationError("--out", "required (unless --print-fmax)");
    options.bootstrap_given = bootstrap_opt->count() > 0;
    options.max_figure_kb_given = max_kb_opt->count() > 0;
    options.figures_given = !figures.empty();
    options.command_args = options.commands.size();
    if (!commands_file.empty()) {
      options.commands_file = commands_file;
      for (auto& c : fr::read_commands_file(commands_file)) options.commands.push_back(std::move(c));
    }
    for (const auto& arg : system_args) {
      const auto eq = arg.find('=');
      if (eq == std::string::npos || eq == 0 || eq + 1 == arg.size())
        throw forcenet::InputError("--system " + arg + ": expected NAME=DIR");
      const std::string name = arg.substr(0, eq);
      for (const auto& s : options.systems)
        if (s.name == name) throw forcenet::InputError("--system " + name + " given twice");
      options.systems.push_back({name, arg.substr(eq + 1)});
    }
    for (const auto& arg : capped_args) {
      const auto eq = arg.find('=');
      if (eq == std::string::npos || eq == 0 || eq + 1 == arg.size())
        throw forcenet::InputError("--capped " + arg + ": expected NAME=DIR");
      options.capped[arg.substr(0, eq)] = arg.substr(eq + 1);
    }
    for (const auto& arg : size_args) {
      const auto eq = arg.find('=');
      if (eq == std::string::npos || eq == 0 || eq + 1 == arg.size())
        throw forcenet::InputError("--size-check " + arg + ": expected NAME=DIR");
      options.size_checks.push_back({arg.substr(0, eq), arg.substr(eq + 1)});
    }
    for (const auto& arg : refined_args) {
      const auto eq = arg.find('=');
      if (eq == std::string::npos || eq == 0 || eq + 1 == arg.size())
        throw forcenet::InputError("--refined " + arg + ": expected NAME=DIR");
      options.refined.push_back({arg.substr(0, eq), arg.substr(eq + 1)});
    }
    for (const auto& [name, dir] : options.capped) {
      bool known = false;
      for (const auto& s : options.systems) known = known || s.name == name;
      if (!known) throw forcenet::InputError("--capped " + name + ": no --system of that name");
      if (!std::filesystem::exists(dir / "tables" / "transitions.csv"))
        throw forcenet::InputError((dir / "tables" / "transitions.csv").string() + ": missing table");
    }
    std::vector<fr::System> systems;
    for (const auto& in : options.systems) systems.push_back(fr::load_system(in));
    const double fmax = fr::compute_fmax(systems);
    if (print_fmax) {
      std::printf("%.10g\n", fmax);
      forcenet::io::check_standard_output();
      return 0;
    }
    fr::apply_fmax(systems, fmax);
    options.out = out;
    if (!sensitivity.empty()) {
      if (!std::filesystem::is_directory(sensitivity))
        throw forcenet::InputError(sensitivity + ": the sensitivity directory does not exist");
      options.sensitivity = sensitivity;
    }
    if (!figures_dir.empty()) options.figures_dir = figures_dir;
    options.figures = figures.empty() ? fr::default_figures() : figures;
    const std::string text = fr::build_report(systems, options, fmax);
    if (options.out.has_parent_path()) {
      std::error_code ec;
      std::filesystem::create_directories(options.out.parent_path(), ec);
      if (ec) throw forcenet::InputError(options.out.parent_path().string() + ": cannot create the directory: " + ec.message());
    }
    forcenet::io::write_file_atomically(options.out, [&](std::ostream& o) { o << text; });
    forcenet::io::check_standard_output();
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "repro-report: %s (see --help)\n", e.what());
    return 2;
  } catch (const forcenet::InputError& e) {
    std::fprintf(stderr, "repro-report: %s\n", e.what());
    return 2;
  } catch (const forcenet::Error& e) {
    std::fprintf(stderr, "repro-report: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "repro-report: internal error: %s\n", e.what());
    return 1;
  }
  return 0;
}
