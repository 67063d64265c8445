// Persistent cohomology over Z/2 of one dimension of the implicit flag
// complex: the columns are K-simplices (coboundaries into (K+1)-simplices),
// reduced in reverse filtration order, with Ripser's three savings:
//   clearing  - K-simplices that were pivots of dimension K - 1 reduce to
//               zero and are never offered as columns (the caller filters);
//   apparent  - if a column's earliest cofacet has the column as its latest
//               facet, the two are a (zero-length) pair with no reduction and
//               no cochain stored; a pivot met later is recognised the same
//               way (in dimension 1 from a 4-byte-per-edge table);
//   emergent  - a column whose earliest cofacet is no one's pivot yet is paired
//               at once, without building its coboundary heap.
// Only pairs that needed more than that are stored, as the pivot and the
// cochain (sum of K-simplices) whose coboundary it is.
#pragma once

#include <algorithm>
#include <cstdint>
#include <functional>
#include <vector>

#include "forcenet/error.hpp"
#include "forcenet/topology/diagram.hpp"
#include "flag_complex.hpp"
#include "../workspace.hpp"
#include "pivot_map.hpp"

namespace forcenet::topology::native {

template <int K>
class CoboundaryReduction {
public:
  using Column = SimplexKey<K>;
  using Cofacet = SimplexKey<K + 1>;

  explicit CoboundaryReduction(const FlagComplex& complex) : complex_(complex) {
    if constexpr (K == 1) apparent_apex_.assign(complex.edge_count(), kNoApex);
  }

  // Dimension 1 only: also append every triangle, in decreasing key order, to
  // `triangles` (the columns of dimension 2 before clearing). Each triangle's
  // latest edge closed a cycle, so it is one of this dimension's columns and
  // its triangles are seen there without a separate pass over the edges.
  void collect_triangles(std::vector<Cofacet>* triangles) noexcept { triangles_ = triangles; }

  // Reduces one column; columns must come in strictly decreasing key order.
  // Appends a finite point or an essential birth to `diagram`.
  void reduce(const Column& column, Diagram& diagram) {
    cofacets_.clear();
    complex_.for_each_cofacet<K>(column, [&](const Cofacet& c) { cofacets_.push_back(c); });
    if constexpr (K == 1) {
      if (triangles_) {
        const std::size_t begin = triangles_->size();
        for (const auto& c : cofacets_)
          if (c[0] == column[0]) triangles_->push_back(c);
        std::sort(triangles_->begin() + static_cast<std::ptrdiff_t>(begin), triangles_->end(), std::greater<>());
      }
    }
    if (cofacets_.empty()) {
      diagram.essential.push_back(complex_.value<K>(column));
      return;
    }
    const Cofacet first = *std::min_element(cofacets_.begin(), cofacets_.end());
    if (FlagComplex::latest_facet<K>(first) == column) {  // apparent: zero length, nothing stored
      if constexpr (K == 1) apparent_apex_[column[0]] = first[1];
      return;
    }
    if (owner(first, column) == kNobody) {                      // emergent
      record(first, column, &column, &column + 1, diagram);
      return;
    }

    // The general case: add earlier reduced columns until the pivot is new.
    heap_ = cofacets_;
    std::make_heap(heap_.begin(), heap_.end(), std::greater<>());
    cochain_.clear();
    cochain_.push_back(column);
    for (;;) {
      Cofacet pivot{};
      if (!pop_pivot(pivot)) {
        diagram.essential.push_back(complex_.value<K>(column));
        return;
      }
      const std::uint32_t j = owner(pivot, column);
      if (j == kNobody) {
        std::sort(cochain_.begin(), cochain_.end());
        // Z/2: a simplex added an even number of times cancels.
        std::size_t n = 0;
        for (std::size_t i = 0; i < cochain_.size();) {
          std::size_t k = i;
          while (k < cochain_.size() && cochain_[k] == cochain_[i]) ++k;
          if ((k - i) % 2 == 1) cochain_[n++] = cochain_[i];
          i = k;
        }
        cochain_.resize(n);
        record(pivot, column, cochain_.data(), cochain_.data() + n, diagram);
        return;
      }
      // Put the pivot back: the added column contains it and cancels it.
      heap_.push_back(pivot);
      std::push_heap(heap_.begin(), heap_.end(), std::greater<>());
      if (j == kApparent) {
        add(FlagComplex::latest_facet<K>(pivot));
      } else {
        for (std::size_t i = offsets_[j]; i < offsets_[j + 1]; ++i) add(cochains_[i]);
      }
    }
  }

  // Whether a (K+1)-simplex is the pivot of some column: such simplices
  // reduce to zero in dimension K + 1 (clearing). Valid once every column of
  // this dimension was reduced.
  bool is_pivot(const Cofacet& c) const {
    if (pivots_.find(c)) return true;
    if constexpr (K == 1) return apparent_apex_[c[0]] == c[1];
    Cofacet earliest{};
    return complex_.earliest_cofacet<K>(FlagComplex::latest_facet<K>(c), earliest) && earliest == c;
  }

  std::size_t stored_pairs() const noexcept { return pivots_.size(); }
  std::size_t memory_bytes() const noexcept {
    return pivots_.memory_bytes() + apparent_apex_.capacity() * sizeof(Vertex) +
           cochains_.capacity() * sizeof(Column) +
           offsets_.capacity() * sizeof(std::size_t) + heap_.capacity() * sizeof(Cofacet);
  }

private:
  static constexpr std::uint32_t kNobody = 0xffffffffu;
  static constexpr std::uint32_t kApparent = 0xfffffffeu;

  // Who has `c` as pivot: a stored column, an apparent pair, or nobody yet.
  // `column` is the one being reduced: an apparent pair with it is its own.
  std::uint32_t owner(const Cofacet& c, const Column& column) const {
    if constexpr (K == 1) {
      // The table first: a simplex is the pivot of one column at most, and
      // apparent pivots are the common case.
      if (c[0] != column[0] && apparent_apex_[c[0]] == c[1]) return kApparent;
      const auto* j = pivots_.find(c);
      return j ? *j : kNobody;
    }
    if (const auto* j = pivots_.find(c)) return *j;
    const Column facet = FlagComplex::latest_facet<K>(c);
    if (facet == column) return kNobody;
    // An apparent pair's facet was reduced before (it is later than column),
    // and it cannot be a cleared simplex: apparent pairs are persistence pairs.
    Cofacet earliest{};
    if (complex_.earliest_cofacet<K>(facet, earliest) && earliest == c) return kApparent;
    return kNobody;
  }

  void add(const Column& s) {
    cochain_.push_back(s);
    complex_.for_each_cofacet<K>(s, [&](const Cofacet& c) {
      heap_.push_back(c);
      std::push_heap(heap_.begin(), heap_.end(), std::greater<>());
    });
  }

  // Pops cancelling pairs; leaves the pivot popped and returns it.
  bool pop_pivot(Cofacet& pivot) {
    while (!heap_.empty()) {
      pivot = heap_.front();
      std::pop_heap(heap_.begin(), heap_.end(), std::greater<>());
      heap_.pop_back();
      if (!heap_.empty() && heap_.front() == pivot) {
        std::pop_heap(heap_.begin(), heap_.end(), std::greater<>());
        heap_.pop_back();
        continue;
      }
      return true;
    }
    return false;
  }

  void record(const Cofacet& pivot, const Column& column, const Column* begin, const Column* end,
              Diagram& diagram) {
    if (offsets_.size() >= kApparent) throw Error("native backend: too many stored persistence pairs");
    if (offsets_.empty()) offsets_.push_back(0);
    pivots_.insert(pivot, static_cast<std::uint32_t>(offsets_.size() - 1));
    cochains_.insert(cochains_.end(), begin, end);
    offsets_.push_back(cochains_.size());
    const Force birth = complex_.value<K>(column);
    const Force death = complex_.value<K + 1>(pivot);
    if (birth > death) diagram.pairs.push_back({birth, death});
  }

  static constexpr Vertex kNoApex = 0xffffffffu;

  const FlagComplex& complex_;
  PivotMap<K + 1> pivots_;
  // Dimension 1: for each edge in an apparent pair, the triangle's apex. The
  // pair could be recomputed from the adjacency, but looking it up here costs
  // one cache miss instead of a chain of five, and 4 bytes an edge.
  // Every array is kept by the thread for the next call (workspace.hpp).
  detail::Pooled<Vertex> apparent_apex_pool_;
  detail::Pooled<Column> cochains_pool_, cochain_pool_;
  detail::Pooled<std::size_t> offsets_pool_;
  detail::Pooled<Cofacet> cofacets_pool_, heap_pool_;
  std::vector<Vertex>& apparent_apex_ = *apparent_apex_pool_;
  std::vector<Cofacet>* triangles_ = nullptr;
  std::vector<Column>& cochains_ = *cochains_pool_;      // stored cochains, back to back
  std::vector<std::size_t>& offsets_ = *offsets_pool_;  // cochain j is cochains_[offsets_[j] .. offsets_[j+1])
  std::vector<Cofacet>& cofacets_ = *cofacets_pool_;
  std::vector<Cofacet>& heap_ = *heap_pool_;
  std::vector<Column>& cochain_ = *cochain_pool_;
};

}  // namespace forcenet::topology::native
