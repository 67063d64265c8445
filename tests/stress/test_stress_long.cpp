// The big stress cases (label `long`, not run by scripts/test.sh):
//   ctest --test-dir build/ci -L long     (about a minute in Release)
// A 10^6-edge cycle and 10^6 isolated pairs, both backends against the closed form.
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <vector>

#include "forcenet/topology/filtration.hpp"
#include "network_builders.hpp"
#include "stress_support.hpp"

namespace forcenet::testing {
namespace {

TEST(StressLong, MillionEdgeCycleMatchesTheClosedForm) {
  const std::size_t m = 500000;  // 2m = 10^6 edges
  std::vector<Force> high(m), low(m);
  for (std::size_t k = 0; k < m; ++k) {
    high[k] = 2.0 * static_cast<double>(m) + static_cast<double>(k);
    low[k] = static_cast<double>(m - k);
  }
  const auto g = ft::build_filtration(sawtooth(high, low, true), raw_options(1));
  const auto expected = sawtooth_diagrams(high, low, true);
  EXPECT_TRUE(exactly_equal(diagrams_of(g, "native"), expected));
  EXPECT_TRUE(exactly_equal(diagrams_of(g, "gudhi"), expected));
}

TEST(StressLong, MillionIsolatedPairs) {
  const std::size_t n = 1000000;
  ft::ContactNetwork net(2);
  std::vector<Force> want(n);
  for (std::size_t k = 0; k < n; ++k) {
    const auto a = net.add_particle(static_cast<ParticleId>(2 * k));
    const auto b = net.add_particle(static_cast<ParticleId>(2 * k + 1));
    want[k] = 1.0 + static_cast<double>((k * 7919) % 100003);
    net.add_contact(a, b, want[k]);
  }
  std::sort(want.begin(), want.end(), std::greater<>());
  const auto g = ft::build_filtration(net, raw_options(1));
  for (auto backend : {"native", "gudhi"}) {
    const auto ds = diagrams_of(g, backend);
    EXPECT_EQ(ds[0].essential, want) << backend;
    EXPECT_TRUE(ds[0].pairs.empty()) << backend;
    EXPECT_EQ(ds[1].size(), 0u) << backend;
  }
}

}  // namespace
}  // namespace forcenet::testing
