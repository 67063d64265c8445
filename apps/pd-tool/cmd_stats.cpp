// pd-tool stats: the paper's network statistics (clusters, percolation, <S>/N,
// S_p, Z, phi_c) at force thresholds, one CSV row per threshold.
// pd-tool pdf: the force PDF, one CSV row per bin.
// Definitions: docs/statistics.md.
#include "common.hpp"

#include <charconv>
#include <cmath>
#include <algorithm>
#include <cstdio>

#include "forcenet/error.hpp"
#include "forcenet/frontend/tables.hpp"
#include "forcenet/topology/measures.hpp"
#include "forcenet/topology/network_stats.hpp"

namespace pdtool {

namespace ft = forcenet::topology;

namespace {

double parse_number(const std::string& text, const char* option) {
  double value = 0;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size())
    throw forcenet::InputError(std::string(option) + ": '" + text + "' is not a number");
  return value;
}

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const auto end = text.find(sep, start);
    parts.push_back(text.substr(start, end - start));
    if (end == std::string::npos) return parts;
    start = end + 1;
  }
}

// The options that decide what a contact, a rattler and a force unit are;
// the persistence-only ones (--three-cycles, --max-hom, --backend) do not apply.
void add_statistics_network_options(CLI::App& cmd, NetworkOptions& o) {
  add_input_options(cmd, o);
  add_timing_option(cmd, o);
}

ft::StatsGraph load_stats_graph(const NetworkOptions& o, ft::WallRule walls, bool warn_without_walls) {
  StageTimer timer(o.timing);
  const auto network = load_network(o);
  timer.lap("read");
  // Without walls nothing percolates, and the giant cluster silently joins <S>.
  if (warn_without_walls && network.wall_contact_count() == 0)
    std::fprintf(stderr, "pd-tool: note: %s has no wall contacts, so no cluster can percolate\n", o.file.c_str());
  ft::StatsOptions options;
  options.filtration = filtration_options(o);
  options.walls = walls;
  auto graph = ft::build_stats_graph(network, options);
  timer.lap("graph");
  return graph;
}

void add_stats(CLI::App& app) {
  struct State {
    NetworkOptions network;
    std::string thresholds = forcenet::frontend::defaults::thresholds;
    std::string walls = forcenet::frontend::defaults::walls;
    std::string output;
  };
  auto state = std::make_shared<State>();
  auto* cmd = app.add_subcommand("stats", "Clusters, percolation, <S>/N, S_p, Z and phi_c at force thresholds (CSV)");
  add_statistics_network_options(*cmd, state->network);
  cmd->add_option("-t,--thresholds", state->thresholds, "LO:HI:STEP (inclusive) or a list T1,T2,...")
      ->capture_default_str();
  cmd->add_option("--walls", state->walls,
                  "threshold: a wall contact joins a cluster to its wall only if its force > F_th; any: always")
      ->check(CLI::IsMember(forcenet::frontend::choices::walls))
      ->capture_default_str();
  add_output_option(*cmd, state->output);
  cmd->callback([state] {
    const auto thresholds = parse_thresholds(state->thresholds);
    const auto g = load_stats_graph(state->network, state->walls == "any" ? ft::WallRule::Any : ft::WallRule::Threshold,
                                    /*warn_without_walls=*/true);
    const auto z = ft::contact_number(g);
    const auto rows = ft::cluster_summaries(g, thresholds);
    const auto table = forcenet::frontend::stats_rows(rows, z);
    write_output(state->output,
                 [&](std::ostream& out) { forcenet::frontend::write_csv(out, forcenet::frontend::stats_columns(), table); });
  });
}

void add_pdf(CLI::App& app) {
  struct State {
    NetworkOptions network;
    std::size_t bins = forcenet::frontend::defaults::pdf_bins;
    std::string range;
    std::string output;
  };
  auto state = std::make_shared<State>();
  auto* cmd = app.add_subcommand("pdf", "Histogram of the (normalised) contact forces, as CSV bin_lo,bin_hi,count,density");
  add_statistics_network_options(*cmd, state->network);
  cmd->add_option("-b,--bins", state->bins, "Number of equal-width bins")
      ->check(CLI::Range(std::size_t{1}, std::size_t{10'000'000}))
      ->capture_default_str();
  cmd->add_option("--range", state->range, "LO:HI, the range cut into bins (default: 0 to the largest force)");
  add_output_option(*cmd, state->output);
  cmd->callback([state] {
    ft::HistogramOptions options;
    options.bins = state->bins;
    if (!state->range.empty()) {
      const auto parts = split(state->range, ':');
      if (parts.size() != 2) throw forcenet::InputError("--range: expected LO:HI, got '" + state->range + "'");
      options.lo = parse_number(parts[0], "--range");
      options.hi = parse_number(parts[1], "--range");
      if (!(*options.lo < *options.hi))
        throw forcenet::InputError("--range: LO must be below HI, got '" + state->range + "'");
    }
    const auto g = load_stats_graph(state->network, ft::WallRule::Threshold, /*warn_without_walls=*/false);
    const auto h = ft::force_pdf(g, options);
    const auto table = forcenet::frontend::pdf_rows(h);
    write_output(state->output,
                 [&](std::ostream& out) { forcenet::frontend::write_csv(out, forcenet::frontend::pdf_columns(), table); });
  });
}

}  // namespace

void add_stats_commands(CLI::App& app) {
  add_stats(app);
  add_pdf(app);
}

}  // namespace pdtool
