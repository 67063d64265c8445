// The network's rule on repeated contacts (ContactNetwork::first_repeated_contact
// and first_repeated_wall_contact) against a map of the pairs seen so far, on
// contact lists in every order its paths tell apart: grouped and rising,
// grouped only, and shuffled.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <optional>
#include <random>
#include <utility>
#include <vector>

#include "forcenet/topology/contact_network.hpp"

namespace forcenet::topology {
namespace {

using Repeat = std::optional<std::pair<std::size_t, std::size_t>>;

template <class Key>
Repeat brute_force(const std::vector<Key>& keys) {
  std::map<Key, std::size_t> first;
  for (std::size_t c = 0; c < keys.size(); ++c) {
    const auto [it, fresh] = first.emplace(keys[c], c);
    if (!fresh) return std::make_pair(c, it->second);
  }
  return std::nullopt;
}

TEST(RepeatedContacts, AgreeWithAMapInEveryOrder) {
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
    const auto unordered = [](const auto& p) { return std::minmax(p.first, p.second); };
    if (order == 0) {
      std::sort(pairs.begin(), pairs.end(), [&](const auto& x, const auto& y) { return unordered(x) < unordered(y); });
      if (trial % 2)
        pairs.erase(std::unique(pairs.begin(), pairs.end(),
                                [&](const auto& x, const auto& y) { return unordered(x) == unordered(y); }),
                    pairs.end());
    } else if (order == 1) {
      std::stable_sort(pairs.begin(), pairs.end(), [&](const auto& x, const auto& y) { return lower(x) < lower(y); });
    }
    ContactNetwork net(2);
    for (ParticleIndex p = 0; p < particles; ++p) net.add_particle(p + 1);
    std::vector<std::pair<ParticleIndex, ParticleIndex>> keys;
    for (const auto& p : pairs) {
      net.add_contact(p.first, p.second, 1.0);
      keys.push_back(unordered(p));
    }
    const auto want = brute_force(keys);
    repeats += want.has_value();
    EXPECT_EQ(net.first_repeated_contact(), want) << "trial " << trial;
  }
  EXPECT_GT(repeats, 500);  // the lists are not all free of repeats
  EXPECT_LT(repeats, 2900);
}

TEST(RepeatedContacts, WallContactsAgreeWithAMap) {
  std::mt19937 rng(29);
  int repeats = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const ParticleIndex particles = 1 + rng() % 12;
    ContactNetwork net(2);
    for (ParticleIndex p = 0; p < particles; ++p) net.add_particle(p + 1);
    std::vector<std::pair<ParticleIndex, int>> keys;
    const auto count = rng() % 12;
    for (std::size_t c = 0; c < count; ++c) {
      const ParticleIndex p = rng() % particles;
      const auto wall = static_cast<Wall>(rng() % 4);  // x-, x+, y-, y+: the 2D walls
      net.add_wall_contact(p, wall, 1.0);
      keys.emplace_back(p, static_cast<int>(wall));
    }
    const auto want = brute_force(keys);
    repeats += want.has_value();
    EXPECT_EQ(net.first_repeated_wall_contact(), want) << "trial " << trial;
  }
  EXPECT_GT(repeats, 300);
  EXPECT_LT(repeats, 1900);
}

}  // namespace
}  // namespace forcenet::topology
