// The one union-find of the library (H0 of the native backend, the clusters
// of the network statistics, the cluster birth of each contact). It keeps
// only the forest; what a caller tracks per component (the eldest vertex, a
// size, a maximum force) lives in the caller's arrays indexed by root, and the
// caller decides which root survives a merge, since that choice is the
// algorithm (the elder rule, union by size).
#pragma once

#include <cstddef>
#include <cstdint>
#include <numeric>
#include <utility>
#include <vector>

namespace forcenet::topology::detail {

class UnionFind {
public:
  using Vertex = std::uint32_t;

  // n singletons. `storage` lends the parent array's memory (e.g. a Pooled
  // vector's); release() hands it back.
  explicit UnionFind(std::size_t n, std::vector<Vertex> storage = {}) : parent_(std::move(storage)) {
    parent_.resize(n);
    std::iota(parent_.begin(), parent_.end(), Vertex{0});
  }

  // The root of v's component, halving the path on the way.
  Vertex find(Vertex v) noexcept {
    while (parent_[v] != v) {
      parent_[v] = parent_[parent_[v]];
      v = parent_[v];
    }
    return v;
  }

  // Makes the root `absorbed` a child of the root `survivor` (both roots,
  // distinct).
  void merge_into(Vertex survivor, Vertex absorbed) noexcept { parent_[absorbed] = survivor; }

  bool is_root(Vertex v) const noexcept { return parent_[v] == v; }
  std::size_t size() const noexcept { return parent_.size(); }

  std::vector<Vertex> release() && { return std::move(parent_); }

private:
  std::vector<Vertex> parent_;
};

}  // namespace forcenet::topology::detail
