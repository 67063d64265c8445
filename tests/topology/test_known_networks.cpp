// Persistence of small networks whose diagrams are worked out by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <string>

#include "forcenet/error.hpp"
#include "forcenet/topology/measures.hpp"
#include "forcenet/topology/persistence.hpp"
#include "forcenet/topology/resources.hpp"
#include "network_builders.hpp"

namespace forcenet::testing {
namespace {

using topology::Diagram;
using topology::PersistencePair;

class KnownNetworks : public ::testing::TestWithParam<std::string> {
protected:
  topology::PersistenceResult run(const topology::ContactNetwork& net, topology::FiltrationOptions o) {
    return persistence_of(net, o, GetParam());
  }
};

TEST_P(KnownNetworks, FourCycleHasOneLoopBornAtItsWeakestContact) {
  auto net = network_of({{10, 20, 1.0}, {20, 30, 2.0}, {30, 40, 3.0}, {40, 10, 4.0}});
  auto r = run(net, raw_options());
  ASSERT_EQ(r.diagrams.size(), 2u);
  // Every vertex merges the moment it appears: no finite H0 pair.
  EXPECT_TRUE(r.diagram(0).pairs.empty());
  EXPECT_EQ(r.diagram(0).essential, std::vector<double>({4.0}));
  EXPECT_TRUE(r.diagram(1).pairs.empty());
  EXPECT_EQ(r.diagram(1).essential, std::vector<double>({1.0}));
  EXPECT_EQ(topology::betti_number(r.diagram(1), 0.0), 1u);
  EXPECT_EQ(topology::betti_number(r.diagram(1), 1.0), 0u);  // f > t: the weakest contact is gone at t = 1
  EXPECT_EQ(topology::betti_number(r.diagram(1), 0.999), 1u);
}

TEST_P(KnownNetworks, ChordFillsTheFourCycleWhenItEnters) {
  // The chord 10-30 (force 0.5) splits the square into two triangles, which
  // are filled when it enters: the loop born at 1 dies at 0.5.
  auto net = network_of({{10, 20, 1.0}, {20, 30, 2.0}, {30, 40, 3.0}, {40, 10, 4.0}, {10, 30, 0.5}});
  auto r = run(net, raw_options());
  EXPECT_EQ(r.diagram(1).pairs, std::vector<PersistencePair>({{1.0, 0.5}}));
  EXPECT_TRUE(r.diagram(1).essential.empty());
}

TEST_P(KnownNetworks, TriangleIsNotALoopUnlessThreeCyclesAreKept) {
  auto net = network_of({{1, 2, 1.0}, {2, 3, 2.0}, {3, 1, 3.0}});
  auto filled = run(net, raw_options());
  EXPECT_EQ(filled.diagram(1).size(), 0u);
  auto o = raw_options();
  o.three_cycles = topology::ThreeCycles::Keep;
  auto kept = run(net, o);
  EXPECT_TRUE(kept.diagram(1).pairs.empty());
  EXPECT_EQ(kept.diagram(1).essential, std::vector<double>({1.0}));
}

TEST_P(KnownNetworks, TwoClustersMergeAtTheBridgingForce) {
  auto net = network_of({{1, 2, 5.0}, {3, 4, 3.0}, {2, 3, 1.0}});
  auto r = run(net, raw_options());
  // The younger cluster (born at 3) dies when the bridge (force 1) enters.
  EXPECT_EQ(r.diagram(0).pairs, std::vector<PersistencePair>({{3.0, 1.0}}));
  EXPECT_EQ(r.diagram(0).essential, std::vector<double>({5.0}));
  EXPECT_EQ(topology::betti_number(r.diagram(0), 0.0), 1u);
  EXPECT_EQ(topology::betti_number(r.diagram(0), 2.0), 2u);
  EXPECT_EQ(topology::betti_number(r.diagram(0), 4.0), 1u);
  EXPECT_EQ(topology::betti_number(r.diagram(0), 5.0), 0u);
}

TEST_P(KnownNetworks, TetrahedronHasNoVoidInThreeDimensions) {
  auto net = network_of({{1, 2, 1.0}, {1, 3, 2.0}, {1, 4, 3.0}, {2, 3, 4.0}, {2, 4, 5.0}, {3, 4, 6.0}}, 3);
  auto r = run(net, raw_options());
  ASSERT_EQ(r.diagrams.size(), 3u);
  EXPECT_EQ(r.diagram(0).essential, std::vector<double>({6.0}));
  EXPECT_EQ(r.diagram(1).size(), 0u);
  EXPECT_EQ(r.diagram(2).size(), 0u);
}

TEST_P(KnownNetworks, OctahedronCageEnclosesOneVoid) {
  // Octahedron: 6 particles, each touching all but its opposite (pairs 1-6, 2-5, 3-4).
  topology::ContactNetwork net(3);
  double f = 1.0;
  for (int a = 1; a <= 6; ++a)
    for (int b = a + 1; b <= 6; ++b)
      if (a + b != 7) net.add_contact(net.particle(a), net.particle(b), f++);
  ASSERT_EQ(net.contact_count(), 12u);
  auto r = run(net, raw_options());
  // The cage closes when its weakest contact (force 1) enters.
  EXPECT_EQ(r.diagram(2).essential, std::vector<double>({1.0}));
  EXPECT_TRUE(r.diagram(2).pairs.empty());
  EXPECT_EQ(topology::betti_number(r.diagram(2), 0.0), 1u);
  EXPECT_EQ(topology::betti_number(r.diagram(1), 0.0), 0u);
  EXPECT_EQ(topology::betti_number(r.diagram(0), 0.0), 1u);
  // With only H0 and H1 asked for, no H2 is built or reported.
  auto h1 = run(net, raw_options(1));
  EXPECT_EQ(h1.diagrams.size(), 2u);
}

TEST_P(KnownNetworks, IsolatedParticlesNeverEnterTheComplex) {
  auto net = network_of({{5, 6, 2.0}, {6, 7, 1.0}, {7, 5, 1.5}});
  net.add_particle(100);  // no contact at all
  net.add_particle(3);
  auto r = run(net, raw_options());
  EXPECT_EQ(r.particles, 5u);
  EXPECT_EQ(r.vertices, 3u);
  EXPECT_EQ(r.diagram(0).essential, std::vector<double>({2.0}));
}

TEST_P(KnownNetworks, RattlersAreRemovedBeforeTheFiltration) {
  // Triangle 1-2-3 with a dangling particle 4 (one contact) and particle 5
  // whose second contact is a wall: 4 is a rattler, 5 is not.
  auto net = network_of({{1, 2, 1.0}, {2, 3, 1.0}, {3, 1, 1.0}, {3, 4, 7.0}, {2, 5, 9.0}});
  net.add_wall_contact(*net.find(5), topology::Wall::XMinus, 4.0);
  auto o = raw_options();
  o.rattlers = topology::RattlerPolicy::Remove;
  auto r = run(net, o);
  EXPECT_EQ(r.rattlers_removed, 1u);
  EXPECT_EQ(r.contacts, 4u);
  EXPECT_EQ(r.vertices, 4u);
  EXPECT_EQ(r.diagram(0).essential, std::vector<double>({9.0}));
  o.rattlers = topology::RattlerPolicy::Keep;
  EXPECT_EQ(run(net, o).vertices, 5u);
}

TEST_P(KnownNetworks, RattlerRemovalIsOnePassNotIterated) {
  // A path 1-2-3: the ends are rattlers; the middle keeps degree 2 in the
  // input and stays, but has no contact left, so nothing enters the complex.
  auto net = network_of({{1, 2, 1.0}, {2, 3, 1.0}});
  auto o = raw_options();
  o.rattlers = topology::RattlerPolicy::Remove;
  auto r = run(net, o);
  EXPECT_EQ(r.rattlers_removed, 2u);
  EXPECT_EQ(r.vertices, 0u);
  EXPECT_EQ(r.diagram(0).size(), 0u);
}

TEST_P(KnownNetworks, ZeroForceContactsNeverJoinClusters) {
  auto net = network_of({{1, 2, 2.0}, {3, 4, 1.0}, {2, 3, 0.0}});
  auto r = run(net, raw_options());
  EXPECT_EQ(r.diagram(0).essential, std::vector<double>({2.0, 1.0}));
  EXPECT_EQ(topology::betti_number(r.diagram(0), 0.0), 2u);
  EXPECT_EQ(r.contacts, 3u);
  EXPECT_EQ(r.edges, 2u);
}

TEST_P(KnownNetworks, MeanNormalisationDividesByTheMeanContactForce) {
  auto net = network_of({{1, 2, 5.0}, {3, 4, 3.0}, {2, 3, 1.0}});
  auto o = raw_options();
  o.normalize = topology::Normalization::Mean;
  auto r = run(net, o);
  EXPECT_DOUBLE_EQ(r.mean_force, 3.0);
  ASSERT_EQ(r.diagram(0).pairs.size(), 1u);
  EXPECT_DOUBLE_EQ(r.diagram(0).pairs[0].birth, 1.0);
  EXPECT_DOUBLE_EQ(r.diagram(0).pairs[0].death, 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(r.diagram(0).essential[0], 5.0 / 3.0);
}

TEST_P(KnownNetworks, EmptyNetworkHasEmptyDiagrams) {
  topology::ContactNetwork net(3);
  net.add_particle(1);
  auto r = run(net, raw_options());
  ASSERT_EQ(r.diagrams.size(), 3u);
  for (const auto& d : r.diagrams) EXPECT_EQ(d.size(), 0u);
}

TEST_P(KnownNetworks, EqualForcesGiveOnlyEssentialClasses) {
  // A square with all forces equal: everything appears at once.
  auto net = network_of({{1, 2, 1.0}, {2, 3, 1.0}, {3, 4, 1.0}, {4, 1, 1.0}});
  auto r = run(net, raw_options());
  EXPECT_TRUE(r.diagram(0).pairs.empty());
  EXPECT_EQ(r.diagram(0).essential, std::vector<double>({1.0}));
  EXPECT_EQ(r.diagram(1).essential, std::vector<double>({1.0}));
}

TEST_P(KnownNetworks, HugeSparseIdsAndIsolatedParticlesAreSafe) {
  // GUDHI's fast options need vertex ids 0..n-1 without gaps; the filtration
  // renumbers, so ids with huge gaps and particles that never enter are fine.
  topology::ContactNetwork net(3);
  const ParticleId big = 4'000'000'000'000'000'000;
  for (ParticleId id : {big, ParticleId{0}, big - 17, ParticleId{123456789}}) net.add_particle(id);
  net.add_contact(*net.find(big), *net.find(123456789), 2.0);
  net.add_contact(*net.find(123456789), *net.find(big - 17), 1.0);
  net.add_contact(*net.find(big - 17), *net.find(big), 0.5);
  auto r = run(net, raw_options());
  EXPECT_EQ(r.vertices, 3u);
  EXPECT_EQ(r.diagram(0).essential, std::vector<double>({2.0}));
  EXPECT_EQ(r.diagram(1).size(), 0u);
  EXPECT_EQ(r.diagram(2).size(), 0u);
}

INSTANTIATE_TEST_SUITE_P(Backends, KnownNetworks, ::testing::ValuesIn(topology::backend_names()),
                         [](const auto& info) { return info.param; });

TEST(Filtration, DuplicateContactsAreRejected) {
  auto net = network_of({{1, 2, 1.0}, {2, 1, 2.0}});
  try {
    topology::build_filtration(net, raw_options());
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "particles 1 and 2 are in contact twice");
  }
}

TEST(Filtration, OnlyTheNeededSkeletonIsRequested) {
  auto net = network_of({{1, 2, 1.0}, {2, 3, 2.0}, {3, 1, 3.0}}, 3);
  EXPECT_EQ(topology::build_filtration(net, raw_options(0)).max_simplex_dim, 1);
  EXPECT_EQ(topology::build_filtration(net, raw_options(1)).max_simplex_dim, 2);
  EXPECT_EQ(topology::build_filtration(net, raw_options()).max_simplex_dim, 3);
  auto o = raw_options();
  o.three_cycles = topology::ThreeCycles::Keep;
  EXPECT_EQ(topology::build_filtration(net, o).max_simplex_dim, 1);
  // Triangles are never built for H0 alone: the reference counts simplices.
  auto r = persistence_of(net, raw_options(0));
  EXPECT_EQ(r.simplices, 6u);  // 3 vertices + 3 edges, no triangle
}

TEST(Filtration, DimensionComesFromNetworkThenOptionThenDefault) {
  topology::ContactNetwork unknown;
  EXPECT_EQ(topology::resolve_dimensions(unknown, {}), std::make_pair(2, 1));
  topology::ContactNetwork three(3);
  EXPECT_EQ(topology::resolve_dimensions(three, {}), std::make_pair(3, 2));
  topology::FiltrationOptions o;
  o.dim = 2;
  EXPECT_EQ(topology::resolve_dimensions(three, o), std::make_pair(2, 1));
  o.max_hom = 3;
  EXPECT_THROW(topology::resolve_dimensions(three, o), InputError);
}

TEST(ContactNetwork, RejectsImpossibleContacts) {
  topology::ContactNetwork net(2);
  auto a = net.add_particle(1), b = net.add_particle(2);
  EXPECT_THROW(net.add_contact(a, a, 1.0), InputError);
  EXPECT_THROW(net.add_contact(a, b, -1.0), InputError);
  EXPECT_THROW(net.add_contact(a, b, std::nan("")), InputError);
  EXPECT_THROW(net.add_contact(a, b, INFINITY), InputError);
  EXPECT_THROW(net.add_contact(a, 7, 1.0), InputError);
  EXPECT_THROW(net.add_wall_contact(a, topology::Wall::ZPlus, 1.0), InputError);  // no z wall in 2D
  EXPECT_THROW(net.add_particle(1), InputError);
  EXPECT_THROW(net.add_particle(-4), InputError);
}

TEST(Filtration, TheFirstRepeatedContactIsNamed) {
  // Indices follow first appearance: 1 -> 0, 3 -> 1, 5 -> 2, 6 -> 3. The
  // 1-3 pair is the smaller, but the 5-6 twin is the first contact that
  // repeats an earlier one: the network's rule (first_repeated_contact), the
  // one the readers name too.
  auto net = network_of({{1, 3, 1.0}, {5, 6, 1.0}, {6, 5, 0.5}, {3, 1, 2.0}, {1, 5, 0.0}});
  try {
    topology::build_filtration(net, raw_options());
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "particles 5 and 6 are in contact twice");
  }
}

// Large enough for the radix sort of the edges, with heavy ties and zero
// forces: decreasing values, ties in (u, v) order, every positive contact once.
TEST(Filtration, EdgesAreSortedByValueThenVertices) {
  std::mt19937_64 rng(15);
  topology::ContactNetwork net(2);
  const std::size_t n = 3000;
  for (std::size_t p = 0; p < n; ++p) net.add_particle(static_cast<ParticleId>(n - p));  // ids backwards
  std::set<std::pair<std::size_t, std::size_t>> seen;
  std::size_t positive = 0;
  while (seen.size() < 12000) {
    std::size_t i = rng() % n, j = rng() % n;
    if (i == j || !seen.insert({std::min(i, j), std::max(i, j)}).second) continue;
    const double f = static_cast<double>(rng() % 7) * 0.25 + (rng() % 3 == 0 ? 1e-9 * static_cast<double>(rng() % 1000) : 0);
    positive += f > 0;
    net.add_contact(static_cast<ParticleIndex>(i), static_cast<ParticleIndex>(j), f);
  }
  auto options = raw_options();
  options.rattlers = topology::RattlerPolicy::Keep;
  const auto g = topology::build_filtration(net, options);
  ASSERT_EQ(g.edges.size(), positive);
  for (std::size_t e = 1; e < g.edges.size(); ++e) {
    const auto& x = g.edges[e - 1];
    const auto& y = g.edges[e];
    ASSERT_TRUE(x.value > y.value || (x.value == y.value && (x.u < y.u || (x.u == y.u && x.v < y.v)))) << e;
  }
  for (const auto& edge : g.edges) {
    ASSERT_LT(edge.u, edge.v);
    EXPECT_LE(edge.value, g.vertex_value[edge.u]);
    EXPECT_LE(edge.value, g.vertex_value[edge.v]);
  }
}

TEST(Resources, TheEstimateCountsTheNetworkAndTheFiltration) {
  auto net = network_of({{1, 2, 1.0}, {2, 3, 2.0}, {3, 1, 3.0}, {3, 4, 1.5}});
  const auto g = topology::build_filtration(net, raw_options());
  EXPECT_EQ(g.network_bytes, net.memory_bytes());
  EXPECT_GT(g.network_bytes, 4 * (2 * sizeof(ParticleIndex) + 3 * sizeof(Force)));
  const auto e = topology::estimate_complex(g, *topology::make_backend("native"));
  EXPECT_EQ(e.network_bytes, static_cast<double>(g.network_bytes));
  EXPECT_EQ(e.filtration_bytes, static_cast<double>(4 * sizeof(topology::FilteredEdge) +
                                                    4 * (sizeof(ParticleIndex) + sizeof(Force))));
  EXPECT_GT(e.backend_bytes, 0);
  EXPECT_EQ(e.bytes, e.network_bytes + e.filtration_bytes + e.backend_bytes);
  auto small = g;
  small.memory_budget = static_cast<std::size_t>(e.bytes) - 1;
  try {
    topology::check_memory_budget(small, *topology::make_backend("native"));
    FAIL() << "expected InputError";
  } catch (const InputError& ex) {
    const std::string what = ex.what();
    EXPECT_EQ(what.rfind("the native backend would need about ", 0), 0u) << what;
    EXPECT_NE(what.find("; network "), std::string::npos) << what;
    EXPECT_NE(what.find(", filtration "), std::string::npos) << what;
  }
  small.memory_budget = static_cast<std::size_t>(e.bytes) + 1;
  EXPECT_NO_THROW(topology::check_memory_budget(small, *topology::make_backend("native")));
}

// A backend that is neither gudhi nor native: the budget must hold it to its
// own estimate (the library asks the backend, it does not look at the name).
class FixedEstimateBackend final : public topology::PersistenceBackend {
public:
  explicit FixedEstimateBackend(double bytes) : bytes_(bytes) {}
  std::string_view name() const noexcept override { return "fixed"; }
  std::vector<Diagram> compute(const topology::FilteredGraph& graph, std::size_t*) const override {
    return topology::make_backend("native")->compute(graph);
  }
  double working_bytes(const topology::FilteredGraph&, const topology::ComplexEstimate& complex) const override {
    EXPECT_GT(complex.simplices, 0);  // the counts are there when the backend is asked
    return bytes_;
  }

private:
  double bytes_;
};

TEST(Resources, EachBackendReportsItsOwnEstimate) {
  auto net = network_of({{1, 2, 1.0}, {2, 3, 2.0}, {3, 1, 3.0}, {3, 4, 1.5}});
  const auto g = topology::build_filtration(net, raw_options());
  const FixedEstimateBackend small_backend(1000), huge_backend(1e12);
  EXPECT_EQ(topology::estimate_complex(g, small_backend).backend_bytes, 1000);
  const auto gudhi = topology::estimate_complex(g, *topology::make_backend("gudhi"));
  const auto native = topology::estimate_complex(g, *topology::make_backend("native"));
  EXPECT_NE(gudhi.backend_bytes, native.backend_bytes);
  EXPECT_EQ(gudhi.bytes - gudhi.backend_bytes, native.bytes - native.backend_bytes);
  auto budgeted = g;
  budgeted.memory_budget = std::size_t{1} << 30;
  EXPECT_NO_THROW(topology::compute_persistence(budgeted, small_backend));
  try {
    topology::compute_persistence(budgeted, huge_backend);
    FAIL() << "expected InputError";
  } catch (const InputError& ex) {
    EXPECT_EQ(std::string(ex.what()).rfind("the fixed backend would need about ", 0), 0u) << ex.what();
  }
}

TEST(ContactNetwork, WallNamesRoundTrip) {
  for (const char* name : {"x-", "x+", "y-", "y+", "z-", "z+"}) {
    auto wall = topology::parse_wall(name);
    ASSERT_TRUE(wall.has_value());
    EXPECT_EQ(topology::wall_name(*wall), name);
  }
  EXPECT_FALSE(topology::parse_wall("w+").has_value());
}

}  // namespace
}  // namespace forcenet::testing
