// Compressed sparse rows of a FilteredGraph's edges, the one builder of the
// library's adjacency (the native backend's flag complex, the
// representatives' path search). Row v lists v's neighbours in edge-rank
// order (the order of FilteredGraph::edges), which is the order they are
// filled in, so no row needs sorting.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "forcenet/topology/filtration.hpp"
#include "workspace.hpp"

namespace forcenet::topology::detail {

// How many edges ahead loops that walk edges in value order prefetch.
inline constexpr std::size_t kAdjacencyPrefetchDistance = 16;

// offsets gets vertex_count() + 1 entries, rows 2 * edges.size():
// rows[offsets[v] .. offsets[v + 1]) are make(rank, w) for each edge {v, w}.
template <class Entry, class Make>
void build_adjacency_rows(const FilteredGraph& graph, std::vector<std::size_t>& offsets, std::vector<Entry>& rows,
                          Make make) {
  const std::size_t n = graph.vertex_count();
  offsets.assign(n + 1, 0);
  for (const auto& e : graph.edges) {
    ++offsets[e.u + 1];
    ++offsets[e.v + 1];
  }
  for (std::size_t v = 0; v < n; ++v) offsets[v + 1] += offsets[v];
  rows.resize(2 * graph.edges.size());
  Pooled<std::size_t> fill_pool;
  std::vector<std::size_t>& fill = *fill_pool;
  fill.assign(offsets.begin(), offsets.end() - 1);
  const std::size_t m = graph.edges.size();
  constexpr std::size_t ahead = kAdjacencyPrefetchDistance;
  for (std::size_t r = 0; r < m; ++r) {
    // Edges come in value order, so the rows are touched at random: ask for
    // the cache lines of a later edge now, so the misses overlap.
    if (r + ahead < m) {
      const auto& later = graph.edges[r + ahead];
      __builtin_prefetch(&fill[later.u], 1);
      __builtin_prefetch(&fill[later.v], 1);
    }
    if (r + ahead / 2 < m) {
      const auto& later = graph.edges[r + ahead / 2];
      __builtin_prefetch(&rows[fill[later.u]], 1);
      __builtin_prefetch(&rows[fill[later.v]], 1);
    }
    const auto& e = graph.edges[r];
    rows[fill[e.u]++] = make(r, e.v);
    rows[fill[e.v]++] = make(r, e.u);
  }
}

}  // namespace forcenet::topology::detail
