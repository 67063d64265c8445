#include "native_backend.hpp"

#include <cstdint>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

#include "forcenet/error.hpp"
#include "forcenet/topology/resources.hpp"
#include "native/cohomology.hpp"
#include "native/flag_complex.hpp"
#include "union_find.hpp"
#include "workspace.hpp"

namespace forcenet::topology {

namespace {

using native::EdgeRank;
using native::SimplexKey;
using native::Vertex;

// H0 by union-find over the edges in filtration order (decreasing value).
// Elder rule: when two components meet at an edge, the one born later (lower
// birth value) dies there. Returns which edges joined two components: they
// are the pivots of dimension 0, cleared from the H1 columns (in `joins`).
void zero_dimensional(const FilteredGraph& graph, Diagram& diagram, std::vector<bool>& joins) {
  const std::size_t n = graph.vertex_count();
  detail::Pooled<Vertex> parent_pool;
  // The root of a component is its eldest vertex, so its birth is vertex_value[root].
  detail::UnionFind components(n, std::move(*parent_pool));
  joins.assign(graph.edges.size(), false);
  for (std::size_t r = 0; r < graph.edges.size(); ++r) {
    const auto& e = graph.edges[r];
    Vertex a = components.find(e.u), b = components.find(e.v);
    if (a == b) continue;
    joins[r] = true;
    if (graph.vertex_value[a] < graph.vertex_value[b]) std::swap(a, b);  // a is the elder
    components.merge_into(a, b);
    const Force birth = graph.vertex_value[b];
    if (birth > e.value) diagram.pairs.push_back({birth, e.value});
  }
  for (std::size_t v = 0; v < n; ++v)
    if (components.is_root(static_cast<Vertex>(v))) diagram.essential.push_back(graph.vertex_value[v]);
  *parent_pool = std::move(components).release();
}

// Reduces dimension K (K >= 2) from `columns`, its uncleared K-simplices in
// decreasing key order; then, if more dimensions are wanted, assembles the
// uncleared (K+1)-simplices and recurses. Dimension 1 is reduced in compute()
// itself, where its columns are the edges and need no list.
template <int K>
void reduce_from(const native::FlagComplex& complex, const FilteredGraph& graph,
                 const std::vector<SimplexKey<K>>& columns, std::vector<Diagram>& diagrams);

template <int K>
void reduce_next(const native::FlagComplex& complex, const FilteredGraph& graph,
                 const native::CoboundaryReduction<K>& previous, std::vector<Diagram>& diagrams) {
  if constexpr (K + 1 <= 3) {
    if (graph.max_hom < K + 1) return;
    detail::Pooled<SimplexKey<K + 1>> columns_pool;
    std::vector<SimplexKey<K + 1>>& columns = *columns_pool;
    complex.for_each_simplex_descending<K + 1>([&](const SimplexKey<K + 1>& s) {
      if (!previous.is_pivot(s)) columns.push_back(s);
    });
    reduce_from<K + 1>(complex, graph, columns, diagrams);
  } else {
    // FiltrationOptions allows max_hom <= 3 (H3 needs 4-simplices as cofacets).
    if (graph.max_hom > K) throw InputError("native backend: homology above dimension 3 is not supported");
  }
}

template <int K>
void reduce_from(const native::FlagComplex& complex, const FilteredGraph& graph,
                 const std::vector<SimplexKey<K>>& columns, std::vector<Diagram>& diagrams) {
  Diagram& diagram = diagrams[K];
  if (graph.max_simplex_dim <= K) {
    // A truncated complex (FiltrationOptions::max_simplex_dim): no
    // (K+1)-simplices, so every uncleared K-simplex is a class that never dies.
    for (const auto& c : columns) diagram.essential.push_back(complex.value<K>(c));
    return;
  }
  native::CoboundaryReduction<K> reduction(complex);
  for (const auto& c : columns) reduction.reduce(c, diagram);
  reduce_next<K>(complex, graph, reduction, diagrams);
}

// The backend keeps the adjacency (two 8-byte neighbours per edge plus
// offsets), the apparent-pair table (4 bytes per edge), the union-find and,
// for H2 and above, the list of uncleared triangles (8 bytes each, up to 16
// with the vector's growth) or tetrahedra (12, up to 24). Cochains of
// non-apparent pairs come on top; they are few on contact networks and are
// not bounded here.
constexpr double kBytesPerEdge = 16 + 4 + 1;
constexpr double kBytesPerVertex = 8 + 4 + 1;

}  // namespace

double NativeBackend::working_bytes(const FilteredGraph& graph, const ComplexEstimate& complex) const {
  double bytes = kBytesPerEdge * static_cast<double>(complex.edges) + kBytesPerVertex * static_cast<double>(complex.vertices);
  // Only the top built dimension's simplices are listed (H_k needs the (k+1)-simplices
  // as cofacets, which are enumerated, never stored; the k-simplices are the columns).
  if (graph.max_hom >= 2) bytes += 16 * complex.triangles;
  if (graph.max_hom >= 3) bytes += 24 * complex.tetrahedra;
  return bytes;
}

std::vector<Diagram> NativeBackend::compute(const FilteredGraph& graph, std::size_t* simplices) const {
  std::vector<Diagram> diagrams(static_cast<std::size_t>(graph.max_hom) + 1);
  for (int k = 0; k <= graph.max_hom; ++k) diagrams[static_cast<std::size_t>(k)].dim = k;
  if (simplices) *simplices = 0;
  if (graph.edges.size() >= std::numeric_limits<EdgeRank>::max() - 1)
    throw InputError("native backend: more than 4 294 967 293 contacts");

  detail::Pooled<bool> joins_pool;
  std::vector<bool>& joins = *joins_pool;
  zero_dimensional(graph, diagrams[0], joins);
  if (graph.max_hom >= 1) {
    if (graph.max_simplex_dim < 2) {
      // No triangles: every cycle of the graph is a loop that never dies.
      for (std::size_t r = 0; r < graph.edges.size(); ++r)
        if (!joins[r]) diagrams[1].essential.push_back(graph.edges[r].value);
    } else {
      const native::Adjacency adjacency(graph);
      const native::FlagComplex complex(graph, adjacency);
      detail::Pooled<SimplexKey<2>> triangles_pool;
      std::vector<SimplexKey<2>>& triangles = *triangles_pool;
      {
        native::CoboundaryReduction<1> reduction(complex);
        if (graph.max_hom >= 2) reduction.collect_triangles(&triangles);
        // Columns of dimension 1 are the edges that closed a cycle, latest first.
        constexpr std::size_t ahead = native::Adjacency::kPrefetchDistance;
        for (std::size_t r = graph.edges.size(); r-- > 0;) {
          // Columns come in value order, their rows at random: prefetch.
          if (r >= ahead) {
            adjacency.prefetch_offsets(graph.edges[r - ahead].u);
            adjacency.prefetch_offsets(graph.edges[r - ahead].v);
          }
          if (r >= ahead / 2) {
            adjacency.prefetch_row(graph.edges[r - ahead / 2].u);
            adjacency.prefetch_row(graph.edges[r - ahead / 2].v);
          }
          if (!joins[r]) reduction.reduce({static_cast<EdgeRank>(r)}, diagrams[1]);
        }
        // Clearing: triangles that were pivots reduce to zero in dimension 2.
        std::erase_if(triangles, [&](const SimplexKey<2>& t) { return reduction.is_pivot(t); });
        triangles.shrink_to_fit();  // the peak of dimension 2 stays what the memory estimate says
      }
      if (graph.max_hom >= 2) reduce_from<2>(complex, graph, triangles, diagrams);
    }
  }
  for (auto& d : diagrams) d.canonicalize();
  return diagrams;
}

}  // namespace forcenet::topology
