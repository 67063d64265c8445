// pd-tool vtk: one snapshot as VTK XML PolyData for ParaView (particles with
// id and radius, contacts as lines with force and cluster birth; see
// docs/formats.md "VTK PolyData").
#include "common.hpp"

#include <string>

#include "forcenet/error.hpp"
#include "forcenet/io/vtk.hpp"

namespace pdtool {

namespace ft = forcenet::topology;

void add_vtk_command(CLI::App& app) {
  struct State {
    NetworkOptions network;
    std::string output;
    long long snapshot = -1;
  };
  auto state = std::make_shared<State>();
  auto* cmd = app.add_subcommand("vtk", "Write a network as VTK XML PolyData (.vtp) for ParaView");
  add_network_options(*cmd, state->network);
  cmd->remove_option(cmd->get_option("--backend"));
  cmd->remove_option(cmd->get_option("--max-hom"));
  cmd->remove_option(cmd->get_option("--timing"));
  cmd->add_option("-o,--output", state->output, "Output .vtp file")->required();
  cmd->add_option("--snapshot", state->snapshot,
                  "Which snapshot of a run (0 = first; default: the file must hold exactly one)")
      ->check(CLI::NonNegativeNumber);
  cmd->callback([state] {
    const auto& o = state->network;
    auto source = open_source(o);
    std::optional<ft::Snapshot> chosen;
    if (state->snapshot < 0) {
      chosen = source->next();
      if (!chosen) throw forcenet::ParseError(o.file, 0, "holds no snapshot");
      if (auto second = source->next())
        throw forcenet::ParseError(o.file, 0, "holds more than one snapshot (" + chosen->label + ", " +
                                                  second->label + ", ...); choose one with --snapshot K");
    } else {
      for (long long k = 0; k <= state->snapshot; ++k) {
        chosen = source->next();
        if (!chosen)
          throw forcenet::ParseError(o.file, 0, "has only " + std::to_string(k) + " snapshots, no snapshot " +
                                                    std::to_string(state->snapshot));
      }
    }
    auto options = filtration_options(o);
    options.max_hom = 0;  // cluster births need H0 only
    forcenet::io::write_vtk_file(state->output, *chosen, options);
  });
}

}  // namespace pdtool
