// S_p under the readings of the rattler rule (network_stats.hpp,
// ShapeConventions; docs/statistics.md, "S_p by convention").
#include <cmath>
#include <string>
#include <vector>

#include "forcenet/error.hpp"
#include "forcenet/topology/network_stats.hpp"
#include "rattler_rule.hpp"
#include "union_find.hpp"

namespace forcenet::topology {

namespace {

using Keep = std::vector<unsigned char>;

// Drops particles with fewer than 2 contacts among kept particles (every
// contact, zero-force ones too, as the single-pass rule counts them) and
// walls, until none is left to drop.
Keep iterated(const ContactNetwork& network) {
  const std::size_t n = network.particle_count();
  const auto ci = network.contact_i();
  const auto cj = network.contact_j();
  Keep keep(n, 1);
  std::vector<std::size_t> degree(n, 0);
  for (std::size_t w = 0; w < network.wall_contact_count(); ++w) ++degree[network.wall_contact_particle(w)];
  for (std::size_t c = 0; c < ci.size(); ++c) {
    ++degree[ci[c]];
    ++degree[cj[c]];
  }
  // Particles as they fall below 2; each falls once, and its contacts with
  // kept partners lower those partners' degrees.
  std::vector<std::vector<std::uint32_t>> partners(n);
  for (std::size_t c = 0; c < ci.size(); ++c) {
    partners[ci[c]].push_back(cj[c]);
    partners[cj[c]].push_back(ci[c]);
  }
  std::vector<std::uint32_t> stack;
  for (std::uint32_t p = 0; p < n; ++p)
    if (degree[p] < 2) {
      keep[p] = 0;
      stack.push_back(p);
    }
  while (!stack.empty()) {
    const std::uint32_t p = stack.back();
    stack.pop_back();
    for (std::uint32_t q : partners[p]) {
      if (!keep[q]) continue;
      if (--degree[q] < 2) {
        keep[q] = 0;
        stack.push_back(q);
      }
    }
  }
  return keep;
}

// The rule at threshold t: at least 2 contacts above t (walls by the rule).
Keep at_threshold(const ContactNetwork& network, const StatsGraph& g, Force t) {
  const std::size_t n = network.particle_count();
  std::vector<std::size_t> degree(n, 0);
  for (std::size_t c = 0; c < network.contact_count(); ++c)
    if (network.force(c) / g.graph.scale > t) {
      ++degree[network.contact_i(c)];
      ++degree[network.contact_j(c)];
    }
  for (std::size_t w = 0; w < network.wall_contact_count(); ++w)
    if (g.walls == WallRule::Any || network.wall_contact_force(w) / g.graph.scale > t)
      ++degree[network.wall_contact_particle(w)];
  Keep keep(n, 0);
  for (std::size_t p = 0; p < n; ++p) keep[p] = degree[p] >= 2 ? 1 : 0;
  return keep;
}

// sum e / sum s over the components of the contacts between kept particles
// with force / scale > t (0 without one); pairs: whether two-particle
// clusters count.
double shape_of(const ContactNetwork& network, const Keep& keep, Force scale, Force t, bool pairs) {
  const std::size_t n = network.particle_count();
  detail::UnionFind forest(n);
  std::vector<unsigned char> active(n, 0);
  std::vector<std::size_t> edges_at(n, 0), size_at(n, 0);
  const auto ci = network.contact_i();
  const auto cj = network.contact_j();
  const auto forces = network.forces();
  auto above = [&](std::size_t c) { return keep[ci[c]] && keep[cj[c]] && forces[c] / scale > t; };
  for (std::size_t c = 0; c < ci.size(); ++c) {
    if (!above(c)) continue;
    active[ci[c]] = active[cj[c]] = 1;
    const auto a = forest.find(ci[c]), b = forest.find(cj[c]);
    if (a != b) forest.merge_into(a < b ? a : b, a < b ? b : a);
  }
  for (std::size_t c = 0; c < ci.size(); ++c)
    if (above(c)) ++edges_at[forest.find(ci[c])];
  for (std::uint32_t p = 0; p < n; ++p)
    if (active[p]) ++size_at[forest.find(p)];
  std::size_t e = 0, s = 0;
  for (std::uint32_t r = 0; r < n; ++r) {
    if (size_at[r] == 0 || (!pairs && size_at[r] == 2)) continue;
    e += edges_at[r];
    s += size_at[r];
  }
  return s == 0 ? 0.0 : static_cast<double>(e) / static_cast<double>(s);
}

}  // namespace

std::vector<ShapeConventions> shape_conventions(const ContactNetwork& network, const StatsGraph& g,
                                                std::span<const Force> thresholds) {
  for (Force t : thresholds)
    if (std::isnan(t) || t < 0)
      throw InputError("force thresholds must be non-negative numbers, got " + std::to_string(t));
  if (network.particle_count() != g.graph.particles)
    throw InputError("S_p conventions: the network has " + std::to_string(network.particle_count()) +
                     " particles, its statistics graph " + std::to_string(g.graph.particles));
  // The statistics graph's own kept set: the graph does not record its
  // policy, but with none removed Remove keeps every particle, as Keep does.
  const auto policy = g.graph.rattlers_removed > 0 ? RattlerPolicy::Remove : RattlerPolicy::Keep;
  const Keep once = detail::rattler_keep(network, policy, g.graph.rattlers_removed, "S_p conventions");
  const Keep peeled = iterated(network);
  const Force scale = g.graph.scale;
  std::vector<ShapeConventions> out;
  out.reserve(thresholds.size());
  for (Force t : thresholds) {
    ShapeConventions s;
    s.threshold = t;
    s.single = shape_of(network, once, scale, t, true);
    s.iterated = shape_of(network, peeled, scale, t, true);
    s.per_threshold = shape_of(network, at_threshold(network, g, t), scale, t, true);
    s.without_pairs = shape_of(network, once, scale, t, false);
    out.push_back(s);
  }
  return out;
}

}  // namespace forcenet::topology
