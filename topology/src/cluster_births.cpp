#include "forcenet/topology/cluster_births.hpp"

#include <algorithm>
#include <cstdint>
#include <unordered_map>

#include "union_find.hpp"

namespace forcenet::topology {

namespace {

std::uint64_t pair_key(ParticleIndex a, ParticleIndex b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(a) << 32) | b;
}

}  // namespace

std::vector<Force> contact_cluster_births(const ContactNetwork& network, const FiltrationOptions& options) {
  const auto graph = build_filtration(network, options);
  std::unordered_map<std::uint64_t, std::size_t> contact_of;
  contact_of.reserve(network.contact_count());
  for (std::size_t c = 0; c < network.contact_count(); ++c)
    contact_of.emplace(pair_key(network.contact_i(c), network.contact_j(c)), c);

  std::vector<Force> births(network.contact_count(), -1.0);
  // The largest force of each component, kept at its root.
  detail::UnionFind components(graph.vertex_count());
  std::vector<Force> largest(graph.vertex_count(), 0);
  const auto& edges = graph.edges;  // decreasing value
  for (std::size_t begin = 0; begin < edges.size();) {
    std::size_t end = begin;
    // Edges of one value enter together: join them all, then read the clusters.
    while (end < edges.size() && edges[end].value == edges[begin].value) {
      const auto a = components.find(edges[end].u), b = components.find(edges[end].v);
      const Force m = std::max({largest[a], largest[b], edges[end].value});
      if (a != b) components.merge_into(a, b);
      largest[a] = m;
      ++end;
    }
    for (std::size_t k = begin; k < end; ++k) {
      const auto& e = edges[k];
      const auto key = pair_key(graph.vertex_particle[e.u], graph.vertex_particle[e.v]);
      births[contact_of.at(key)] = largest[components.find(e.u)];
    }
    begin = end;
  }
  return births;
}

}  // namespace forcenet::topology
