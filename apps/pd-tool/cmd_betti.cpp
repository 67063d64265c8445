// pd-tool betti: Betti numbers at a list or grid of force thresholds.
#include "common.hpp"

#include <charconv>

#include "forcenet/error.hpp"
#include "forcenet/topology/measures.hpp"

namespace pdtool {

namespace {

double parse_threshold(const std::string& text) {
  double value = 0;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size())
    throw forcenet::InputError("--thresholds: '" + text + "' is not a number");
  return value;
}

// "START:STOP:STEP" (inclusive grid) or "T1,T2,..." (a list).
std::vector<double> parse_thresholds(const std::string& spec) {
  std::vector<std::string> parts;
  const char sep = spec.find(':') != std::string::npos ? ':' : ',';
  std::size_t start = 0;
  while (true) {
    const auto end = spec.find(sep, start);
    parts.push_back(spec.substr(start, end - start));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  std::vector<double> values;
  for (const auto& p : parts) values.push_back(parse_threshold(p));
  if (sep == ':') {
    if (values.size() != 3)
      throw forcenet::InputError("--thresholds: a grid is START:STOP:STEP, got '" + spec + "'");
    return forcenet::topology::threshold_grid(values[0], values[1], values[2]);
  }
  return values;
}

std::string number(double value) {
  char buffer[32];
  auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  (void)ec;
  return std::string(buffer, end);
}

}  // namespace

void add_betti_command(CLI::App& app) {
  struct State {
    NetworkOptions network;
    std::string thresholds = "0:3:0.05";
    std::string output;
  };
  auto state = std::make_shared<State>();
  auto* cmd = app.add_subcommand("betti", "Betti numbers at force thresholds, as CSV threshold,B0,B1[,B2]");
  add_network_options(*cmd, state->network);
  cmd->add_option("-t,--thresholds", state->thresholds, "START:STOP:STEP (inclusive) or a list T1,T2,...")
      ->capture_default_str();
  cmd->add_option("-o,--output", state->output, "Output file (default: standard output)");
  cmd->callback([state] {
    const auto thresholds = parse_thresholds(state->thresholds);
    for (double t : thresholds)
      if (!(t >= 0)) throw forcenet::InputError("--thresholds: thresholds must be non-negative, got " + number(t));
    const auto result = run_persistence(state->network);
    std::vector<std::vector<std::size_t>> betti;
    for (const auto& d : result.diagrams) betti.push_back(forcenet::topology::betti_numbers(d, thresholds));
    write_output(state->output, [&](std::ostream& out) {
      out << "threshold";
      for (const auto& d : result.diagrams) out << ",B" << d.dim;
      out << '\n';
      for (std::size_t k = 0; k < thresholds.size(); ++k) {
        out << number(thresholds[k]);
        for (const auto& column : betti) out << ',' << column[k];
        out << '\n';
      }
    });
  });
}

}  // namespace pdtool
