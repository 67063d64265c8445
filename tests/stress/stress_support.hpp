// Networks with closed-form diagrams for the numerical stress tests, and an
// exact (bit-for-bit, as multisets) comparison of diagrams.
#pragma once

#include <gtest/gtest.h>

#include <cstddef>
#include <sstream>
#include <string>
#include <vector>

#include "forcenet/topology/contact_network.hpp"
#include "forcenet/topology/diagram.hpp"
#include "forcenet/topology/filtration.hpp"
#include "forcenet/topology/persistence.hpp"

namespace forcenet::testing {

namespace ft = topology;

// Exact multiset equality: canonical order, then ==, no tolerance.
inline ::testing::AssertionResult exactly_equal(std::vector<ft::Diagram> a, std::vector<ft::Diagram> b) {
  if (a.size() != b.size()) return ::testing::AssertionFailure() << "diagram count " << a.size() << " vs " << b.size();
  for (std::size_t k = 0; k < a.size(); ++k) {
    a[k].canonicalize();
    b[k].canonicalize();
    std::ostringstream why;
    why.precision(17);
    if (a[k].pairs.size() != b[k].pairs.size() || a[k].essential.size() != b[k].essential.size()) {
      why << "H" << k << ": " << a[k].pairs.size() << " pairs + " << a[k].essential.size() << " essential vs "
          << b[k].pairs.size() << " + " << b[k].essential.size();
      return ::testing::AssertionFailure() << why.str();
    }
    for (std::size_t i = 0; i < a[k].pairs.size(); ++i)
      if (!(a[k].pairs[i] == b[k].pairs[i])) {
        why << "H" << k << " pair " << i << ": (" << a[k].pairs[i].birth << ", " << a[k].pairs[i].death << ") vs ("
            << b[k].pairs[i].birth << ", " << b[k].pairs[i].death << ")";
        return ::testing::AssertionFailure() << why.str();
      }
    for (std::size_t i = 0; i < a[k].essential.size(); ++i)
      if (a[k].essential[i] != b[k].essential[i]) {
        why << "H" << k << " essential " << i << ": " << a[k].essential[i] << " vs " << b[k].essential[i];
        return ::testing::AssertionFailure() << why.str();
      }
  }
  return ::testing::AssertionSuccess();
}

inline std::vector<ft::Diagram> diagrams_of(const ft::FilteredGraph& g, std::string_view backend) {
  return ft::make_backend(backend)->compute(g);
}

// A "sawtooth" cycle (or path) of 2m edges: edge 2k (vertices 2k, 2k+1) has
// force high[k], edge 2k+1 (vertices 2k+1, 2k+2 mod 2m) has force low[k].
// With high increasing, low decreasing and every high above every low, the
// diagrams are known in closed form (elder rule, merges in the order of low):
//   H0: pairs (high[k], low[k]) for k = 0..m-2, essential high[m-1];
//   H1: the cycle's last edge low[m-1] closes the only loop (essential),
//       a path has none (and then low[m-1] is unused).
inline ft::ContactNetwork sawtooth(const std::vector<Force>& high, const std::vector<Force>& low, bool cycle) {
  const std::size_t m = high.size();
  ft::ContactNetwork net(2);
  for (std::size_t v = 0; v < 2 * m; ++v) net.add_particle(static_cast<ParticleId>(v));
  for (std::size_t k = 0; k < m; ++k) {
    net.add_contact(static_cast<ParticleIndex>(2 * k), static_cast<ParticleIndex>(2 * k + 1), high[k]);
    if (k + 1 < m || cycle)
      net.add_contact(static_cast<ParticleIndex>(2 * k + 1), static_cast<ParticleIndex>((2 * k + 2) % (2 * m)), low[k]);
  }
  return net;
}

inline std::vector<ft::Diagram> sawtooth_diagrams(const std::vector<Force>& high, const std::vector<Force>& low,
                                                  bool cycle) {
  std::vector<ft::Diagram> d(2);
  d[0].dim = 0;
  d[1].dim = 1;
  const std::size_t m = high.size();
  for (std::size_t k = 0; k + 1 < m; ++k) d[0].pairs.push_back({high[k], low[k]});
  d[0].essential.push_back(high[m - 1]);
  if (cycle) d[1].essential.push_back(low[m - 1]);
  return d;
}

}  // namespace forcenet::testing
