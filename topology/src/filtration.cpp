#include "forcenet/topology/filtration.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "forcenet/error.hpp"

namespace forcenet::topology {

std::pair<int, int> resolve_dimensions(const ContactNetwork& network, const FiltrationOptions& options) {
  int dim = options.dim != 0 ? options.dim : (network.dim() != 0 ? network.dim() : 2);
  if (dim != 2 && dim != 3) throw InputError("--dim must be 2 or 3, got " + std::to_string(options.dim));
  int max_hom = options.max_hom < 0 ? dim - 1 : options.max_hom;
  if (options.max_hom < -1 || max_hom > dim)
    throw InputError("--max-hom must be between 0 and " + std::to_string(dim) + " in " +
                     std::to_string(dim) + "D, got " + std::to_string(options.max_hom));
  return {dim, max_hom};
}

namespace {

std::uint64_t pair_key(ParticleIndex a, ParticleIndex b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t{a} << 32) | b;
}

void reject_duplicates(const ContactNetwork& network, const std::vector<std::size_t>& kept) {
  std::vector<std::uint64_t> keys;
  keys.reserve(kept.size());
  for (std::size_t c : kept) keys.push_back(pair_key(network.contact_i(c), network.contact_j(c)));
  std::sort(keys.begin(), keys.end());
  auto dup = std::adjacent_find(keys.begin(), keys.end());
  if (dup != keys.end()) {
    const auto a = static_cast<ParticleIndex>(*dup >> 32);
    const auto b = static_cast<ParticleIndex>(*dup & 0xffffffffu);
    throw InputError("particles " + std::to_string(network.id(a)) + " and " +
                     std::to_string(network.id(b)) + " are in contact twice");
  }
}

}  // namespace

FilteredGraph build_filtration(const ContactNetwork& network, const FiltrationOptions& options) {
  FilteredGraph g;
  std::tie(g.dim, g.max_hom) = resolve_dimensions(network, options);
  const bool fill = options.three_cycles == ThreeCycles::Fill;
  g.max_simplex_dim = (g.max_hom == 0 || !fill) ? 1 : g.max_hom + 1;
  if (options.max_simplex_dim < 0 || options.max_simplex_dim > 4)
    throw InputError("--max-simplex-dim must be between 1 and 4 (0: as the homology needs), got " +
                     std::to_string(options.max_simplex_dim));
  if (options.max_simplex_dim > 0) g.max_simplex_dim = std::min(g.max_simplex_dim, options.max_simplex_dim);
  g.normalization = options.normalize;
  g.memory_budget = options.memory_budget;
  g.particles = network.particle_count();

  // Rattlers are decided once, on the input network, wall contacts counted.
  std::vector<unsigned char> keep(network.particle_count(), 1);
  if (options.rattlers == RattlerPolicy::Remove) {
    const auto degree = network.degrees(/*count_walls=*/true);
    for (std::size_t p = 0; p < degree.size(); ++p)
      if (degree[p] < 2) {
        keep[p] = 0;
        ++g.rattlers_removed;
      }
  }

  std::vector<std::size_t> kept;
  kept.reserve(network.contact_count());
  Force sum = 0;
  for (std::size_t c = 0; c < network.contact_count(); ++c) {
    if (!keep[network.contact_i(c)] || !keep[network.contact_j(c)]) continue;
    kept.push_back(c);
    sum += network.force(c);
    if (network.force(c) == 0) ++g.zero_force_contacts;
  }
  reject_duplicates(network, kept);
  g.contacts = kept.size();
  g.mean_force = kept.empty() ? 0 : sum / static_cast<Force>(kept.size());
  g.scale = (options.normalize == Normalization::Mean && g.mean_force > 0) ? g.mean_force : 1;

  // The plain sum overflows when forces are near the top of the double range
  // (1e308 + 1.5e308), and a mean below DBL_MIN is a denormal with only a few
  // significant bits. Then every force is first divided by the largest one,
  // which keeps the sum and the mean of the quotients in [1/n, 1]: f / <F> =
  // (f / max) / mean(f / max). Ordinary inputs keep the plain division.
  Force largest = 0;
  Force relative_mean = 0;  // mean(f / largest); 0 means "divide by scale"
  if (options.normalize == Normalization::Mean && !kept.empty() &&
      (!std::isfinite(sum) || g.mean_force < std::numeric_limits<Force>::min())) {
    for (std::size_t c : kept) largest = std::max(largest, network.force(c));
    if (largest > 0) {
      Force relative_sum = 0;
      for (std::size_t c : kept) relative_sum += network.force(c) / largest;
      relative_mean = relative_sum / static_cast<Force>(kept.size());
      g.mean_force = largest * relative_mean;  // may round, but is finite and > 0
      g.scale = g.mean_force;
    }
  }
  auto normalised = [&](Force f) { return relative_mean > 0 ? (f / largest) / relative_mean : f / g.scale; };

  // Dense vertex ids in particle order, for particles with a positive-force contact.
  constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> vertex_of(network.particle_count(), kNone);
  // A positive force whose normalised value underflows to 0 (1e-300 next to a
  // mean of 1e299) is treated like a zero-force contact: it never enters.
  for (std::size_t c : kept) {
    if (normalised(network.force(c)) > 0) {
      vertex_of[network.contact_i(c)] = 0;
      vertex_of[network.contact_j(c)] = 0;
    }
  }
  for (std::size_t p = 0; p < vertex_of.size(); ++p) {
    if (vertex_of[p] == kNone) continue;
    vertex_of[p] = static_cast<std::uint32_t>(g.vertex_particle.size());
    g.vertex_particle.push_back(static_cast<ParticleIndex>(p));
  }
  g.vertex_value.assign(g.vertex_particle.size(), 0);

  g.edges.reserve(kept.size());
  for (std::size_t c : kept) {
    const Force value = normalised(network.force(c));
    if (!(value > 0)) continue;
    std::uint32_t u = vertex_of[network.contact_i(c)];
    std::uint32_t v = vertex_of[network.contact_j(c)];
    if (u > v) std::swap(u, v);
    g.edges.push_back({u, v, value});
    g.vertex_value[u] = std::max(g.vertex_value[u], value);
    g.vertex_value[v] = std::max(g.vertex_value[v], value);
  }
  std::sort(g.edges.begin(), g.edges.end(), [](const FilteredEdge& a, const FilteredEdge& b) {
    if (a.value != b.value) return a.value > b.value;
    if (a.u != b.u) return a.u < b.u;
    return a.v < b.v;
  });
  return g;
}

}  // namespace forcenet::topology
