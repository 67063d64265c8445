// Betti numbers, total persistence and the paper's bins on hand-made diagrams.
#include <gtest/gtest.h>

#include <cmath>

#include "forcenet/error.hpp"
#include "forcenet/topology/measures.hpp"

namespace forcenet::topology {
namespace {

Diagram example() {
  Diagram d;
  d.dim = 0;
  d.pairs = {{3.0, 1.0}, {0.55, 0.5}, {1.2, 0.2}, {0.9, 0.7}};
  d.essential = {4.0};
  return d;
}

TEST(Measures, BettiCountsPointsAliveAtEachThreshold) {
  const auto d = example();
  const std::vector<Force> t = {0.0, 0.2, 0.5, 0.52, 0.7, 1.0, 2.0, 3.0, 3.9, 4.0, 10.0};
  // alive: d <= t < b; essential counts as d = 0.
  const std::vector<std::size_t> expected = {1, 2, 3, 3, 3, 3, 2, 1, 1, 0, 0};
  EXPECT_EQ(betti_numbers(d, t), expected);
}

TEST(Measures, BettiRejectsNegativeAndNaNThresholds) {
  const auto d = example();
  EXPECT_THROW(betti_number(d, -0.1), InputError);
  EXPECT_THROW(betti_number(d, std::nan("")), InputError);
}

TEST(Measures, TotalPersistenceCountsEssentialClassesFromZero) {
  EXPECT_DOUBLE_EQ(total_persistence(example()), 2.0 + 0.05 + 1.0 + 0.2 + 4.0);
  EXPECT_DOUBLE_EQ(total_persistence(Diagram{}), 0.0);
}

TEST(Measures, BinsFollowThePaper) {
  Diagram d;
  d.pairs = {{0.55, 0.5},   // lifespan 0.05: rough
             {0.3, 0.2},    // lifespan 0.1: rough (<= 0.1)
             {0.9, 0.7},    // weak
             {1.0, 0.5},    // medium (b = 1 is medium)
             {2.49, 1.0},   // medium
             {2.5, 1.0},    // strong (b = 2.5 is strong)
             {7.0, 6.95}};  // rough, however strong
  d.essential = {3.0, 0.05};  // strong; rough (lifespan 0.05 from t = 0)
  const auto bins = persistence_bins(d);
  EXPECT_EQ(bins.rough, 4u);
  EXPECT_EQ(bins.weak, 1u);
  EXPECT_EQ(bins.medium, 2u);
  EXPECT_EQ(bins.strong, 2u);
  EXPECT_EQ(bins.total(), d.size());
}

TEST(Measures, ThresholdGridIsInclusiveAndPrintsCleanly) {
  const auto grid = threshold_grid(0.0, 3.0, 0.05);
  ASSERT_EQ(grid.size(), 61u);
  EXPECT_EQ(grid[3], 0.15);
  EXPECT_EQ(grid.back(), 3.0);
  EXPECT_EQ(threshold_grid(1.0, 1.0, 0.1), std::vector<Force>({1.0}));
  EXPECT_THROW(threshold_grid(0, 1, 0), InputError);
  EXPECT_THROW(threshold_grid(1, 0, 0.1), InputError);
  EXPECT_THROW(threshold_grid(0, 1e9, 1e-3), InputError);
}

TEST(Diagram, CanonicalOrderIsByDecreasingBirthThenDeath) {
  Diagram d;
  d.pairs = {{1, 0.5}, {2, 0.1}, {2, 0.3}};
  d.essential = {0.5, 3};
  d.canonicalize();
  EXPECT_EQ(d.pairs, std::vector<PersistencePair>({{2, 0.3}, {2, 0.1}, {1, 0.5}}));
  EXPECT_EQ(d.essential, std::vector<Force>({3, 0.5}));
}

}  // namespace
}  // namespace forcenet::topology
