// The first contact a file lists twice, found in linear time. The readers
// used to keep a hash set of pairs (or sort them), which cost as much as the
// parsing itself; a counting sort on the lower particle index, then one pass
// per particle with a "first seen" mark, finds the same answer in O(N + E)
// with three arrays of 32-bit integers (fresh pages are dear: see
// docs/performance.md, "Readers and writers").
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "forcenet/topology/types.hpp"

namespace forcenet::io::detail {

// Contacts c = 0.. are the pairs {i[c], j[c]} (either order, indices below
// `particles`), in file order. Returns {repeat, first}: the contact that
// repeats an earlier pair and comes first in the file, and that pair's first
// listing; nullopt when every pair is listed once.
inline std::optional<std::pair<std::size_t, std::size_t>> first_repeated_pair(std::span<const ParticleIndex> i,
                                                                              std::span<const ParticleIndex> j,
                                                                              std::size_t particles) {
  const std::size_t n = i.size();
  if (n < 2) return std::nullopt;
  constexpr auto kNone = std::numeric_limits<std::uint32_t>::max();
  const auto lo = [&](std::size_t c) { return std::min(i[c], j[c]); };
  const auto hi = [&](std::size_t c) { return std::max(i[c], j[c]); };
  // Most writers list the contacts particle by particle (lower index first):
  // then the pairs are already grouped, and when they also rise within each
  // group no pair can repeat. One sequential pass finds out, and spares the
  // sort's two arrays (or all three) with their fresh pages.
  bool grouped = true, rising = true;
  for (std::size_t c = 1; c < n && grouped; ++c) {
    const auto a = lo(c - 1), b = lo(c);
    grouped = a <= b;
    rising = rising && (a < b || (a == b && hi(c - 1) < hi(c)));
  }
  if (grouped && rising) return std::nullopt;
  if (grouped) {
    // The general pass below with the identity for `order`: the first repeat
    // in the file is the first one met.
    std::vector<std::uint32_t> mark(particles, kNone);
    for (std::size_t c = 0; c < n; ++c) {
      const std::uint32_t m = mark[hi(c)];
      if (m != kNone && lo(m) == lo(c)) return std::make_pair(c, std::size_t{m});
      mark[hi(c)] = static_cast<std::uint32_t>(c);
    }
    return std::nullopt;
  }
  // Contacts grouped by their lower index, in file order within a group;
  // after the placement, end[p] is where group p ends (and group p - 1's end
  // is where it begins).
  std::vector<std::uint32_t> end(particles, 0);
  for (std::size_t c = 0; c < n; ++c) ++end[lo(c)];
  std::uint32_t sum = 0;
  for (auto& e : end) sum += std::exchange(e, sum);
  std::vector<std::uint32_t> order(n);
  for (std::size_t c = 0; c < n; ++c) order[end[lo(c)]++] = static_cast<std::uint32_t>(c);
  // mark[h]: the first contact of the current group whose higher index is h
  // (stale when that contact belongs to another group).
  std::vector<std::uint32_t> mark(particles, kNone);
  std::size_t best = n, best_first = 0;
  std::uint32_t begin = 0;
  for (std::size_t p = 0; p < particles; ++p) {
    for (std::uint32_t k = begin; k < end[p]; ++k) {
      const std::uint32_t c = order[k];
      const std::uint32_t m = mark[hi(c)];
      if (m != kNone && lo(m) == p) {
        if (c < best) best = c, best_first = m;
      } else {
        mark[hi(c)] = c;
      }
    }
    begin = end[p];
  }
  if (best == n) return std::nullopt;
  return std::make_pair(best, best_first);
}

// The line of each record, from the few places where records are not on
// consecutive lines (comments, blank lines, other records in between): a
// plain list of lines would take a fresh array as long as the contacts.
class RecordLines {
public:
  void add(std::size_t record, std::size_t line) {
    if (anchors_.empty() || anchors_.back().second + (record - anchors_.back().first) != line)
      anchors_.emplace_back(record, line);
  }
  std::size_t line(std::size_t record) const {
    auto it = std::upper_bound(anchors_.begin(), anchors_.end(), record,
                               [](std::size_t r, const std::pair<std::size_t, std::size_t>& a) { return r < a.first; });
    --it;  // the anchor at or before `record` (records start at anchor 0)
    return it->second + (record - it->first);
  }

private:
  std::vector<std::pair<std::size_t, std::size_t>> anchors_;  // (record, line)
};

}  // namespace forcenet::io::detail
