// The sparse flag complex of a FilteredGraph, implicit: simplices are never
// stored, only named by a small integer key, and their cofacets and facets are
// recomputed from the sorted adjacency on demand (Ripser's "don't store what
// can be recomputed", for weighted graphs).
//
// Naming. Edges are numbered by their rank, the index in FilteredGraph::edges
// (decreasing value, ties by (u, v)). A k-simplex (k >= 1) has a unique latest
// edge: the one of highest rank, whose value is the simplex's value (the flag
// rule, superlevel: a clique enters with its weakest contact). Its key is
//   { rank of the latest edge, the other k - 1 vertices in decreasing order }.
// Comparing keys lexicographically is a total order on the k-simplices that
// lists them by non-increasing value; with faces placed before cofaces on
// ties (a face's latest edge never has a higher rank) it is a filtration
// order of the whole complex, so the diagrams computed in it are the
// filtration's (the diagram does not depend on how ties are broken).
// Keys hold 32-bit ranks and vertex ids, the types FilteredEdge already
// uses, so nothing in them can overflow whatever the network's size.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "../adjacency_rows.hpp"
#include "../workspace.hpp"
#include "forcenet/topology/filtration.hpp"

namespace forcenet::topology::native {

using Vertex = std::uint32_t;
using EdgeRank = std::uint32_t;
inline constexpr EdgeRank kNoEdge = std::numeric_limits<EdgeRank>::max();

// Key of a K-simplex, K >= 1: {latest edge rank, K - 1 other vertices descending},
// compared lexicographically. Not a bare std::array: its == and < go through
// memcmp and a three-way compare, which showed in profiles; these are inline,
// and the two-word keys of triangles compare as one 64-bit integer.
template <int K>
struct SimplexKey {
  std::array<std::uint32_t, static_cast<std::size_t>(K)> v;

  constexpr std::uint32_t& operator[](std::size_t i) noexcept { return v[i]; }
  constexpr const std::uint32_t& operator[](std::size_t i) const noexcept { return v[i]; }
  constexpr auto begin() const noexcept { return v.begin(); }
  constexpr auto end() const noexcept { return v.end(); }
  static constexpr std::size_t size() noexcept { return static_cast<std::size_t>(K); }

  friend constexpr bool operator==(const SimplexKey& a, const SimplexKey& b) noexcept {
    for (std::size_t i = 0; i < a.v.size(); ++i)
      if (a.v[i] != b.v[i]) return false;
    return true;
  }
  friend constexpr bool operator<(const SimplexKey& a, const SimplexKey& b) noexcept {
    if constexpr (K == 2) {
      return ((std::uint64_t{a.v[0]} << 32) | a.v[1]) < ((std::uint64_t{b.v[0]} << 32) | b.v[1]);
    } else {
      for (std::size_t i = 0; i < a.v.size(); ++i)
        if (a.v[i] != b.v[i]) return a.v[i] < b.v[i];
      return false;
    }
  }
  friend constexpr bool operator>(const SimplexKey& a, const SimplexKey& b) noexcept { return b < a; }
};

struct Neighbor {
  Vertex vertex;
  EdgeRank rank;  // of the edge to that neighbour
};

// Compressed sparse rows of the contact graph. Each row lists a vertex's
// neighbours in edge-rank order, which is the order the edges are filled in,
// so no row needs sorting; rows are short (the contact number), so looking a
// neighbour up is a scan, and common neighbours are found by a double loop.
class Adjacency {
public:
  explicit Adjacency(const FilteredGraph& graph) {
    detail::build_adjacency_rows(graph, offsets_, neighbors_, [](std::size_t rank, std::uint32_t w) {
      return Neighbor{w, static_cast<EdgeRank>(rank)};
    });
  }

  // The neighbours of v, by increasing edge rank.
  std::span<const Neighbor> neighbors(Vertex v) const noexcept {
    return {neighbors_.data() + offsets_[v], offsets_[v + 1] - offsets_[v]};
  }
  std::size_t degree(Vertex v) const noexcept { return offsets_[v + 1] - offsets_[v]; }

  // Rank of the edge {v, w}, or kNoEdge.
  EdgeRank rank(Vertex v, Vertex w) const noexcept {
    for (const auto& nb : neighbors(v))
      if (nb.vertex == w) return nb.rank;
    return kNoEdge;
  }

  // Hints that the row of v is needed soon: first its offsets, then (once
  // those are cached) the row itself.
  void prefetch_offsets(Vertex v) const noexcept { __builtin_prefetch(&offsets_[v]); }
  void prefetch_row(Vertex v) const noexcept { __builtin_prefetch(neighbors_.data() + offsets_[v]); }

  // How many edges ahead the loops that walk edges in value order prefetch.
  static constexpr std::size_t kPrefetchDistance = detail::kAdjacencyPrefetchDistance;

  std::size_t memory_bytes() const noexcept {
    return offsets_.capacity() * sizeof(std::size_t) + neighbors_.capacity() * sizeof(Neighbor);
  }

  Adjacency(const Adjacency&) = delete;
  Adjacency& operator=(const Adjacency&) = delete;

private:
  // Kept by the thread for the next network (workspace.hpp).
  detail::Pooled<std::size_t> offsets_pool_;
  detail::Pooled<Neighbor> neighbors_pool_;
  std::vector<std::size_t>& offsets_ = *offsets_pool_;
  std::vector<Neighbor>& neighbors_ = *neighbors_pool_;
};

// The operations the cohomology reduction needs on K-simplices.
class FlagComplex {
public:
  FlagComplex(const FilteredGraph& graph, const Adjacency& adjacency)
      : edges_(graph.edges), adjacency_(adjacency) {}

  const Adjacency& adjacency() const noexcept { return adjacency_; }
  std::size_t edge_count() const noexcept { return edges_.size(); }
  const FilteredEdge& edge(EdgeRank r) const noexcept { return edges_[r]; }

  template <int K>
  Force value(const SimplexKey<K>& s) const noexcept {
    return edges_[s[0]].value;
  }

  // The K + 1 vertices of a K-simplex: the latest edge's two, then the others.
  template <int K>
  std::array<Vertex, K + 1> vertices(const SimplexKey<K>& s) const noexcept {
    std::array<Vertex, K + 1> out{};
    out[0] = edges_[s[0]].u;
    out[1] = edges_[s[0]].v;
    for (int i = 1; i < K; ++i) out[static_cast<std::size_t>(i + 1)] = s[static_cast<std::size_t>(i)];
    return out;
  }

  // Calls f(cofacet key) for every (K+1)-simplex that has s as a facet, in no
  // particular order.
  template <int K, class F>
  void for_each_cofacet(const SimplexKey<K>& s, F&& f) const {
    const auto vs = vertices<K>(s);
    if constexpr (K == 1) {
      // Common neighbours of the two ends are the apexes.
      const auto a = adjacency_.neighbors(vs[0]);
      const auto b = adjacency_.neighbors(vs[1]);
      for (const auto& x : a)
        for (const auto& y : b)
          if (x.vertex == y.vertex) f(cofacet_key<1>(s, vs, x.vertex, {x.rank, y.rank}));
    } else {
      // Walk the shortest row and look the apex up in the others.
      std::size_t shortest = 0;
      for (std::size_t k = 1; k < vs.size(); ++k)
        if (adjacency_.degree(vs[k]) < adjacency_.degree(vs[shortest])) shortest = k;
      std::array<EdgeRank, K + 1> ranks{};
      for (const auto& nb : adjacency_.neighbors(vs[shortest])) {
        bool clique = true;
        for (std::size_t k = 0; k < vs.size() && clique; ++k) {
          ranks[k] = k == shortest ? nb.rank : adjacency_.rank(vs[k], nb.vertex);
          clique = ranks[k] != kNoEdge;
        }
        if (clique) f(cofacet_key<K>(s, vs, nb.vertex, ranks));
      }
    }
  }

  // The earliest cofacet in the filtration order (smallest key), if any.
  template <int K>
  bool earliest_cofacet(const SimplexKey<K>& s, SimplexKey<K + 1>& out) const {
    bool found = false;
    for_each_cofacet<K>(s, [&](const SimplexKey<K + 1>& c) {
      if (!found || c < out) out = c;
      found = true;
    });
    return found;
  }

  // The latest facet (largest key) of a (K+1)-simplex, K >= 1: the facets
  // that keep the latest edge share its value, and of those the one without
  // the smallest other vertex (the last one of the key) has the largest key.
  template <int K>
  static SimplexKey<K> latest_facet(const SimplexKey<K + 1>& t) noexcept {
    SimplexKey<K> out{};
    for (int i = 0; i < K; ++i) out[static_cast<std::size_t>(i)] = t[static_cast<std::size_t>(i)];
    return out;
  }

  // Calls f(key) for every K-simplex (K >= 2) in decreasing key order, i.e.
  // reverse filtration order: by latest edge from the last, then by the other
  // vertices, lexicographically from the largest.
  template <int K, class F>
  void for_each_simplex_descending(F&& f) const {
    static_assert(K >= 2);
    std::vector<Vertex> apex;
    SimplexKey<K> key{};
    for (std::size_t r = edges_.size(); r-- > 0;) {
      const auto rank = static_cast<EdgeRank>(r);
      // Apexes: common neighbours joined to both ends by earlier edges.
      apex.clear();
      // Rows are in rank order: only their prefixes below `rank` can hold apexes.
      for (const auto& x : adjacency_.neighbors(edges_[r].u)) {
        if (x.rank >= rank) break;
        for (const auto& y : adjacency_.neighbors(edges_[r].v)) {
          if (y.rank >= rank) break;
          if (x.vertex == y.vertex) apex.push_back(x.vertex);
        }
      }
      std::sort(apex.begin(), apex.end());
      if (apex.size() < static_cast<std::size_t>(K - 1)) continue;
      key[0] = rank;
      choose_descending<K>(apex, apex.size(), 1, rank, key, f);
    }
  }

private:
  // The cofacet s + {w}; ranks[k] is the rank of the edge {vs[k], w}.
  template <int K>
  static SimplexKey<K + 1> cofacet_key(const SimplexKey<K>& s, const std::array<Vertex, K + 1>& vs, Vertex w,
                                       const std::array<EdgeRank, K + 1>& ranks) noexcept {
    std::size_t top = 0;
    for (std::size_t k = 1; k < ranks.size(); ++k)
      if (ranks[k] > ranks[top]) top = k;
    SimplexKey<K + 1> out{};
    std::size_t n = 1;
    if (ranks[top] < s[0]) {
      // The latest edge stays: the others gain w.
      out[0] = s[0];
      for (int i = 1; i < K; ++i) out[n++] = s[static_cast<std::size_t>(i)];
      out[n++] = w;
    } else {
      // The edge {vs[top], w} is the new latest: the others are the rest of s.
      out[0] = ranks[top];
      for (std::size_t k = 0; k < vs.size(); ++k)
        if (k != top) out[n++] = vs[k];
    }
    // Insertion sort of the (at most four) other vertices, decreasing.
    for (std::size_t i = 2; i < out.size(); ++i)
      for (std::size_t k = i; k > 1 && out[k] > out[k - 1]; --k) std::swap(out[k], out[k - 1]);
    return out;
  }

  // Fills key[pos..K-1] with decreasing vertices from apex[0..end) (sorted
  // ascending) that form a clique of edges earlier than `latest` with the
  // vertices already chosen, calling f for each completed key in decreasing
  // key order.
  template <int K, class F>
  void choose_descending(const std::vector<Vertex>& apex, std::size_t end, std::size_t pos, EdgeRank latest,
                         SimplexKey<K>& key, F& f) const {
    for (std::size_t i = end; i-- > 0;) {
      const Vertex x = apex[i];
      bool ok = true;
      for (std::size_t p = 1; p < pos && ok; ++p) {
        const EdgeRank r = adjacency_.rank(key[p], x);
        ok = r != kNoEdge && r < latest;
      }
      if (!ok) continue;
      key[pos] = x;
      if (pos + 1 == static_cast<std::size_t>(K)) {
        f(static_cast<const SimplexKey<K>&>(key));
      } else {
        choose_descending<K>(apex, i, pos + 1, latest, key, f);
      }
    }
  }

  const std::vector<FilteredEdge>& edges_;
  const Adjacency& adjacency_;
};

}  // namespace forcenet::topology::native
