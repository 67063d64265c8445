// Diagram distances: closed forms, the essential-class rules, the exact
// assignment solver against brute force over every matching of small
// diagrams, and both distances against dense textbook algorithms (every pair
// a candidate) on diagrams large enough for the neighbour searches and the
// certificate rounds to matter.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <functional>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

#include "forcenet/error.hpp"
#include "forcenet/topology/distance.hpp"

namespace forcenet::testing {
namespace {

using topology::Diagram;
using topology::EssentialPolicy;
using topology::PersistencePair;
using topology::bottleneck_distance;
using topology::wasserstein_distance;

constexpr double kInf = std::numeric_limits<double>::infinity();

Diagram diagram(std::vector<PersistencePair> pairs, std::vector<Force> essential = {}) {
  Diagram d;
  d.pairs = std::move(pairs);
  d.essential = std::move(essential);
  return d;
}

TEST(Distance, EmptyDiagramsAreAtZero) {
  EXPECT_EQ(bottleneck_distance({}, {}), 0.0);
  EXPECT_EQ(wasserstein_distance({}, {}, 1), 0.0);
  EXPECT_EQ(wasserstein_distance({}, {}, 2.5), 0.0);
}

TEST(Distance, OnePointAgainstEmptyIsHalfItsLifespan) {
  const auto a = diagram({{3.0, 1.0}});
  EXPECT_DOUBLE_EQ(bottleneck_distance(a, {}), 1.0);
  EXPECT_DOUBLE_EQ(bottleneck_distance({}, a), 1.0);
  for (double p : {1.0, 2.0, 3.7}) EXPECT_DOUBLE_EQ(wasserstein_distance(a, {}, p), 1.0) << p;
}

TEST(Distance, TwoNearbyPointsAreMatchedToEachOther) {
  const auto a = diagram({{3.0, 1.0}});
  const auto b = diagram({{3.5, 1.2}});
  EXPECT_DOUBLE_EQ(bottleneck_distance(a, b), 0.5);
  for (double p : {1.0, 2.0, 5.0}) EXPECT_DOUBLE_EQ(wasserstein_distance(a, b, p), 0.5) << p;
}

TEST(Distance, TwoFarPointsBothGoToTheDiagonal) {
  // d_inf between them is 8; each is 0.5 from the diagonal.
  const auto a = diagram({{10.0, 9.0}});
  const auto b = diagram({{2.0, 1.0}});
  EXPECT_DOUBLE_EQ(bottleneck_distance(a, b), 0.5);
  EXPECT_DOUBLE_EQ(wasserstein_distance(a, b, 1), 1.0);
  EXPECT_DOUBLE_EQ(wasserstein_distance(a, b, 2), std::sqrt(0.5));
  EXPECT_NEAR(wasserstein_distance(a, b, 3), std::cbrt(0.25), 1e-15);
}

TEST(Distance, TwoPointsEachSideCrossMatched) {
  // a1 = (5, 1) pairs with b2 = (5.2, 1.1); a2 = (2, 1.5) with b1 = (2.1, 1.4).
  const auto a = diagram({{5.0, 1.0}, {2.0, 1.5}});
  const auto b = diagram({{2.1, 1.4}, {5.2, 1.1}});
  EXPECT_NEAR(bottleneck_distance(a, b), 0.2, 1e-15);
  EXPECT_NEAR(wasserstein_distance(a, b, 1), 0.2 + 0.1, 1e-15);
  EXPECT_NEAR(wasserstein_distance(a, b, 2), std::sqrt(0.04 + 0.01), 1e-15);
}

TEST(Distance, PointsOnTheDiagonalCostNothing) {
  const auto a = diagram({{2.0, 2.0}, {7.0, 7.0}});
  EXPECT_EQ(bottleneck_distance(a, {}), 0.0);
  EXPECT_EQ(wasserstein_distance(a, {}, 1), 0.0);
  const auto b = diagram({{3.0, 1.0}});
  auto ab = a;
  ab.pairs.push_back({3.0, 1.0});
  EXPECT_EQ(wasserstein_distance(ab, b, 2), 0.0);
  EXPECT_EQ(bottleneck_distance(ab, b), 0.0);
}

TEST(Distance, EssentialClassesMatchedByBirth) {
  const auto a = diagram({}, {3.0, 1.0});
  const auto b = diagram({}, {1.5, 2.5});
  EXPECT_DOUBLE_EQ(bottleneck_distance(a, b), 0.5);
  EXPECT_DOUBLE_EQ(wasserstein_distance(a, b, 1), 1.0);
  EXPECT_DOUBLE_EQ(wasserstein_distance(a, b, 2), std::sqrt(0.5));
}

TEST(Distance, EssentialAndFiniteCostsAdd) {
  // Finite part: (4, 2) against nothing, 1 away from the diagonal; essential part: |5 - 4| = 1.
  const auto a = diagram({{4.0, 2.0}}, {5.0});
  const auto b = diagram({}, {4.0});
  EXPECT_DOUBLE_EQ(bottleneck_distance(a, b), 1.0);
  EXPECT_DOUBLE_EQ(wasserstein_distance(a, b, 1), 2.0);
  EXPECT_DOUBLE_EQ(wasserstein_distance(a, b, 2), std::sqrt(2.0));
}

TEST(Distance, DifferentEssentialCountsAreInfiniteUnlessCapped) {
  const auto a = diagram({{2.0, 1.0}}, {3.0});
  const auto b = diagram({{2.0, 1.0}});
  EXPECT_EQ(bottleneck_distance(a, b), kInf);
  EXPECT_EQ(wasserstein_distance(a, b, 2), kInf);
  // Capped: the essential class is the point (3, 0), 1.5 from the diagonal, or
  // 1 from (2, 1), whose partner then goes to the diagonal (0.5).
  EXPECT_DOUBLE_EQ(bottleneck_distance(a, b, EssentialPolicy::Cap), 1.0);
  EXPECT_DOUBLE_EQ(wasserstein_distance(a, b, 1, EssentialPolicy::Cap), 1.5);
  EXPECT_DOUBLE_EQ(wasserstein_distance(a, b, 2, EssentialPolicy::Cap), std::sqrt(1.25));
  // A capped essential class may also match a finite point: (3, 0) against (3, 0.4).
  const auto c = diagram({{2.0, 1.0}, {3.0, 0.4}});
  EXPECT_NEAR(bottleneck_distance(a, c, EssentialPolicy::Cap), 0.4, 1e-15);
  EXPECT_NEAR(wasserstein_distance(a, c, 2, EssentialPolicy::Cap), 0.4, 1e-15);
}

TEST(Distance, BottleneckIsExactWhereGudhi37Overshoots) {
  // GUDHI 3.7.1's Bottleneck.h returns 1.12623... for these diagrams (its
  // matching gives up early); every matching was enumerated (and hera agrees):
  // the distance is 1.10780..., reached by (3.5673, 0.2051) against (2.4595, 0.5358).
  const auto a = diagram({{1.5592276806920524, 1.3684635639680955}, {1.3332758103378286, 0.52248749516883974},
                          {3.5673095367320835, 0.20508942595748816}, {1.858614675636906, 0.11935788347203481}});
  const auto b = diagram({{3.8616019467620037, 3.1208317466893294}, {2.4595062073572276, 0.53576692002541781}});
  const double expected = 3.5673095367320835 - 2.4595062073572276;
  EXPECT_NEAR(bottleneck_distance(a, b), expected, 1e-15);
  EXPECT_NEAR(bottleneck_distance(b, a), expected, 1e-15);
}

TEST(Distance, OrderBelowOneIsRejected) {
  EXPECT_THROW(wasserstein_distance({}, {}, 0.5), InputError);
  EXPECT_THROW(wasserstein_distance({}, {}, std::nan("")), InputError);
  EXPECT_THROW(wasserstein_distance({}, {}, kInf), InputError);
}

// Every matching of two small point sets (each point to a distinct partner or
// to the diagonal), by brute force.
struct BruteForce {
  const std::vector<PersistencePair>& a;
  const std::vector<PersistencePair>& b;
  double p;
  double best_sum = kInf, best_max = kInf;

  static double linf(const PersistencePair& x, const PersistencePair& y) {
    return std::max(std::abs(x.birth - y.birth), std::abs(x.death - y.death));
  }
  static double diag(const PersistencePair& x) { return (x.birth - x.death) / 2; }

  void run() {
    std::vector<char> used(b.size(), 0);
    recurse(0, used, 0.0, 0.0);
  }
  void recurse(std::size_t i, std::vector<char>& used, double sum, double worst) {
    if (i == a.size()) {
      for (std::size_t j = 0; j < b.size(); ++j)
        if (!used[j]) {
          sum += std::pow(diag(b[j]), p);
          worst = std::max(worst, diag(b[j]));
        }
      best_sum = std::min(best_sum, sum);
      best_max = std::min(best_max, worst);
      return;
    }
    recurse(i + 1, used, sum + std::pow(diag(a[i]), p), std::max(worst, diag(a[i])));
    for (std::size_t j = 0; j < b.size(); ++j) {
      if (used[j]) continue;
      used[j] = 1;
      recurse(i + 1, used, sum + std::pow(linf(a[i], b[j]), p), std::max(worst, linf(a[i], b[j])));
      used[j] = 0;
    }
  }
};

std::vector<PersistencePair> random_points(std::size_t n, std::mt19937_64& rng, bool ties) {
  std::uniform_real_distribution<double> u(0.0, 4.0);
  std::vector<PersistencePair> points;
  for (std::size_t k = 0; k < n; ++k) {
    double x = ties ? std::round(u(rng)) : u(rng);
    double y = ties ? std::round(u(rng)) : u(rng);
    if (x < y) std::swap(x, y);
    points.push_back({x, y});  // may lie on the diagonal when tied
  }
  return points;
}

TEST(Distance, AssignmentSolverMatchesBruteForceOnSmallDiagrams) {
  std::mt19937_64 rng(20261212);
  int cases = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    const bool ties = trial % 4 == 3;
    const auto a = random_points(rng() % 6, rng, ties);
    const auto b = random_points(rng() % 6, rng, ties);
    for (double p : {1.0, 2.0, 3.5}) {
      BruteForce brute{a, b, p};
      brute.run();
      const double expected = std::pow(brute.best_sum, 1.0 / p);
      const double got = topology::wasserstein_finite(a, b, p);
      ASSERT_NEAR(got, expected, 1e-12 * std::max(1.0, expected)) << "trial " << trial << " p " << p;
      ++cases;
    }
    BruteForce brute{a, b, 1.0};
    brute.run();
    // GUDHI measures the distance to the diagonal through the midpoint: equal to 1 ulp.
    ASSERT_NEAR(bottleneck_distance(diagram(a), diagram(b)), brute.best_max, 1e-15 * std::max(1.0, brute.best_max))
        << "trial " << trial;
    ASSERT_NEAR(bottleneck_distance(diagram(b), diagram(a)), brute.best_max, 1e-15 * std::max(1.0, brute.best_max))
        << "trial " << trial;
  }
  EXPECT_EQ(cases, 3000);
}

// --- dense references: every pair is an entry ------------------------------

// W_p by the O(N^3) Hungarian method on the full (n + m) x (n + m) matrix with
// one diagonal slot per point (forbidden entries at a huge cost).
double dense_wasserstein(const std::vector<PersistencePair>& a, const std::vector<PersistencePair>& b, double p) {
  const std::size_t n = a.size(), m = b.size(), size = n + m;
  if (size == 0) return 0;
  constexpr double kForbidden = 1e200;
  auto cost = [&](std::size_t i, std::size_t j) {
    if (i < n && j < m) return std::pow(BruteForce::linf(a[i], b[j]), p);
    if (i < n) return j - m == i ? std::pow(BruteForce::diag(a[i]), p) : kForbidden;
    if (j < m) return j == i - n ? std::pow(BruteForce::diag(b[j]), p) : kForbidden;
    return 0.0;
  };
  // e-maxx's formulation, 1-based with a virtual column 0.
  std::vector<double> u(size + 1, 0), v(size + 1, 0), minv(size + 1);
  std::vector<std::size_t> match(size + 1, 0), way(size + 1, 0);
  std::vector<char> used(size + 1);
  for (std::size_t i = 1; i <= size; ++i) {
    match[0] = i;
    std::size_t j0 = 0;
    std::fill(minv.begin(), minv.end(), kInf);
    std::fill(used.begin(), used.end(), 0);
    do {
      used[j0] = 1;
      const std::size_t i0 = match[j0];
      double delta = kInf;
      std::size_t j1 = 0;
      for (std::size_t j = 1; j <= size; ++j) {
        if (used[j]) continue;
        const double cur = cost(i0 - 1, j - 1) - u[i0] - v[j];
        if (cur < minv[j]) minv[j] = cur, way[j] = j0;
        if (minv[j] < delta) delta = minv[j], j1 = j;
      }
      for (std::size_t j = 0; j <= size; ++j) {
        if (used[j]) u[match[j]] += delta, v[j] -= delta;
        else minv[j] -= delta;
      }
      j0 = j1;
    } while (match[j0] != 0);
    do {
      const std::size_t j1 = way[j0];
      match[j0] = match[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  double total = 0;
  for (std::size_t j = 1; j <= size; ++j) total += cost(match[j] - 1, j - 1);
  return std::pow(total, 1.0 / p);
}

// The bottleneck distance as the smallest of all candidate values with a
// perfect matching of the slot graph (Kuhn's augmenting paths, dense).
double dense_bottleneck(const std::vector<PersistencePair>& a, const std::vector<PersistencePair>& b) {
  const std::size_t n = a.size(), m = b.size(), size = n + m;
  // GUDHI's midpoint formula for the diagonal, as the library uses it.
  auto diag = [](const PersistencePair& q) {
    const double x = -q.birth, y = -q.death, mid = (x + y) / 2;
    return std::max(std::abs(x - mid), std::abs(y - mid));
  };
  std::vector<double> candidates{0.0};
  for (const auto& q : a) candidates.push_back(diag(q));
  for (const auto& q : b) candidates.push_back(diag(q));
  for (const auto& q : a)
    for (const auto& r : b) candidates.push_back(BruteForce::linf(q, r));
  std::sort(candidates.begin(), candidates.end());
  candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
  auto allowed = [&](std::size_t i, std::size_t j, double r) {
    if (i < n && j < m) return BruteForce::linf(a[i], b[j]) <= r;
    if (i < n) return j - m == i && diag(a[i]) <= r;
    if (j < m) return j == i - n && diag(b[j]) <= r;
    return true;
  };
  auto feasible = [&](double r) {
    std::vector<std::size_t> owner(size, size);
    std::vector<char> seen(size);
    std::function<bool(std::size_t)> augment = [&](std::size_t i) {
      for (std::size_t j = 0; j < size; ++j) {
        if (seen[j] || !allowed(i, j, r)) continue;
        seen[j] = 1;
        if (owner[j] == size || augment(owner[j])) {
          owner[j] = i;
          return true;
        }
      }
      return false;
    };
    for (std::size_t i = 0; i < size; ++i) {
      std::fill(seen.begin(), seen.end(), 0);
      if (!augment(i)) return false;
    }
    return true;
  };
  std::size_t lo = 0, hi = candidates.size() - 1;
  while (lo < hi) {
    const std::size_t mid = lo + (hi - lo) / 2;
    if (feasible(candidates[mid])) hi = mid;
    else lo = mid + 1;
  }
  return candidates[lo];
}

// Clustered diagrams: groups of points of both diagrams around a few
// centres, so that a point's nearest neighbours are often taken by others
// and the optimal matching reaches past them (what the sparse start misses).
std::vector<PersistencePair> clustered_points(std::size_t n, std::mt19937_64& rng, double spread) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<PersistencePair> points;
  const std::array<PersistencePair, 3> centres{{{5.0, 1.0}, {3.0, 2.0}, {4.0, 0.5}}};
  for (std::size_t k = 0; k < n; ++k) {
    const auto& c = centres[rng() % 3];
    double x = c.birth + spread * (u(rng) - 0.5), y = c.death + spread * (u(rng) - 0.5);
    if (x < y) std::swap(x, y);
    points.push_back({x, y});
  }
  return points;
}

TEST(Distance, SparseSolversMatchDenseReferences) {
  std::mt19937_64 rng(15);
  int cases = 0;
  for (int trial = 0; trial < 120; ++trial) {
    const std::size_t n = 10 + rng() % 70, m = 10 + rng() % 70;
    std::vector<PersistencePair> a, b;
    switch (trial % 4) {
      case 0: a = random_points(n, rng, false), b = random_points(m, rng, false); break;
      case 1: a = random_points(n, rng, true), b = random_points(m, rng, true); break;  // heavy ties
      case 2: a = clustered_points(n, rng, 0.3), b = clustered_points(m, rng, 0.3); break;
      default: a = clustered_points(n, rng, 2.0), b = clustered_points(m, rng, 0.05); break;
    }
    for (double p : {1.0, 2.0, 3.5}) {
      const double expected = dense_wasserstein(a, b, p);
      ASSERT_NEAR(topology::wasserstein_finite(a, b, p), expected, 1e-11 * std::max(1.0, expected))
          << "trial " << trial << " p " << p;
      ++cases;
    }
    const double expected = dense_bottleneck(a, b);
    ASSERT_EQ(bottleneck_distance(diagram(a), diagram(b)), expected) << "trial " << trial;
    ASSERT_EQ(bottleneck_distance(diagram(b), diagram(a)), expected) << "trial " << trial;
  }
  EXPECT_EQ(cases, 360);
}

// Points as the benchmark draws them (births in [1, 2], lifespans in
// [0.5, 1]): every point is far nearer to points of the other diagram than
// to the diagonal, so the whole problem is contested, the searches pass
// through both diagonal nodes and the certificate takes several rounds.
std::vector<PersistencePair> contested_points(std::size_t n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> birth(1.0, 2.0), lifespan(0.5, 1.0);
  std::vector<PersistencePair> points;
  for (std::size_t k = 0; k < n; ++k) {
    const double x = birth(rng);
    points.push_back({x, x - lifespan(rng)});
  }
  return points;
}

// The cost of the finite part of a matching as optimal_matching reports it
// (indices past the pairs are essential classes).
double matching_cost(const Diagram& a, const Diagram& b, const topology::DiagramMatching& m, double p) {
  double total = 0;
  for (const auto& [i, j] : m.matched) {
    EXPECT_EQ(i < a.pairs.size(), j < b.pairs.size());
    if (i < a.pairs.size() && j < b.pairs.size()) total += std::pow(BruteForce::linf(a.pairs[i], b.pairs[j]), p);
  }
  for (auto i : m.a_to_diagonal) total += std::pow(BruteForce::diag(a.pairs.at(i)), p);
  for (auto j : m.b_to_diagonal) total += std::pow(BruteForce::diag(b.pairs.at(j)), p);
  return std::pow(total, 1.0 / p);
}

TEST(Distance, WassersteinMatchesDenseOnContestedSharedAndDegenerateDiagrams) {
  std::mt19937_64 rng(2026);
  int cases = 0;
  for (int trial = 0; trial < 48; ++trial) {
    const std::size_t n = rng() % 120, m = trial % 8 == 7 ? 0 : 1 + rng() % 120;
    auto a = contested_points(n, rng), b = contested_points(m, rng);
    switch (trial % 4) {
      case 1:  // shared points: exact copies across the diagrams (ties of cost 0)
        for (std::size_t k = 0; k < std::min(n, m) / 2; ++k) b[k] = a[(k * 7) % n];
        break;
      case 2:  // a coarse grid: many equal costs, and points on the diagonal
        for (auto* d : {&a, &b})
          for (auto& q : *d) {
            q.birth = std::round(q.birth * 8) / 8;
            q.death = std::min(q.birth, std::round(q.death * 8) / 8 + (rng() % 5 == 0 ? 1.0 : 0.0));
          }
        break;
      case 3:  // one diagram a shifted copy of the other, plus a few extras
        b = a;
        for (auto& q : b) q.birth += 0.01, q.death += 0.02;
        for (auto& q : contested_points(rng() % 5, rng)) b.push_back(q);
        break;
      default: break;
    }
    if (trial % 8 == 7) std::swap(a, b);  // the empty diagram on either side
    for (double p : {1.0, 2.0, 3.5}) {
      const double expected = dense_wasserstein(a, b, p);
      ASSERT_NEAR(topology::wasserstein_finite(a, b, p), expected, 1e-11 * std::max(1.0, expected))
          << "trial " << trial << " p " << p;
      ASSERT_NEAR(topology::wasserstein_finite(b, a, p), expected, 1e-11 * std::max(1.0, expected))
          << "trial " << trial << " p " << p;
      // The matching behind it costs the same, with essential classes beside it.
      const auto x = diagram(a, {3.0, 3.5}), y = diagram(b, {3.25, 3.0});
      topology::DistanceOptions options;
      options.metric = topology::Metric::Wasserstein;
      options.p = p;
      const auto matching = topology::optimal_matching(x, y, options);
      const double essential = std::pow(0.0, p) + std::pow(0.25, p);
      const double both = std::pow(std::pow(expected, p) + essential, 1.0 / p);
      ASSERT_NEAR(matching.distance, both, 1e-11 * std::max(1.0, both)) << "trial " << trial << " p " << p;
      ASSERT_NEAR(matching_cost(x, y, matching, p), expected, 1e-11 * std::max(1.0, expected))
          << "trial " << trial << " p " << p;
      ++cases;
    }
  }
  EXPECT_EQ(cases, 144);
}

TEST(Distance, MetricPropertiesOnRandomDiagrams) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 60; ++trial) {
    const auto x = diagram(random_points(5 + rng() % 30, rng, false), {1.0, 2.0});
    const auto y = diagram(random_points(5 + rng() % 30, rng, false), {1.5, 2.2});
    const auto z = diagram(random_points(5 + rng() % 30, rng, false), {0.5, 3.0});
    for (double p : {1.0, 2.0}) {
      const double xy = wasserstein_distance(x, y, p), yz = wasserstein_distance(y, z, p),
                   xz = wasserstein_distance(x, z, p);
      EXPECT_NEAR(xy, wasserstein_distance(y, x, p), 1e-12);
      EXPECT_LE(xz, xy + yz + 1e-12);
      EXPECT_EQ(wasserstein_distance(x, x, p), 0.0);
      // The bottleneck distance is the limit p -> inf and a lower bound of every W_p.
      EXPECT_LE(bottleneck_distance(x, y), xy + 1e-12);
    }
    EXPECT_LE(wasserstein_distance(x, y, 2), wasserstein_distance(x, y, 1) + 1e-12);
    const double b = bottleneck_distance(x, y);
    EXPECT_NEAR(bottleneck_distance(y, x), b, 1e-15);
    EXPECT_LE(bottleneck_distance(x, z), b + bottleneck_distance(y, z) + 1e-12);
    EXPECT_NEAR(wasserstein_distance(x, y, 200), b, 0.05 * b + 1e-12);
  }
}

TEST(Distance, MatrixIsSymmetricAndParallelEqualsSerial) {
  std::mt19937_64 rng(99);
  std::vector<Diagram> diagrams;
  for (int k = 0; k < 12; ++k) diagrams.push_back(diagram(random_points(20 + rng() % 40, rng, k % 3 == 0), {2.0}));
  diagrams[5].essential.push_back(1.0);  // different essential count: infinite entries
  for (auto metric : {topology::Metric::Bottleneck, topology::Metric::Wasserstein}) {
    topology::DistanceOptions options;
    options.metric = metric;
    const auto serial = topology::distance_matrix(diagrams, options, /*parallel=*/false);
    const auto parallel = topology::distance_matrix(diagrams, options, /*parallel=*/true);
    ASSERT_EQ(serial.size(), 144u);
    EXPECT_EQ(serial, parallel);
    for (std::size_t i = 0; i < 12; ++i) {
      EXPECT_EQ(serial[i * 12 + i], 0.0);
      for (std::size_t j = 0; j < 12; ++j) {
        EXPECT_EQ(serial[i * 12 + j], serial[j * 12 + i]);
        if (i != j) EXPECT_EQ(std::isinf(serial[i * 12 + j]), i == 5 || j == 5);
        if (i < j) EXPECT_EQ(serial[i * 12 + j], topology::diagram_distance(diagrams[i], diagrams[j], options));
      }
    }
  }
}

}  // namespace
}  // namespace forcenet::testing
