// Numerical stress tests of the topology path (issue 6): degenerate and
// extreme inputs, each checked against a closed form and, where the size
// allows, against the gudhi backend, exactly (bit for bit, as multisets).
// The big sizes (10^6-cycle, 10^6 pairs) are in test_stress_long.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <random>
#include <vector>

#include "forcenet/error.hpp"
#include "forcenet/topology/filtration.hpp"
#include "forcenet/topology/persistence.hpp"
#include "network_builders.hpp"
#include "random_networks.hpp"
#include "stress_support.hpp"

namespace forcenet::testing {
namespace {

constexpr double kDenormMin = std::numeric_limits<double>::denorm_min();

ft::FiltrationOptions mean_options(int max_hom = -1) {
  auto o = raw_options(max_hom);
  o.normalize = ft::Normalization::Mean;
  return o;
}

void expect_backends_agree(const ft::FilteredGraph& g) {
  EXPECT_TRUE(exactly_equal(diagrams_of(g, "native"), diagrams_of(g, "gudhi")));
}

// Every value of every diagram is a positive finite number (births > deaths >= 0).
void expect_well_formed(const std::vector<ft::Diagram>& ds) {
  for (const auto& d : ds) {
    for (const auto& p : d.pairs) {
      EXPECT_TRUE(std::isfinite(p.birth));
      EXPECT_GT(p.birth, p.death);
      EXPECT_GE(p.death, 0);
    }
    for (Force b : d.essential) {
      EXPECT_TRUE(std::isfinite(b));
      EXPECT_GT(b, 0);
    }
  }
}

// --- all forces equal ------------------------------------------------------

TEST(StressEqualForces, EveryPointHasZeroLengthAndBackendsAgree) {
  for (int dim : {2, 3}) {
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      RandomNetworkSpec spec;
      spec.dim = dim;
      spec.particles = 80;
      spec.mean_degree = dim == 2 ? 4.5 : 7.0;
      spec.forces = ForceLaw::Equal;
      spec.pieces = 1 + seed % 3;
      const auto net = random_contact_network(spec, seed);
      const auto g = ft::build_filtration(net, mean_options());
      const auto native = diagrams_of(g, "native");
      EXPECT_TRUE(exactly_equal(native, diagrams_of(g, "gudhi"))) << "dim " << dim << " seed " << seed;
      // Everything enters at once: no finite point, every class essential at 1.
      for (const auto& d : native) {
        EXPECT_TRUE(d.pairs.empty());
        for (Force b : d.essential) EXPECT_EQ(b, 1.0);
      }
    }
  }
}

TEST(StressEqualForces, UnfilledLoopsCountTheCycleRank) {
  // With 3-cycles kept, H1 at t = 0 is the cycle rank m - n + c of the graph.
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    RandomNetworkSpec spec;
    spec.particles = 100;
    spec.forces = ForceLaw::Equal;
    spec.pieces = 2;
    const auto net = random_contact_network(spec, seed);
    auto o = mean_options(1);
    o.three_cycles = ft::ThreeCycles::Keep;
    const auto g = ft::build_filtration(net, o);
    const auto ds = diagrams_of(g, "native");
    const std::size_t n = g.vertex_count(), m = g.edges.size(), c = ds[0].essential.size();
    EXPECT_EQ(ds[1].essential.size(), m - n + c);
    EXPECT_TRUE(exactly_equal(ds, diagrams_of(g, "gudhi")));
  }
}

// --- many exact ties ---------------------------------------------------------

TEST(StressTies, BackendsAgreeExactlyOnTiedForces) {
  for (int dim : {2, 3}) {
    for (std::uint64_t seed = 100; seed < 160; ++seed) {
      RandomNetworkSpec spec;
      spec.dim = dim;
      spec.particles = 70;
      spec.mean_degree = dim == 2 ? 4.5 : 7.5;
      spec.forces = ForceLaw::Ties;
      const auto net = random_contact_network(spec, seed);
      const auto g = ft::build_filtration(net, mean_options());
      const auto native = diagrams_of(g, "native");
      EXPECT_TRUE(exactly_equal(native, diagrams_of(g, "gudhi"))) << "dim " << dim << " seed " << seed;
      expect_well_formed(native);
    }
  }
}

TEST(StressTies, SquareLatticeOfEqualForces) {
  // An a x b grid of squares (no triangles): one cluster, a*b loops, all born at 1.
  const int a = 30, b = 20;
  ft::ContactNetwork net(2);
  auto id = [&](int x, int y) { return static_cast<ParticleIndex>(y * (a + 1) + x); };
  for (int k = 0; k < (a + 1) * (b + 1); ++k) net.add_particle(k);
  for (int y = 0; y <= b; ++y)
    for (int x = 0; x <= a; ++x) {
      if (x < a) net.add_contact(id(x, y), id(x + 1, y), 0.3);
      if (y < b) net.add_contact(id(x, y), id(x, y + 1), 0.3);
    }
  const auto g = ft::build_filtration(net, mean_options());
  const auto ds = diagrams_of(g, "native");
  EXPECT_TRUE(exactly_equal(ds, diagrams_of(g, "gudhi")));
  ASSERT_EQ(ds[0].essential.size(), 1u);
  EXPECT_TRUE(ds[0].pairs.empty());
  EXPECT_EQ(ds[1].essential.size(), static_cast<std::size_t>(a * b));
  EXPECT_TRUE(ds[1].pairs.empty());
}

// --- extreme ranges ------------------------------------------------------------

TEST(StressRange, SawtoothSpanning1e300To1eMinus300IsExactInRawUnits) {
  const std::size_t m = 200;
  std::vector<Force> high(m), low(m);
  for (std::size_t k = 0; k < m; ++k) {
    high[k] = std::pow(10.0, 300.0 * static_cast<double>(k) / (m - 1));          // 1 .. 1e300, increasing
    low[k] = std::pow(10.0, -1.0 - 299.0 * static_cast<double>(k) / (m - 1));    // 1e-1 .. 1e-300, decreasing
  }
  for (bool cycle : {false, true}) {
    const auto g = ft::build_filtration(sawtooth(high, low, cycle), raw_options(1));
    const auto expected = sawtooth_diagrams(high, low, cycle);
    EXPECT_TRUE(exactly_equal(diagrams_of(g, "native"), expected)) << "cycle " << cycle;
    EXPECT_TRUE(exactly_equal(diagrams_of(g, "gudhi"), expected)) << "cycle " << cycle;
  }
}

TEST(StressRange, SawtoothOfDenormalsIsExactInRawUnits) {
  const std::size_t m = 300;
  std::vector<Force> high(m), low(m);
  for (std::size_t k = 0; k < m; ++k) {
    high[k] = static_cast<double>(2 * m + k) * kDenormMin;  // multiples of the smallest denormal
    low[k] = static_cast<double>(m - k) * kDenormMin;
  }
  ASSERT_GT(low[m - 1], 0);
  for (bool cycle : {false, true}) {
    const auto g = ft::build_filtration(sawtooth(high, low, cycle), raw_options(1));
    const auto expected = sawtooth_diagrams(high, low, cycle);
    EXPECT_TRUE(exactly_equal(diagrams_of(g, "native"), expected)) << "cycle " << cycle;
    EXPECT_TRUE(exactly_equal(diagrams_of(g, "gudhi"), expected)) << "cycle " << cycle;
  }
}

TEST(StressRange, SawtoothOfDenormalsNormalisedByItsDenormalMean) {
  // The mean of denormals is itself denormal and would carry only a few
  // significant bits; the normalised values must still be f / <F> to within
  // rounding, and keep the closed-form structure.
  const std::size_t m = 50;
  std::vector<Force> high(m), low(m);
  long double sum = 0;
  for (std::size_t k = 0; k < m; ++k) {
    high[k] = static_cast<double>(3 * m + 7 * k) * kDenormMin;
    low[k] = static_cast<double>(m - k) * kDenormMin;
    sum += static_cast<long double>(high[k]) + static_cast<long double>(low[k]);
  }
  const long double mean = sum / static_cast<long double>(2 * m);
  const auto g = ft::build_filtration(sawtooth(high, low, true), mean_options(1));
  EXPECT_NEAR(static_cast<double>(g.mean_force / mean), 1.0, 1e-2);  // <F> itself is a denormal
  std::vector<Force> nh(m), nl(m);
  for (std::size_t k = 0; k < m; ++k) {
    nh[k] = static_cast<double>(static_cast<long double>(high[k]) / mean);
    nl[k] = static_cast<double>(static_cast<long double>(low[k]) / mean);
  }
  const auto native = diagrams_of(g, "native");
  EXPECT_TRUE(exactly_equal(native, diagrams_of(g, "gudhi")));
  const auto expected = sawtooth_diagrams(nh, nl, true);
  ASSERT_EQ(native[0].pairs.size(), expected[0].pairs.size());
  auto got = native[0];
  auto want = expected[0];
  want.canonicalize();
  for (std::size_t i = 0; i < got.pairs.size(); ++i) {
    EXPECT_NEAR(got.pairs[i].birth, want.pairs[i].birth, 1e-13 * want.pairs[i].birth);
    EXPECT_NEAR(got.pairs[i].death, want.pairs[i].death, 1e-13 * want.pairs[i].death);
  }
  ASSERT_EQ(native[1].essential.size(), 1u);
  EXPECT_NEAR(native[1].essential[0], nl[m - 1], 1e-13 * nl[m - 1]);
}

// Disjoint pairs (dust) with rattlers kept: H0 is exactly one essential class
// per pair, born at its normalised force.
ft::ContactNetwork dust(const std::vector<Force>& forces) {
  ft::ContactNetwork net(2);
  for (std::size_t k = 0; k < forces.size(); ++k) {
    const auto a = net.add_particle(static_cast<ParticleId>(2 * k));
    const auto b = net.add_particle(static_cast<ParticleId>(2 * k + 1));
    net.add_contact(a, b, forces[k]);
  }
  return net;
}

void expect_dust_normalised(const std::vector<Force>& forces, const char* what) {
  long double sum = 0;
  for (Force f : forces) sum += f;
  const long double mean = sum / static_cast<long double>(forces.size());
  const auto g = ft::build_filtration(dust(forces), mean_options(1));
  const auto ds = diagrams_of(g, "native");
  EXPECT_TRUE(exactly_equal(ds, diagrams_of(g, "gudhi"))) << what;
  EXPECT_TRUE(std::isfinite(g.mean_force)) << what;
  EXPECT_GT(g.mean_force, 0) << what;
  std::vector<Force> want;
  for (Force f : forces) want.push_back(static_cast<double>(static_cast<long double>(f) / mean));
  std::sort(want.begin(), want.end(), std::greater<>());
  ASSERT_EQ(ds[0].essential.size(), want.size()) << what;
  for (std::size_t k = 0; k < want.size(); ++k)
    EXPECT_NEAR(ds[0].essential[k], want[k], 1e-15 * want[k]) << what << " k=" << k;
  EXPECT_TRUE(ds[0].pairs.empty());
}

TEST(StressNormalisation, MeanOfHugeForcesDoesNotOverflow) {
  // 1e308 + 1.5e308 overflows a double; the mean itself (1.4e308) does not.
  expect_dust_normalised({1e308, 1.5e308, 1.7e308}, "huge");
  expect_dust_normalised({std::numeric_limits<double>::max(), std::numeric_limits<double>::max(), 1e300}, "max");
}

TEST(StressNormalisation, MeanOfTinyForcesKeepsItsPrecision) {
  expect_dust_normalised({4e-320, 8e-320, 1.2e-319, 3 * kDenormMin}, "denormal");
  expect_dust_normalised({1e-310, 3e-310, 2.2250738585072014e-308}, "near DBL_MIN");
  expect_dust_normalised({kDenormMin, kDenormMin}, "denorm_min");
}

TEST(StressNormalisation, ForcesTooSmallToNormaliseDoNotEnter) {
  // 1e-300 / <F> with <F> = 5e299 is 2e-600: below the double range. Such a
  // contact is treated like a zero-force contact (docs/conventions.md): it
  // never enters K(t) for t >= 0, and no diagram value is 0.
  ft::ContactNetwork net(2);
  for (int k = 0; k < 3; ++k) net.add_particle(k);
  net.add_contact(0, 1, 1e300);
  net.add_contact(1, 2, 1e-300);
  const auto g = ft::build_filtration(net, mean_options(1));
  EXPECT_EQ(g.edges.size(), 1u);
  EXPECT_EQ(g.vertex_count(), 2u);
  for (const auto& e : g.edges) EXPECT_GT(e.value, 0);
  const auto ds = diagrams_of(g, "native");
  EXPECT_TRUE(exactly_equal(ds, diagrams_of(g, "gudhi")));
  expect_well_formed(ds);
  ASSERT_EQ(ds[0].essential.size(), 1u);
  EXPECT_EQ(ds[0].essential[0], 1e300 / ((1e300 + 1e-300) / 2));
}

TEST(StressNormalisation, RandomNetworksOverExtremeRangesAgreeWithGudhi) {
  for (std::uint64_t seed = 7; seed < 47; ++seed) {
    RandomNetworkSpec spec;
    spec.dim = seed % 2 ? 3 : 2;
    spec.particles = 60;
    spec.mean_degree = spec.dim == 2 ? 4.5 : 7.0;
    spec.forces = ForceLaw::Extreme;
    auto net = random_contact_network(spec, seed);
    // Stretch 1e-12..1e12 to about 1e-300..1e300.
    ft::ContactNetwork stretched(net.dim());
    for (std::size_t p = 0; p < net.particle_count(); ++p) stretched.add_particle(net.id(static_cast<ParticleIndex>(p)));
    for (std::size_t c = 0; c < net.contact_count(); ++c)
      stretched.add_contact(net.contact_i(c), net.contact_j(c), std::pow(net.force(c), 25.0));
    for (auto norm : {ft::Normalization::None, ft::Normalization::Mean}) {
      auto o = mean_options();
      o.normalize = norm;
      const auto g = ft::build_filtration(stretched, o);
      const auto native = diagrams_of(g, "native");
      EXPECT_TRUE(exactly_equal(native, diagrams_of(g, "gudhi"))) << "seed " << seed;
      expect_well_formed(native);
    }
  }
}

// --- a single contact ------------------------------------------------------------

TEST(StressSingleContact, RattlersRemovedLeaveNothing) {
  const auto net = network_of({{5, 9, 2.5}});
  auto o = mean_options();
  o.rattlers = ft::RattlerPolicy::Remove;
  const auto g = ft::build_filtration(net, o);
  EXPECT_EQ(g.rattlers_removed, 2u);
  EXPECT_EQ(g.contacts, 0u);
  EXPECT_EQ(g.mean_force, 0);
  for (auto backend : {"native", "gudhi"}) {
    const auto ds = diagrams_of(g, backend);
    ASSERT_EQ(ds.size(), 2u);
    EXPECT_EQ(ds[0].size() + ds[1].size(), 0u) << backend;
  }
}

TEST(StressSingleContact, KeptItIsOneClusterBornAtOne) {
  const auto net = network_of({{5, 9, 2.5}});
  for (int max_hom : {0, 1}) {
    const auto g = ft::build_filtration(net, mean_options(max_hom));
    for (auto backend : {"native", "gudhi"}) {
      const auto ds = diagrams_of(g, backend);
      ASSERT_EQ(ds[0].essential.size(), 1u);
      EXPECT_EQ(ds[0].essential[0], 1.0);
      EXPECT_TRUE(ds[0].pairs.empty());
      if (max_hom == 1) EXPECT_EQ(ds[1].size(), 0u);
    }
  }
}

// --- complete graphs ---------------------------------------------------------------

ft::ContactNetwork complete_graph(std::size_t n, std::uint64_t seed, bool equal) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> force(0.1, 10.0);
  ft::ContactNetwork net(3);
  for (std::size_t v = 0; v < n; ++v) net.add_particle(static_cast<ParticleId>(v));
  for (std::size_t u = 0; u < n; ++u)
    for (std::size_t v = u + 1; v < n; ++v)
      net.add_contact(static_cast<ParticleIndex>(u), static_cast<ParticleIndex>(v), equal ? 1.0 : force(rng));
  return net;
}

TEST(StressCompleteGraph, DenseCliquesAgreeWithGudhiAndAreContractible) {
  for (std::size_t n = 2; n <= 16; ++n) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      const auto net = complete_graph(n, 1000 * n + seed, false);
      const auto g = ft::build_filtration(net, raw_options(2, 3));
      const auto native = diagrams_of(g, "native");
      EXPECT_TRUE(exactly_equal(native, diagrams_of(g, "gudhi"))) << "K_" << n;
      // The full complex is a simplex: contractible, so one essential class in
      // H0 (born at the largest force) and none above.
      Force largest = 0;
      for (Force f : net.forces()) largest = std::max(largest, f);
      ASSERT_EQ(native[0].essential.size(), 1u);
      EXPECT_EQ(native[0].essential[0], largest);
      EXPECT_TRUE(native[1].essential.empty()) << "K_" << n;
      EXPECT_TRUE(native[2].essential.empty()) << "K_" << n;
      // Every vertex but the first is born and dies: n - 1 H0 points at most.
      EXPECT_LE(native[0].pairs.size(), n - 1);
    }
  }
}

TEST(StressCompleteGraph, EqualForcesAndUnfilledCycles) {
  const std::size_t n = 40;
  const auto net = complete_graph(n, 1, true);
  const auto g = ft::build_filtration(net, raw_options(2, 3));
  for (auto backend : {"native", "gudhi"}) {
    const auto ds = diagrams_of(g, backend);
    ASSERT_EQ(ds[0].essential.size(), 1u);
    EXPECT_EQ(ds[0].pairs.size() + ds[1].size() + ds[2].size(), 0u) << backend;
  }
  auto keep = raw_options(1, 3);
  keep.three_cycles = ft::ThreeCycles::Keep;
  const auto gk = ft::build_filtration(complete_graph(n, 2, false), keep);
  const auto ds = diagrams_of(gk, "native");
  EXPECT_EQ(ds[1].essential.size(), n * (n - 1) / 2 - n + 1);
  EXPECT_TRUE(exactly_equal(ds, diagrams_of(gk, "gudhi")));
}

// --- long chains and big cycles ---------------------------------------------------------

std::pair<std::vector<Force>, std::vector<Force>> sawtooth_forces(std::size_t m) {
  std::vector<Force> high(m), low(m);
  for (std::size_t k = 0; k < m; ++k) {
    high[k] = 2.0 * static_cast<double>(m) + static_cast<double>(k);  // integers: exact
    low[k] = static_cast<double>(m - k);
  }
  return {high, low};
}

TEST(StressChains, LongPathAndCycleMatchTheClosedForm) {
  const std::size_t m = 50000;  // 10^5 edges
  const auto [high, low] = sawtooth_forces(m);
  for (bool cycle : {false, true}) {
    const auto g = ft::build_filtration(sawtooth(high, low, cycle), raw_options(1));
    EXPECT_TRUE(exactly_equal(diagrams_of(g, "native"), sawtooth_diagrams(high, low, cycle))) << cycle;
  }
  const auto [h, l] = sawtooth_forces(2000);
  const auto g = ft::build_filtration(sawtooth(h, l, true), raw_options(1));
  EXPECT_TRUE(exactly_equal(diagrams_of(g, "gudhi"), sawtooth_diagrams(h, l, true)));
}

TEST(StressDust, ManyIsolatedPairs) {
  const std::size_t n = 100000;
  std::vector<Force> forces(n);
  for (std::size_t k = 0; k < n; ++k) forces[k] = 1.0 + static_cast<double>(k % 977);
  const auto g = ft::build_filtration(dust(forces), raw_options(1));
  const auto ds = diagrams_of(g, "native");
  auto want = forces;
  std::sort(want.begin(), want.end(), std::greater<>());
  EXPECT_EQ(ds[0].essential, want);
  EXPECT_TRUE(ds[0].pairs.empty());
  EXPECT_EQ(ds[1].size(), 0u);
}

}  // namespace
}  // namespace forcenet::testing
