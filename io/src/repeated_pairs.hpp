// The first contact a file lists twice, found in linear time. The readers
// used to keep a hash set of pairs (or sort them), which cost as much as the
// parsing itself; a counting sort on the lower particle index, then one pass
// per particle with a "last seen" mark, finds the same answer in O(N + E).
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "forcenet/topology/types.hpp"

namespace forcenet::io::detail {

struct PairSeen {
  ParticleIndex i, j;  // as the file gave them (either order)
  std::size_t line;
};

// Among `pairs` (in file order, indices below `particles`), the entry that
// repeats an earlier pair and comes first in the file, with the entry it
// repeats (that pair's first listing): {repeat, first}; nullopt when every
// pair is listed once. Entry order equals line order.
inline std::optional<std::pair<std::size_t, std::size_t>> first_repeated_pair(const std::vector<PairSeen>& pairs,
                                                                              std::size_t particles) {
  if (pairs.size() < 2) return std::nullopt;
  constexpr auto kNone = std::numeric_limits<std::uint32_t>::max();
  const auto lo = [&](std::size_t e) { return std::min(pairs[e].i, pairs[e].j); };
  const auto hi = [&](std::size_t e) { return std::max(pairs[e].i, pairs[e].j); };
  // Entries grouped by their lower index, in file order within a group.
  std::vector<std::uint32_t> start(particles + 1, 0);
  for (std::size_t e = 0; e < pairs.size(); ++e) ++start[lo(e) + 1];
  for (std::size_t p = 0; p < particles; ++p) start[p + 1] += start[p];
  std::vector<std::uint32_t> order(pairs.size()), fill(start.begin(), start.end() - 1);
  for (std::size_t e = 0; e < pairs.size(); ++e) order[fill[lo(e)]++] = static_cast<std::uint32_t>(e);
  // mark[h]: the first entry of the current group whose higher index is h
  // (stale when that entry belongs to another group).
  std::vector<std::uint32_t> mark(particles, kNone);
  std::size_t best = pairs.size(), best_first = 0;
  for (std::size_t p = 0; p < particles; ++p) {
    for (std::uint32_t k = start[p]; k < start[p + 1]; ++k) {
      const std::uint32_t e = order[k];
      const std::uint32_t m = mark[hi(e)];
      if (m != kNone && lo(m) == p) {
        if (e < best) best = e, best_first = m;
      } else {
        mark[hi(e)] = e;
      }
    }
  }
  if (best == pairs.size()) return std::nullopt;
  return std::make_pair(best, best_first);
}

}  // namespace forcenet::io::detail
