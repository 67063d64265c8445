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
#include "workspace.hpp"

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

bool by_pair(const FilteredEdge& a, const FilteredEdge& b) { return a.u < b.u || (a.u == b.u && a.v < b.v); }

bool by_decreasing_value(const FilteredEdge& a, const FilteredEdge& b) {
  return a.value > b.value || (a.value == b.value && by_pair(a, b));
}

template <class Less>
void insertion_sort(FilteredEdge* first, std::size_t size, const Less& less) {
  for (std::size_t k = 1; k < size; ++k) {
    const FilteredEdge e = first[k];
    std::size_t m = k;
    for (; m > 0 && less(e, first[m - 1]); --m) first[m] = first[m - 1];
    first[m] = e;
  }
}

// The kept contacts as records {smaller index, larger index, force}, ordered
// by (smaller, larger): one counting sort by the smaller index, written
// straight from the network into the one array that becomes the edges, then
// each particle's few records sorted by the larger index. No second array:
// on a busy machine the first touch of fresh pages costs as much as the
// sorting itself, so the build touches as little new memory as it can.
void contacts_by_pair(const ContactNetwork& network, const std::vector<unsigned char>& keep, std::size_t kept_count,
                      std::vector<FilteredEdge>& records) {
  const std::size_t n = network.particle_count();
  const auto ci = network.contact_i();
  const auto cj = network.contact_j();
  const auto forces = network.forces();
  // end[p + 1] counts, then bounds, then (as the write cursor of particle p
  // moves from its start to its end) ends: afterwards particle p's records
  // are [end[p], end[p + 1]). One array of n + 1 counters, not two.
  detail::Pooled<std::size_t> end_pool;
  std::vector<std::size_t>& end = *end_pool;
  end.assign(n + 1, 0);
  for (std::size_t c = 0; c < ci.size(); ++c)
    if (keep[ci[c]] && keep[cj[c]]) ++end[std::min(ci[c], cj[c]) + 1];
  for (std::size_t p = 0; p < n; ++p) end[p + 1] += end[p];
  records.resize(kept_count);
  for (std::size_t c = 0; c < ci.size(); ++c)
    if (keep[ci[c]] && keep[cj[c]])
      records[end[std::min(ci[c], cj[c])]++] = {std::min(ci[c], cj[c]), std::max(ci[c], cj[c]), forces[c]};
  // end[p] now holds particle p's end; shift so that end[p] is its start again.
  for (std::size_t p = n; p > 0; --p) end[p] = end[p - 1];
  end[0] = 0;
  for (std::size_t p = 0; p < n; ++p) {
    FilteredEdge* first = records.data() + end[p];
    const std::size_t size = end[p + 1] - end[p];
    if (size <= 32) insertion_sort(first, size, by_pair);
    else std::sort(first, first + size, by_pair);  // a hub: keep it n log n
  }
}

// The records are sorted by pair, so a duplicate sits next to its twin and
// finding out costs one pass over what the sort left; which repeat is named is
// the network's rule (ContactNetwork::first_repeated_contact), as in every
// builder's message.
void reject_duplicates(const ContactNetwork& network, const std::vector<FilteredEdge>& ordered) {
  for (std::size_t k = 1; k < ordered.size(); ++k)
    if (ordered[k - 1].u == ordered[k].u && ordered[k - 1].v == ordered[k].v) {
      const auto repeat = network.first_repeated_contact();
      if (!repeat) throw Error("build_filtration: a repeated pair the network does not find");  // unreachable
      const auto c = repeat->first;
      const auto a = std::min(network.contact_i(c), network.contact_j(c)), b = std::max(network.contact_i(c), network.contact_j(c));
      throw InputError("particles " + std::to_string(network.id(a)) + " and " + std::to_string(network.id(b)) +
                       " are in contact twice");
    }
}

// Byte `byte` (0 = lowest) of the key that orders edges by decreasing value:
// the complement of the value's bits (positive doubles order like their bit patterns).
unsigned digit(const FilteredEdge& e, int byte) {
  return static_cast<unsigned>((~std::bit_cast<std::uint64_t>(e.value) >> (8 * byte)) & 0xffu);
}

// In-place MSD radix sort (American flag sort) by decreasing value, a byte a
// level from the top, a level skipped when one byte value holds everything;
// small buckets by insertion sort and equal values by (u, v), so the order
// is exactly the comparison order (value, then u, then v) without a buffer.
void sort_by_decreasing_value(FilteredEdge* first, std::size_t size, int byte) {
  for (;;) {
    if (size <= 32) return insertion_sort(first, size, by_decreasing_value);
    if (byte < 0) return std::sort(first, first + size, by_pair);  // all values equal
    std::array<std::size_t, 256> count{};
    for (std::size_t k = 0; k < size; ++k) ++count[digit(first[k], byte)];
    if (std::find(count.begin(), count.end(), size) == count.end()) break;
    --byte;  // one byte value for all: the next byte decides
  }
  std::array<std::size_t, 256> count{}, head{}, end{};
  for (std::size_t k = 0; k < size; ++k) ++count[digit(first[k], byte)];
  std::size_t offset = 0;
  for (unsigned b = 0; b < 256; ++b) {
    head[b] = offset;
    offset += count[b];
    end[b] = offset;
  }
  // Cycle every element into its bucket.
  for (unsigned b = 0; b < 256; ++b)
    while (head[b] < end[b]) {
      FilteredEdge e = first[head[b]];
      unsigned d = digit(e, byte);
      while (d != b) {
        std::swap(e, first[head[d]++]);
        d = digit(e, byte);
      }
      first[head[b]++] = e;
    }
  for (unsigned b = 0; b < 256; ++b) {
    const std::size_t from = end[b] - count[b];
    if (count[b] > 1) sort_by_decreasing_value(first + from, count[b], byte - 1);
  }
}

template <class Normalise>
void build_edges(const ContactNetwork& network, const std::vector<unsigned char>& keep, std::size_t kept_count,
                 const Normalise& normalised, FilteredGraph& g) {
  std::vector<FilteredEdge>& edges = g.edges;
  contacts_by_pair(network, keep, kept_count, edges);
  reject_duplicates(network, edges);

  // Dense vertex ids in particle order, for particles with a positive-force contact.
  // A positive force whose normalised value underflows to 0 (1e-300 next to a
  // mean of 1e299) is treated like a zero-force contact: it never enters.
  constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  detail::Pooled<std::uint32_t> vertex_of_pool;
  std::vector<std::uint32_t>& vertex_of = *vertex_of_pool;
  vertex_of.assign(network.particle_count(), kNone);
  for (const auto& r : edges)
    if (normalised(r.value) > 0) vertex_of[r.u] = vertex_of[r.v] = 0;
  for (std::size_t p = 0; p < vertex_of.size(); ++p) {
    if (vertex_of[p] == kNone) continue;
    vertex_of[p] = static_cast<std::uint32_t>(g.vertex_particle.size());
    g.vertex_particle.push_back(static_cast<ParticleIndex>(p));
  }
  g.vertex_value.assign(g.vertex_particle.size(), 0);

  // In place: records become edges. Vertex ids grow with the particle index,
  // so the edges stay in (u, v) order.
  std::size_t kept_edges = 0;
  for (const auto& r : edges) {
    const Force value = normalised(r.value);
    if (!(value > 0)) continue;
    const std::uint32_t u = vertex_of[r.u], v = vertex_of[r.v];
    edges[kept_edges++] = {u, v, value};
    g.vertex_value[u] = std::max(g.vertex_value[u], value);
    g.vertex_value[v] = std::max(g.vertex_value[v], value);
  }
  edges.resize(kept_edges);
  sort_by_decreasing_value(edges.data(), edges.size(), 7);
}

}  // namespace

FilteredGraph build_filtration(const ContactNetwork& network, const FiltrationOptions& options) {
  FilteredGraph g;
  build_filtration(network, options, g);
  return g;
}

void build_filtration(const ContactNetwork& network, const FiltrationOptions& options, FilteredGraph& g) {
  {
    // Everything is set afresh; only the arrays' memory is kept.
    FilteredGraph fresh;
    fresh.vertex_particle.swap(g.vertex_particle);
    fresh.vertex_value.swap(g.vertex_value);
    fresh.edges.swap(g.edges);
    fresh.vertex_particle.clear();
    fresh.vertex_value.clear();
    fresh.edges.clear();
    g = std::move(fresh);
  }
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
  detail::Pooled<unsigned char> keep_pool, degree_pool;
  std::vector<unsigned char>& keep = *keep_pool;
  keep.assign(n, 1);
  if (options.rattlers == RattlerPolicy::Remove) {
    // Degrees saturate at 2: only "fewer than 2" matters, and a byte each keeps the pass in cache.
    std::vector<unsigned char>& degree = *degree_pool;
    degree.assign(n, 0);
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

  build_edges(network, keep, kept_count, normalised, g);
}

}  // namespace forcenet::topology
