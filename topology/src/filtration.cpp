#include "forcenet/topology/filtration.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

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

// Kept contacts ordered by (smaller, larger) particle index with two stable
// counting sorts (by the larger index, then by the smaller): linear in the
// contacts and the particles, where a comparison sort of 64-bit keys was
// the second most expensive step of the build.
template <class Index>
std::vector<Index> contacts_by_pair(const ContactNetwork& network, const std::vector<unsigned char>& keep,
                                    std::size_t kept_count) {
  const std::size_t n = network.particle_count();
  const auto ci = network.contact_i();
  const auto cj = network.contact_j();
  std::vector<Index> count(n + 1, 0);
  for (std::size_t c = 0; c < ci.size(); ++c)
    if (keep[ci[c]] && keep[cj[c]]) ++count[std::max(ci[c], cj[c]) + 1];
  for (std::size_t p = 0; p < n; ++p) count[p + 1] += count[p];
  std::vector<Index> by_high(kept_count);
  for (std::size_t c = 0; c < ci.size(); ++c)
    if (keep[ci[c]] && keep[cj[c]]) by_high[count[std::max(ci[c], cj[c])]++] = static_cast<Index>(c);
  std::fill(count.begin(), count.end(), 0);
  for (Index c : by_high) ++count[std::min(ci[c], cj[c]) + 1];
  for (std::size_t p = 0; p < n; ++p) count[p + 1] += count[p];
  std::vector<Index> ordered(kept_count);
  for (Index c : by_high) ordered[count[std::min(ci[c], cj[c])]++] = c;
  return ordered;
}

// The pairs are sorted, so a duplicate sits next to its twin; the first one
// found is the smallest duplicated pair, the one the message has always named.
template <class Index>
void reject_duplicates(const ContactNetwork& network, const std::vector<Index>& ordered) {
  const auto ci = network.contact_i();
  const auto cj = network.contact_j();
  for (std::size_t k = 1; k < ordered.size(); ++k) {
    const Index x = ordered[k - 1], y = ordered[k];
    const ParticleIndex a = std::min(ci[x], cj[x]), b = std::max(ci[x], cj[x]);
    if (a == std::min(ci[y], cj[y]) && b == std::max(ci[y], cj[y]))
      throw InputError("particles " + std::to_string(network.id(a)) + " and " + std::to_string(network.id(b)) +
                       " are in contact twice");
  }
}

// Sorts edges that are already in (u, v) order by decreasing value, ties kept
// in (u, v) order: a stable LSD radix sort on the value's bits (positive
// doubles order like their bit patterns), a byte a pass (256 buckets, whose
// write positions stay in L1; 2048 buckets were 4x slower), passes whose
// digit is the same for every edge skipped (the top byte usually is).
void sort_by_decreasing_value(std::vector<FilteredEdge>& edges) {
  constexpr int kBits = 8, kPasses = 8;
  constexpr std::size_t kBuckets = std::size_t{1} << kBits;
  auto key = [](const FilteredEdge& e) { return ~std::bit_cast<std::uint64_t>(e.value); };
  std::vector<std::array<std::size_t, kBuckets>> count(kPasses);
  for (auto& c : count) c.fill(0);
  for (const auto& e : edges) {
    const std::uint64_t k = key(e);
    for (int pass = 0; pass < kPasses; ++pass) ++count[pass][(k >> (pass * kBits)) & (kBuckets - 1)];
  }
  std::vector<FilteredEdge> buffer;
  for (int pass = 0; pass < kPasses; ++pass) {
    auto& c = count[pass];
    if (std::find(c.begin(), c.end(), edges.size()) != c.end()) continue;  // one digit for all
    if (buffer.empty()) buffer.resize(edges.size());
    std::size_t offset = 0;
    for (auto& slot : c) offset += std::exchange(slot, offset);
    for (const auto& e : edges) buffer[c[(key(e) >> (pass * kBits)) & (kBuckets - 1)]++] = e;
    edges.swap(buffer);
  }
}

// Index numbers the contacts: 32 bits while they fit (every real network),
// which halves the scratch arrays.
template <class Index, class Normalise>
void build_edges(const ContactNetwork& network, const std::vector<unsigned char>& keep, std::size_t kept_count,
                 const Normalise& normalised, FilteredGraph& g) {
  const auto ci = network.contact_i();
  const auto cj = network.contact_j();
  const auto forces = network.forces();
  std::vector<Index> ordered = contacts_by_pair<Index>(network, keep, kept_count);
  reject_duplicates(network, ordered);

  // Dense vertex ids in particle order, for particles with a positive-force contact.
  constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> vertex_of(network.particle_count(), kNone);
  std::vector<Force> values(ordered.size());
  // A positive force whose normalised value underflows to 0 (1e-300 next to a
  // mean of 1e299) is treated like a zero-force contact: it never enters.
  std::size_t positive = 0;
  for (std::size_t k = 0; k < ordered.size(); ++k) {
    const Index c = ordered[k];
    values[k] = normalised(forces[c]);
    if (values[k] > 0) {
      vertex_of[ci[c]] = 0;
      vertex_of[cj[c]] = 0;
      ++positive;
    }
  }
  for (std::size_t p = 0; p < vertex_of.size(); ++p) {
    if (vertex_of[p] == kNone) continue;
    vertex_of[p] = static_cast<std::uint32_t>(g.vertex_particle.size());
    g.vertex_particle.push_back(static_cast<ParticleIndex>(p));
  }
  g.vertex_value.assign(g.vertex_particle.size(), 0);

  // Vertex ids grow with the particle index, so the edges come out in (u, v) order.
  g.edges.reserve(positive);
  for (std::size_t k = 0; k < ordered.size(); ++k) {
    const Force value = values[k];
    if (!(value > 0)) continue;
    const Index c = ordered[k];
    std::uint32_t u = vertex_of[ci[c]];
    std::uint32_t v = vertex_of[cj[c]];
    if (u > v) std::swap(u, v);
    g.edges.push_back({u, v, value});
    g.vertex_value[u] = std::max(g.vertex_value[u], value);
    g.vertex_value[v] = std::max(g.vertex_value[v], value);
  }
  std::vector<Index>().swap(ordered);
  std::vector<Force>().swap(values);
  std::vector<std::uint32_t>().swap(vertex_of);
  sort_by_decreasing_value(g.edges);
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
  g.network_bytes = network.memory_bytes();

  // Rattlers are decided once, on the input network, wall contacts counted.
  const std::size_t n = network.particle_count();
  const auto ci = network.contact_i();
  const auto cj = network.contact_j();
  const auto forces = network.forces();
  std::vector<unsigned char> keep(n, 1);
  if (options.rattlers == RattlerPolicy::Remove) {
    // Degrees saturate at 2: only "fewer than 2" matters, and a byte each keeps the pass in cache.
    std::vector<unsigned char> degree(n, 0);
    auto touch = [&](ParticleIndex p) { degree[p] = static_cast<unsigned char>(degree[p] + (degree[p] < 2)); };
    for (std::size_t c = 0; c < ci.size(); ++c) {
      touch(ci[c]);
      touch(cj[c]);
    }
    for (std::size_t w = 0; w < network.wall_contact_count(); ++w) touch(network.wall_contact_particle(w));
    for (std::size_t p = 0; p < n; ++p)
      if (degree[p] < 2) {
        keep[p] = 0;
        ++g.rattlers_removed;
      }
  }

  // The sum runs in contact order, as it always has, so the mean is the same to the bit.
  std::size_t kept_count = 0;
  Force sum = 0;
  for (std::size_t c = 0; c < ci.size(); ++c) {
    if (!keep[ci[c]] || !keep[cj[c]]) continue;
    ++kept_count;
    sum += forces[c];
    if (forces[c] == 0) ++g.zero_force_contacts;
  }
  g.contacts = kept_count;
  g.mean_force = kept_count == 0 ? 0 : sum / static_cast<Force>(kept_count);
  g.scale = (options.normalize == Normalization::Mean && g.mean_force > 0) ? g.mean_force : 1;

  // The plain sum overflows when forces are near the top of the double range
  // (1e308 + 1.5e308), and a mean below DBL_MIN is a denormal with only a few
  // significant bits. Then every force is first divided by the largest one,
  // which keeps the sum and the mean of the quotients in [1/n, 1]: f / <F> =
  // (f / max) / mean(f / max). Ordinary inputs keep the plain division.
  Force largest = 0;
  Force relative_mean = 0;  // mean(f / largest); 0 means "divide by scale"
  if (options.normalize == Normalization::Mean && kept_count > 0 &&
      (!std::isfinite(sum) || g.mean_force < std::numeric_limits<Force>::min())) {
    for (std::size_t c = 0; c < ci.size(); ++c)
      if (keep[ci[c]] && keep[cj[c]]) largest = std::max(largest, forces[c]);
    if (largest > 0) {
      Force relative_sum = 0;
      for (std::size_t c = 0; c < ci.size(); ++c)
        if (keep[ci[c]] && keep[cj[c]]) relative_sum += forces[c] / largest;
      relative_mean = relative_sum / static_cast<Force>(kept_count);
      g.mean_force = largest * relative_mean;  // may round, but is finite and > 0
      g.scale = g.mean_force;
    }
  }
  auto normalised = [&](Force f) { return relative_mean > 0 ? (f / largest) / relative_mean : f / g.scale; };

  if (ci.size() < std::numeric_limits<std::uint32_t>::max())
    build_edges<std::uint32_t>(network, keep, kept_count, normalised, g);
  else
    build_edges<std::size_t>(network, keep, kept_count, normalised, g);
  return g;
}

}  // namespace forcenet::topology
