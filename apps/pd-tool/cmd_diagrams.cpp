// pd-tool diagrams: persistence diagrams of one contact file.
#include "common.hpp"

#include "forcenet/io/diagram_file.hpp"

namespace pdtool {

void add_diagrams_command(CLI::App& app) {
  struct State {
    NetworkOptions network;
    std::string format = "json";
    std::string output;
  };
  auto state = std::make_shared<State>();
  auto* cmd = app.add_subcommand("diagrams", "Persistence diagrams of a contact file (JSON, CSV or GUDHI text)");
  add_network_options(*cmd, state->network);
  cmd->add_option("--format", state->format, "Output format")
      ->check(CLI::IsMember({"json", "csv", "gudhi"}))
      ->capture_default_str();
  add_output_option(*cmd, state->output);
  cmd->callback([state] {
    const auto format = forcenet::io::parse_diagram_format(state->format);
    const auto result = run_persistence(state->network);
    write_output(state->output, [&](std::ostream& out) { forcenet::io::write_diagrams(out, result, format); });
  });
}

}  // namespace pdtool
