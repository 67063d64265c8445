// pd-tool vtk: one snapshot as VTK XML PolyData for ParaView (particles with
// id and radius, contacts as lines with force and cluster birth; see
// docs/formats.md "VTK PolyData"). --features adds where the most persistent
// diagram points live, --fth marks the strong contacts (docs/visualization.md).
#include "common.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <string>
#include <unordered_map>

#include "forcenet/error.hpp"
#include "forcenet/io/vtk.hpp"
#include "forcenet/topology/representatives.hpp"

namespace pdtool {

namespace ft = forcenet::topology;

namespace {

// "0:5,1:10": homology dimension -> how many of its most persistent points.
std::map<int, std::size_t> parse_features(const std::string& spec) {
  std::map<int, std::size_t> out;
  std::size_t start = 0;
  while (start <= spec.size()) {
    const auto end = std::min(spec.find(',', start), spec.size());
    const std::string item = spec.substr(start, end - start);
    const auto colon = item.find(':');
    int dim = -1;
    std::size_t count = 0;
    bool ok = colon != std::string::npos && colon > 0 && colon + 1 < item.size();
    if (ok) {
      auto r1 = std::from_chars(item.data(), item.data() + colon, dim);
      auto r2 = std::from_chars(item.data() + colon + 1, item.data() + item.size(), count);
      ok = r1.ec == std::errc() && r1.ptr == item.data() + colon && r2.ec == std::errc() &&
           r2.ptr == item.data() + item.size() && dim >= 0 && dim <= 2 && count > 0;
    }
    if (!ok)
      throw forcenet::InputError("--features: '" + item + "' is not DIM:COUNT with DIM 0, 1 or 2 and COUNT >= 1 (e.g. 0:5,1:10)");
    if (out.count(dim)) throw forcenet::InputError("--features: H" + std::to_string(dim) + " is given twice");
    out[dim] = count;
    start = end + 1;
  }
  return out;
}

std::uint64_t pair_key(forcenet::ParticleIndex a, forcenet::ParticleIndex b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(a) << 32) | b;
}

// The arrays of --features: for each dimension asked, the top points by
// persistence get ranks 0, 1, ... (0 the most persistent); a particle, contact
// or triangle carries the smallest rank among the features it belongs to, -1
// for none. Field arrays name each rank's diagram point and its birth and death.
forcenet::io::VtkExtras feature_arrays(const ft::ContactNetwork& net, const NetworkOptions& o,
                                       const std::map<int, std::size_t>& spec) {
  forcenet::io::VtkExtras extras;
  auto options = filtration_options(o);
  const int dim = ft::resolve_dimensions(net, options).first;
  options.max_hom = spec.rbegin()->first;
  if (options.max_hom > dim - 1)
    throw forcenet::InputError("--features H" + std::to_string(options.max_hom) + ": the network is " +
                               std::to_string(dim) + "D, so its diagrams go up to H" + std::to_string(dim - 1));
  const auto graph = ft::build_filtration(net, options);
  const ft::Representatives reps(graph);
  std::unordered_map<std::uint64_t, std::size_t> contact_of;
  for (std::size_t c = 0; c < net.contact_count(); ++c) contact_of.emplace(pair_key(net.contact_i(c), net.contact_j(c)), c);
  std::map<std::array<forcenet::ParticleIndex, 3>, std::int64_t> triangle_rank;

  for (const auto& [k, count] : spec) {
    const std::string h = "h" + std::to_string(k);
    std::vector<std::int64_t> particle(net.particle_count(), -1), contact(net.contact_count(), -1);
    std::vector<double> index, birth, death;
    auto mark = [](std::int64_t& slot, std::int64_t rank) {
      if (slot < 0 || rank < slot) slot = rank;
    };
    const auto top = reps.top(k, count);
    for (std::size_t r = 0; r < top.size(); ++r) {
      const auto rank = static_cast<std::int64_t>(r);
      const auto& p = reps.point(k, top[r]);
      index.push_back(static_cast<double>(top[r]));
      birth.push_back(p.birth);
      death.push_back(p.death);
      if (k == 0) {
        // The cluster at its largest while it is still its own: K(d).
        for (auto q : reps.cluster(top[r]).before_death) mark(particle[q], rank);
      } else if (k == 1) {
        const auto cycle = reps.cycle(top[r]).cycle;
        for (std::size_t q = 0; q < cycle.size(); ++q) {
          mark(particle[cycle[q]], rank);
          mark(contact[contact_of.at(pair_key(cycle[q], cycle[(q + 1) % cycle.size()]))], rank);
        }
      } else {
        const auto v = reps.void_boundary(top[r]);
        for (auto q : v.particles) mark(particle[q], rank);
        for (const auto& t : v.triangles) {
          auto [it, fresh] = triangle_rank.emplace(t, rank);
          if (!fresh) mark(it->second, rank);
        }
      }
    }
    extras.point_arrays.emplace_back("feature_" + h, std::move(particle));
    if (k == 1) extras.contact_arrays.emplace_back("feature_h1", std::move(contact));
    extras.field_arrays.emplace_back("feature_" + h + "_point", std::move(index));
    extras.field_arrays.emplace_back("feature_" + h + "_birth", std::move(birth));
    extras.field_arrays.emplace_back("feature_" + h + "_death", std::move(death));
  }
  if (spec.count(2)) {
    std::vector<std::int64_t> ranks;
    for (const auto& [t, rank] : triangle_rank) {
      extras.triangles.push_back(t);
      ranks.push_back(rank);
    }
    extras.triangle_arrays.emplace_back("feature_h2", std::move(ranks));
  }
  return extras;
}

}  // namespace

void add_vtk_command(CLI::App& app) {
  struct State {
    NetworkOptions network;
    std::string output;
    long long snapshot = -1;
    std::string features;
    double fth = -1;
  };
  auto state = std::make_shared<State>();
  auto* cmd = app.add_subcommand("vtk", "Write a network as VTK XML PolyData (.vtp) for ParaView");
  // Cluster births need H0 only: no backend, no homology beyond 0.
  add_input_options(*cmd, state->network);
  add_three_cycles_option(*cmd, state->network);
  cmd->add_option("--max-simplex-dim", state->network.max_simplex_dim,
                  "Stop the complex at this simplex dimension, e.g. 2 in 3D: triangles filled, tetrahedra "
                  "hollow, so every 4-clique is a void (default 0: the full flag complex)")
      ->check(CLI::Range(0, 4));
  add_timing_option(*cmd, state->network);
  cmd->add_option("-o,--output", state->output, "Output .vtp file (- for standard output)")->required();
  cmd->add_option("--snapshot", state->snapshot,
                  "Which snapshot of a run (0 = first; default: the file must hold exactly one)")
      ->check(CLI::Range(0, 1000000000));
  cmd->add_option("--features", state->features,
                  "Where the most persistent points live, DIM:COUNT,... (e.g. 0:5,1:10; 2 for voids in 3D): "
                  "per particle, contact (H1) and triangle (H2) the rank of its feature, -1 for none");
  auto* fth = cmd->add_option("--fth", state->fth,
                  "Add the contact array above_fth: 1 where the force (in the filtration's units) exceeds this");
  cmd->callback([state, fth] {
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
    forcenet::io::VtkExtras extras;
    if (!state->features.empty()) extras = feature_arrays(chosen->network, o, parse_features(state->features));
    if (fth->count() > 0) {
      if (!(state->fth >= 0) || !std::isfinite(state->fth))
        throw forcenet::InputError("--fth must be a finite number >= 0");
      const auto scale = ft::build_filtration(chosen->network, options).scale;
      std::vector<std::int64_t> above(chosen->network.contact_count());
      for (std::size_t c = 0; c < above.size(); ++c) above[c] = chosen->network.force(c) / scale > state->fth ? 1 : 0;
      extras.contact_arrays.emplace_back("above_fth", std::move(above));
    }
    timer.lap("features");
    write_output(state->output,
                 [&](std::ostream& out) { forcenet::io::write_vtk_polydata(out, *chosen, options, extras); });
    timer.lap("write");
  });
}

}  // namespace pdtool
