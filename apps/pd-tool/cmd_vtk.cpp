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
  // Cluster births need H0 only: no backend, no homology beyond 0.
  add_input_options(*cmd, state->network);
  add_three_cycles_option(*cmd, state->network);
  add_timing_option(*cmd, state->network);
  cmd->add_option("-o,--output", state->output, "Output .vtp file (- for standard output)")->required();
  cmd->add_option("--snapshot", state->snapshot,
                  "Which snapshot of a run (0 = first; default: the file must hold exactly one)")
      ->check(CLI::Range(0, 1000000000));
  cmd->callback([state] {
    const auto& o = state->network;
    StageTimer timer(o.timing);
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
    settle_dimension(chosen->network, o, chosen->label);
    timer.lap("read");
    auto options = filtration_options(o);
    options.max_hom = 0;  // cluster births need H0 only
    write_output(state->output, [&](std::ostream& out) { forcenet::io::write_vtk_polydata(out, *chosen, options); });
    timer.lap("write");
  });
}

}  // namespace pdtool
