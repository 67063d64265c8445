// pd-tool locate: the particles behind diagram points, as JSON with the
// original particle ids: for an H0 point its cluster at birth and just before
// it merges, for an H1 point one loop of particles in order.
#include "common.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>

#include "forcenet/error.hpp"
#include "forcenet/topology/representatives.hpp"

namespace pdtool {

namespace {

namespace ft = forcenet::topology;

// Original ids; a cluster (a set) sorted by id, a cycle kept in its order.
nlohmann::ordered_json ids_of(const ft::ContactNetwork& network, const std::vector<forcenet::ParticleIndex>& members,
                              bool sorted) {
  std::vector<forcenet::ParticleId> ids;
  for (auto p : members) ids.push_back(network.id(p));
  if (sorted) std::sort(ids.begin(), ids.end());
  return ids;
}

}  // namespace

void add_locate_command(CLI::App& app) {
  struct State {
    NetworkOptions network;
    int hom_dim = 0;
    std::vector<std::size_t> points;
    std::size_t top = 0;
    std::string output;
  };
  auto state = std::make_shared<State>();
  auto* cmd = app.add_subcommand(
      "locate",
      "Particles (original ids) of diagram points as JSON: H0 clusters at birth and before death, H1 loops");
  auto& n = state->network;
  cmd->add_option("FILE", n.file, "Contact file (docs/formats.md)")->required();
  cmd->add_option("--dim", state->hom_dim, "Homology dimension: 0 (clusters) or 1 (loops)")
      ->check(CLI::IsMember({0, 1}))
      ->capture_default_str();
  auto* point = cmd->add_option("--point", state->points,
                                "Index of the point in the diagram as `pd-tool diagrams` prints it: finite pairs "
                                "first, then essential classes, from 0 (repeatable)");
  auto* top = cmd->add_option("--top", state->top, "The N points of largest persistence (essential: birth)");
  point->excludes(top);
  cmd->add_option("--positions", n.positions, "Positions file; default: FILE with extension .positions, if it exists");
  cmd->add_flag("--no-positions", n.no_positions, "Ignore any companion positions file");
  cmd->add_option("--normalize", n.normalize, "Divide forces by the mean contact force, or not")
      ->check(CLI::IsMember({"mean", "none"}))
      ->capture_default_str();
  cmd->add_option("--rattlers", n.rattlers, "Remove particles with fewer than 2 contacts, or keep them")
      ->check(CLI::IsMember({"remove", "keep"}))
      ->capture_default_str();
  cmd->add_option("--three-cycles", n.three_cycles, "Fill 3-cycles, or keep them as loops")
      ->check(CLI::IsMember({"fill", "keep"}))
      ->capture_default_str();
  cmd->add_option("--space-dim", n.dim, "Spatial dimension 2 or 3 (default: from the file)")->check(CLI::IsMember({2, 3}));
  cmd->add_option("-o,--output", state->output, "Output file (default: standard output)");
  cmd->callback([state] {
    if (state->points.empty() && state->top == 0) throw forcenet::InputError("give --point I or --top N");
    auto options = filtration_options(state->network);
    options.max_hom = state->hom_dim;  // build only what the query needs
    const auto network = load_network(state->network);
    const auto graph = ft::build_filtration(network, options);
    const ft::Representatives reps(graph);
    const int k = state->hom_dim;
    const auto indices = state->top > 0 ? reps.top(k, state->top) : state->points;

    nlohmann::ordered_json j;
    j["format"] = "forcenet-representatives";
    j["version"] = 1;
    j["file"] = state->network.file;
    j["dim"] = k;
    j["normalization"] = graph.normalization == ft::Normalization::Mean ? "mean" : "none";
    j["mean_force"] = graph.mean_force;
    j["diagram_size"] = reps.size(k);
    auto& points = j["points"] = nlohmann::ordered_json::array();
    for (std::size_t index : indices) {
      nlohmann::ordered_json pj;
      const auto& p = reps.point(k, index);
      pj["index"] = index;
      pj["birth"] = p.birth;
      pj["death"] = p.death;
      pj["essential"] = p.essential;
      pj["persistence"] = p.persistence();
      if (k == 0) {
        const auto r = reps.cluster(index);
        pj["cluster_at_birth"] = ids_of(network, r.at_birth, true);
        pj["cluster_before_death"] = ids_of(network, r.before_death, true);
      } else {
        pj["cycle"] = ids_of(network, reps.cycle(index).cycle, false);
      }
      points.push_back(std::move(pj));
    }
    write_output(state->output, [&](std::ostream& out) { out << j.dump() << '\n'; });
  });
}

}  // namespace pdtool
