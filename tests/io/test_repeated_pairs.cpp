// detail::first_repeated_pair (io/src/repeated_pairs.hpp) against a map of
// the pairs seen so far, on contact lists in every order its fast paths
// tell apart: grouped and rising, grouped only, and shuffled.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <optional>
#include <random>
#include <utility>
#include <vector>

#include "repeated_pairs.hpp"

namespace forcenet::io::detail {
namespace {

std::optional<std::pair<std::size_t, std::size_t>> brute_force(const std::vector<ParticleIndex>& i,
                                                                const std::vector<ParticleIndex>& j) {
  std::map<std::pair<ParticleIndex, ParticleIndex>, std::size_t> first;
  for (std::size_t c = 0; c < i.size(); ++c) {
    const auto [it, fresh] = first.emplace(std::minmax(i[c], j[c]), c);
    if (!fresh) return std::make_pair(c, it->second);
  }
  return std::nullopt;
}

TEST(RepeatedPairs, AgreesWithAMapInEveryOrder) {
  std::mt19937 rng(15);
  int repeats = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const ParticleIndex particles = 2 + rng() % 30;
    std::vector<std::pair<ParticleIndex, ParticleIndex>> pairs;
    const auto count = rng() % 60;
    for (std::size_t c = 0; c < count; ++c) {
      const ParticleIndex a = rng() % particles;
      ParticleIndex b = rng() % particles;
      if (b == a) b = (a + 1) % particles;
      pairs.emplace_back(a, b);
    }
    const int order = trial % 3;  // 0: sorted (rising), 1: grouped by the lower index, 2: as drawn
    const auto lower = [](const auto& p) { return std::min(p.first, p.second); };
    if (order == 0) {
      std::sort(pairs.begin(), pairs.end(), [](const auto& x, const auto& y) { return std::minmax(x.first, x.second) < std::minmax(y.first, y.second); });
      if (trial % 2) pairs.erase(std::unique(pairs.begin(), pairs.end(), [](const auto& x, const auto& y) { return std::minmax(x.first, x.second) == std::minmax(y.first, y.second); }), pairs.end());
    } else if (order == 1) {
      std::stable_sort(pairs.begin(), pairs.end(), [&](const auto& x, const auto& y) { return lower(x) < lower(y); });
    }
    std::vector<ParticleIndex> i, j;
    for (const auto& p : pairs) i.push_back(p.first), j.push_back(p.second);
    const auto want = brute_force(i, j);
    repeats += want.has_value();
    EXPECT_EQ(first_repeated_pair(i, j, particles), want) << "trial " << trial;
  }
  EXPECT_GT(repeats, 500);  // the lists are not all free of repeats
  EXPECT_LT(repeats, 2900);
}

}  // namespace
}  // namespace forcenet::io::detail
