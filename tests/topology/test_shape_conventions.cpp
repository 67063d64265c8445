// S_p under the readings of the rattler rule (shape_conventions): hand-built
// networks whose clusters under each reading are worked out by hand, and
// random networks on which the single-pass reading must equal the cluster
// sweep's S_p bar to the bit.
#include <gtest/gtest.h>

#include <vector>

#include "forcenet/error.hpp"
#include "forcenet/topology/network_stats.hpp"
#include "network_builders.hpp"
#include "random_networks.hpp"

namespace forcenet::testing {
namespace {

using namespace forcenet::topology;

// Raw forces (no normalisation) with the paper's rattler rule.
StatsOptions rattlers_removed(WallRule walls = WallRule::Threshold) {
  StatsOptions o;
  o.filtration = raw_options();
  o.filtration.rattlers = RattlerPolicy::Remove;
  o.walls = walls;
  return o;
}

ShapeConventions at(const ContactNetwork& net, Force t, const StatsOptions& o = rattlers_removed()) {
  const auto g = build_stats_graph(net, o);
  const Force ts[] = {t};
  return shape_conventions(net, g, ts).front();
}

// Three arms of two particles around particle 0.
ContactNetwork tripod() {
  return network_of({{0, 1, 1.0}, {1, 2, 1.0}, {0, 3, 1.0}, {3, 4, 1.0}, {0, 5, 1.0}, {5, 6, 1.0}});
}

TEST(ShapeConventions, TreePeelsAwayOnlyWhenIterated) {
  // Once: the three tips go, a star of 4 particles and 3 contacts is left.
  // Iterated: the star's arms go next, then its centre: nothing is left.
  const auto s = at(tripod(), 0.0);
  EXPECT_DOUBLE_EQ(s.single, 3.0 / 4);
  EXPECT_EQ(s.iterated, 0.0);
  EXPECT_DOUBLE_EQ(s.per_threshold, 3.0 / 4);
  EXPECT_DOUBLE_EQ(s.without_pairs, 3.0 / 4);
}

// A ring of six with one weak contact (0.1); the others carry 1.18.
ContactNetwork ring_with_weak_link() {
  return network_of({{1, 2, 1.18}, {2, 3, 1.18}, {3, 4, 1.18}, {4, 5, 1.18}, {5, 6, 1.18}, {6, 1, 0.1}});
}

TEST(ShapeConventions, RattlersAtTheThresholdCutTheEndsOfAnOpenedRing) {
  // Above 0.5 the ring is a path of six. Every particle has two contacts in
  // the whole network, so single and iterated keep all: 5 / 6. Decided at
  // 0.5, the path's two ends have one contact above it and go: 3 / 4.
  const auto s = at(ring_with_weak_link(), 0.5);
  EXPECT_DOUBLE_EQ(s.single, 5.0 / 6);
  EXPECT_DOUBLE_EQ(s.iterated, 5.0 / 6);
  EXPECT_DOUBLE_EQ(s.per_threshold, 3.0 / 4);
  EXPECT_DOUBLE_EQ(s.without_pairs, 5.0 / 6);
  // At 0 the ring is closed under every reading.
  const auto closed = at(ring_with_weak_link(), 0.0);
  EXPECT_DOUBLE_EQ(closed.single, 1.0);
  EXPECT_DOUBLE_EQ(closed.iterated, 1.0);
  EXPECT_DOUBLE_EQ(closed.per_threshold, 1.0);
  EXPECT_DOUBLE_EQ(closed.without_pairs, 1.0);
}

// A pair held between walls x- and x+ (force 5 between them, 1 on each wall)
// and, apart, a triangle of force 1.
ContactNetwork pair_and_triangle() {
  auto net = network_of({{10, 11, 5.0}, {1, 2, 1.0}, {2, 3, 1.0}, {3, 1, 1.0}});
  net.add_wall_contact(*net.find(10), Wall::XMinus, 1.0);
  net.add_wall_contact(*net.find(11), Wall::XPlus, 1.0);
  return net;
}

TEST(ShapeConventions, PairsLeftOutAndWallsAtTheThreshold) {
  const auto s = at(pair_and_triangle(), 0.0);
  EXPECT_DOUBLE_EQ(s.single, 4.0 / 5);  // (1 + 3) / (2 + 3)
  EXPECT_DOUBLE_EQ(s.iterated, 4.0 / 5);
  EXPECT_DOUBLE_EQ(s.per_threshold, 4.0 / 5);
  EXPECT_DOUBLE_EQ(s.without_pairs, 1.0);  // the triangle alone
  // Above 2 only the pair's contact is left: a cluster of two, unless its
  // particles are decided there (one contact above 2 each; their wall
  // contacts of 1 count only under WallRule::Any).
  const auto high = at(pair_and_triangle(), 2.0);
  EXPECT_DOUBLE_EQ(high.single, 0.5);
  EXPECT_DOUBLE_EQ(high.iterated, 0.5);
  EXPECT_EQ(high.per_threshold, 0.0);
  EXPECT_EQ(high.without_pairs, 0.0);
  const auto any_wall = at(pair_and_triangle(), 2.0, rattlers_removed(WallRule::Any));
  EXPECT_DOUBLE_EQ(any_wall.per_threshold, 0.5);
}

TEST(ShapeConventions, OneEntryPerThresholdInTheOrderGiven) {
  const auto net = ring_with_weak_link();
  const auto g = build_stats_graph(net, rattlers_removed());
  const Force ts[] = {0.5, 0.0, 2.0};
  const auto s = shape_conventions(net, g, ts);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0].threshold, 0.5);
  EXPECT_DOUBLE_EQ(s[0].per_threshold, 3.0 / 4);
  EXPECT_DOUBLE_EQ(s[1].single, 1.0);
  EXPECT_EQ(s[2].single, 0.0);  // nothing above 2
}

TEST(ShapeConventions, RejectsBadThresholdsAndAForeignGraph) {
  const auto net = tripod();
  const auto g = build_stats_graph(net, rattlers_removed());
  const Force negative[] = {-1.0};
  EXPECT_THROW(shape_conventions(net, g, negative), InputError);
  const Force ok[] = {0.0};
  EXPECT_THROW(shape_conventions(ring_with_weak_link(), g, ok), InputError);
}

// The single-pass reading is the cluster sweep's S_p bar, to the bit, and the
// others agree with it where they must: without rattler removal and without
// any two-particle cluster nothing differs.
TEST(ShapeConventions, SingleReadingIsTheSweepsShapeOnRandomNetworks) {
  const std::vector<Force> grid = {0.0, 0.25, 0.5, 1.0, 1.5, 2.0, 3.0};
  int differing_iterated = 0, differing_threshold = 0, differing_pairs = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    RandomNetworkSpec spec;
    spec.dim = seed % 2 ? 2 : 3;
    spec.particles = 40 + 5 * (seed % 7);
    spec.mean_degree = 2.0 + 0.1 * static_cast<double>(seed % 20);
    spec.forces = seed % 5 == 0 ? ForceLaw::Ties : ForceLaw::Exponential;
    spec.zero_force_fraction = seed % 3 == 0 ? 0.1 : 0.0;
    const auto net = random_contact_network(spec, seed);
    StatsOptions o;  // the paper's defaults: forces / mean, rattlers removed once
    const auto g = build_stats_graph(net, o);
    const auto sweep = cluster_summaries(g, grid);
    const auto s = shape_conventions(net, g, grid);
    for (std::size_t k = 0; k < grid.size(); ++k) {
      EXPECT_EQ(s[k].single, sweep[k].shape) << "seed " << seed << " F_th " << grid[k];
      differing_iterated += s[k].iterated != s[k].single;
      differing_threshold += s[k].per_threshold != s[k].single;
      differing_pairs += s[k].without_pairs != s[k].single;
      for (double v : {s[k].single, s[k].iterated, s[k].per_threshold, s[k].without_pairs}) {
        EXPECT_GE(v, 0.0);
        EXPECT_TRUE(v == 0 || v >= 0.5) << "a cluster has at least one contact per two particles";
      }
    }
    // Without rattler removal, single is the plain clusters' S_p bar.
    StatsOptions keep;
    keep.filtration.rattlers = RattlerPolicy::Keep;
    const auto gk = build_stats_graph(net, keep);
    const auto sk = shape_conventions(net, gk, grid);
    const auto sweep_k = cluster_summaries(gk, grid);
    for (std::size_t k = 0; k < grid.size(); ++k) EXPECT_EQ(sk[k].single, sweep_k[k].shape);
  }
  // The readings are not all the same on sparse random graphs.
  EXPECT_GT(differing_iterated, 0);
  EXPECT_GT(differing_threshold, 0);
  EXPECT_GT(differing_pairs, 0);
}

}  // namespace
}  // namespace forcenet::testing
