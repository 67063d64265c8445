// Touching pairs without a neighbour list (internal to dem/src), for the
// checks and energies that must not depend on the list's state.
#pragma once

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <vector>

#include "forcenet/dem/types.hpp"

namespace forcenet::dem::detail {

// Every pair of particles closer than r_i + r_j: a sweep along x over the
// particles sorted by x (ties by index). Calls f(i, j, distance^2) with i < j.
template <int D, class F>
void for_touching_pairs(const std::vector<Vec<D>>& x, const std::vector<Real>& r, F&& f) {
  const std::size_t n = r.size();
  if (n < 2) return;
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return x[a][0] < x[b][0]; });
  const Real r_max = *std::max_element(r.begin(), r.end());
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t i = order[k];
    const Real reach = r[i] + r_max;
    for (std::size_t l = k + 1; l < n; ++l) {
      const std::uint32_t j = order[l];
      if (x[j][0] - x[i][0] >= reach) break;
      const Real dij = r[i] + r[j];
      const Real d2 = (x[i] - x[j]).squaredNorm();
      if (d2 < dij * dij) f(std::min(i, j), std::max(i, j), d2);
    }
  }
}

}  // namespace forcenet::dem::detail
