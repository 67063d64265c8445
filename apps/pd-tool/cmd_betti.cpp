// pd-tool betti: Betti numbers at a list or grid of force thresholds.
#include "common.hpp"

#include "forcenet/error.hpp"
#include "forcenet/topology/measures.hpp"

namespace pdtool {


void add_betti_command(CLI::App& app) {
  struct State {
    NetworkOptions network;
    std::string thresholds = forcenet::frontend::defaults::thresholds;
    std::string output;
  };
  auto state = std::make_shared<State>();
  auto* cmd = app.add_subcommand("betti", "Betti numbers at force thresholds, as CSV threshold,B0,B1[,B2]");
  add_network_options(*cmd, state->network);
  cmd->add_option("-t,--thresholds", state->thresholds, "LO:HI:STEP (inclusive) or a list T1,T2,...")
      ->capture_default_str();
  add_output_option(*cmd, state->output);
  cmd->callback([state] {
    const auto thresholds = parse_thresholds(state->thresholds);
    const auto result = run_persistence(state->network);
    std::vector<std::vector<std::size_t>> betti;
    for (const auto& d : result.diagrams) betti.push_back(forcenet::topology::betti_numbers(d, thresholds));
    write_output(state->output, [&](std::ostream& out) {
      out << "threshold";
      for (const auto& d : result.diagrams) out << ",B" << d.dim;
      out << '\n';
      for (std::size_t k = 0; k < thresholds.size(); ++k) {
        out << format_number(thresholds[k]);
        for (const auto& column : betti) out << ',' << column[k];
        out << '\n';
      }
    });
  });
}

}  // namespace pdtool
