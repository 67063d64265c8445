// Network statistics on hand-built networks with answers worked out by hand,
// and on random networks against two independent counts of the clusters: B0
// from the persistence diagrams and Boost.Graph's connected_components.
#include <gtest/gtest.h>

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/connected_components.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

#include "forcenet/error.hpp"
#include "forcenet/topology/measures.hpp"
#include "forcenet/topology/network_stats.hpp"
#include "network_builders.hpp"
#include "random_networks.hpp"

namespace forcenet::testing {
namespace {

using namespace forcenet::topology;

StatsOptions raw_stats(WallRule walls = WallRule::Threshold) {
  StatsOptions o;
  o.filtration = raw_options();
  o.walls = walls;
  return o;
}

ClusterSummary summary_at(const ContactNetwork& net, Force t, const StatsOptions& o) {
  const auto g = build_stats_graph(net, o);
  const Force ts[] = {t};
  return cluster_summaries(g, ts).front();
}

// A chain 1-2-3-4-5 from wall x- to wall x+, and apart from it a chain 10-11-12.
ContactNetwork spanning_chain() {
  auto net = network_of({{1, 2, 2.0}, {2, 3, 3.0}, {3, 4, 1.0}, {4, 5, 2.0}, {10, 11, 5.0}, {11, 12, 5.0}});
  net.add_wall_contact(*net.find(1), Wall::XMinus, 4.0);
  net.add_wall_contact(*net.find(5), Wall::XPlus, 4.0);
  return net;
}

TEST(NetworkStats, SpanningChainPercolates) {
  const auto net = spanning_chain();
  const auto s = summary_at(net, 0.0, raw_stats());
  EXPECT_EQ(s.particles, 8u);
  EXPECT_EQ(s.clusters, 2u);
  EXPECT_EQ(s.percolating_clusters, 1u);
  EXPECT_EQ(s.percolating_axes, 1u);  // x
  EXPECT_EQ(axes_name(s.percolating_axes), "x");
  EXPECT_EQ(s.percolating_particles, 5u);
  EXPECT_DOUBLE_EQ(s.percolating_fraction(), 5.0 / 8);
  // The only non-percolating cluster has 3 particles: both means are 3.
  EXPECT_EQ(s.finite_clusters, 1u);
  EXPECT_DOUBLE_EQ(s.mean_size, 3.0);
  EXPECT_DOUBLE_EQ(s.plain_mean_size, 3.0);
  EXPECT_DOUBLE_EQ(s.mean_size_fraction(), 3.0 / 8);
  EXPECT_EQ(s.largest_cluster, 5u);

  const auto g = build_stats_graph(net, raw_stats());
  const auto list = clusters(g, 0.0);
  ASSERT_EQ(list.size(), 2u);
  EXPECT_EQ(net.id(list[0].first_particle), 1);
  EXPECT_TRUE(list[0].percolating());
  EXPECT_EQ(list[0].walls, (1u << 0) | (1u << 1));
  EXPECT_FALSE(list[1].percolating());
  EXPECT_EQ(list[1].walls, 0u);
}

TEST(NetworkStats, BreakingTheChainEndsPercolation) {
  const auto net = spanning_chain();
  // At t = 1 the contact 3-4 (force 1, not > 1) is gone: 1-2-3 touches x- only, 4-5 x+ only.
  const auto s = summary_at(net, 1.0, raw_stats());
  EXPECT_EQ(s.clusters, 3u);
  EXPECT_EQ(s.percolating_clusters, 0u);
  EXPECT_EQ(s.percolating_particles, 0u);
  EXPECT_EQ(axes_name(s.percolating_axes), "none");
  EXPECT_EQ(s.finite_clusters, 3u);
  // Sizes 3, 2, 3: sum s^2 / sum s = 22 / 8, plain mean 8 / 3.
  EXPECT_DOUBLE_EQ(s.mean_size, 22.0 / 8);
  EXPECT_DOUBLE_EQ(s.plain_mean_size, 8.0 / 3);
}

TEST(NetworkStats, ClusterTouchingOneWallDoesNotPercolate) {
  // Three particles on wall x-, one on y+: never two opposite walls.
  auto net = network_of({{1, 2, 1.0}, {2, 3, 1.0}, {3, 4, 1.0}});
  net.add_wall_contact(*net.find(1), Wall::XMinus, 1.0);
  net.add_wall_contact(*net.find(2), Wall::XMinus, 1.0);
  net.add_wall_contact(*net.find(3), Wall::XMinus, 1.0);
  net.add_wall_contact(*net.find(4), Wall::YPlus, 1.0);
  const auto s = summary_at(net, 0.0, raw_stats());
  EXPECT_EQ(s.clusters, 1u);
  EXPECT_EQ(s.percolating_clusters, 0u);
  EXPECT_EQ(s.finite_clusters, 1u);
  EXPECT_DOUBLE_EQ(s.mean_size, 4.0);
  const auto g = build_stats_graph(net, raw_stats());
  EXPECT_EQ(clusters(g, 0.0).front().walls, (1u << 0) | (1u << 3));
}

TEST(NetworkStats, WallContactsObeyTheThresholdUnlessToldOtherwise) {
  auto net = network_of({{1, 2, 3.0}, {2, 3, 3.0}});
  net.add_wall_contact(*net.find(1), Wall::YMinus, 0.5);
  net.add_wall_contact(*net.find(3), Wall::YPlus, 3.0);
  EXPECT_EQ(summary_at(net, 0.0, raw_stats()).percolating_axes, 2u);  // y
  EXPECT_EQ(summary_at(net, 1.0, raw_stats()).percolating_clusters, 0u);
  EXPECT_EQ(summary_at(net, 1.0, raw_stats(WallRule::Any)).percolating_axes, 2u);
  // Above every contact there is no cluster, whatever the walls.
  EXPECT_EQ(summary_at(net, 3.0, raw_stats(WallRule::Any)).clusters, 0u);
}

TEST(NetworkStats, PercolationAlongZAndTwoAxes) {
  // 3D: the path 1-2-3 from z- to z+, and a branch 2-4-5 that later gets 4 on x- and 5 on x+.
  auto net = network_of({{1, 2, 1.0}, {2, 3, 1.0}, {2, 4, 1.0}, {4, 5, 1.0}}, 3);
  net.add_wall_contact(*net.find(1), Wall::ZMinus, 1.0);
  net.add_wall_contact(*net.find(3), Wall::ZPlus, 1.0);
  auto s = summary_at(net, 0.0, raw_stats());
  EXPECT_EQ(axes_name(s.percolating_axes), "z");
  net.add_wall_contact(*net.find(4), Wall::XMinus, 1.0);
  net.add_wall_contact(*net.find(5), Wall::XPlus, 1.0);
  s = summary_at(net, 0.0, raw_stats());
  EXPECT_EQ(axes_name(s.percolating_axes), "xz");
  EXPECT_EQ(s.percolating_clusters, 1u);
  EXPECT_EQ(s.finite_clusters, 0u);
  EXPECT_EQ(s.mean_size, 0.0);
}

TEST(NetworkStats, TwoPercolatingClustersBothCount) {
  auto net = network_of({{1, 2, 1.0}, {3, 4, 1.0}, {5, 6, 1.0}});
  for (ParticleId a : {1, 3}) net.add_wall_contact(*net.find(a), Wall::XMinus, 1.0);
  for (ParticleId b : {2, 4}) net.add_wall_contact(*net.find(b), Wall::XPlus, 1.0);
  const auto s = summary_at(net, 0.0, raw_stats());
  EXPECT_EQ(s.percolating_clusters, 2u);
  EXPECT_EQ(s.percolating_particles, 4u);
  EXPECT_EQ(s.finite_clusters, 1u);
  EXPECT_DOUBLE_EQ(s.plain_mean_size, 2.0);
}

TEST(NetworkStats, RattlersAreDroppedAndAWallContactCanSaveAParticle) {
  // Default options. 1 touches 2 and wall x- (2 contacts: kept); 5 touches only 4
  // (a rattler); 6 touches only wall x+ (a rattler, so x+ is never reached).
  auto net = network_of({{1, 2, 1.0}, {2, 3, 1.0}, {3, 4, 1.0}, {4, 5, 1.0}});
  net.add_particle(6);
  net.add_wall_contact(*net.find(1), Wall::XMinus, 1.0);
  net.add_wall_contact(*net.find(6), Wall::XPlus, 1.0);
  StatsOptions o;  // mean normalisation, rattlers removed
  const auto g = build_stats_graph(net, o);
  EXPECT_EQ(g.graph.rattlers_removed, 2u);
  EXPECT_EQ(g.wall_contacts.size(), 1u);
  const auto s = summary_at(net, 0.0, o);
  EXPECT_EQ(s.percolating_clusters, 0u);
  EXPECT_EQ(s.particles, 6u);  // N counts the rattlers
  EXPECT_EQ(s.particles_in_clusters, 4u);
  EXPECT_EQ(s.clusters, 1u);
  EXPECT_EQ(clusters(g, 0.0).front().walls, 1u);
  const auto z = contact_number(g);
  EXPECT_EQ(z.particles, 4u);
  EXPECT_EQ(z.contacts, 3u);
  EXPECT_DOUBLE_EQ(z.z, 6.0 / 4);
}

TEST(NetworkStats, ShapeOfAPathAndALoop) {
  // A path of 5 particles (4 contacts) and a loop of 6 (6 contacts).
  auto net = network_of({{1, 2, 1.0}, {2, 3, 1.0}, {3, 4, 1.0}, {4, 5, 1.0},
                         {11, 12, 1.0}, {12, 13, 1.0}, {13, 14, 1.0}, {14, 15, 1.0}, {15, 16, 1.0}, {16, 11, 1.0}});
  const auto g = build_stats_graph(net, raw_stats());
  const auto list = clusters(g, 0.0);
  ASSERT_EQ(list.size(), 2u);
  EXPECT_DOUBLE_EQ(list[0].shape(), 4.0 / 5);
  EXPECT_DOUBLE_EQ(list[1].shape(), 1.0);
  const auto s = summary_at(net, 0.0, raw_stats());
  EXPECT_DOUBLE_EQ(s.shape, 10.0 / 11);                      // pooled: 10 contacts, 11 particles
  EXPECT_DOUBLE_EQ(s.shape_cluster_mean, (0.8 + 1.0) / 2);  // mean over the two clusters
  // No cluster at all: S_p bar = 0.
  EXPECT_EQ(summary_at(net, 1.0, raw_stats()).shape, 0.0);
  EXPECT_EQ(summary_at(net, 1.0, raw_stats()).shape_cluster_mean, 0.0);
}

TEST(NetworkStats, ShapeCountsEveryContactOfAClusterAboveTheThreshold) {
  // A triangle 1-2-3 with a weak chord-free tail 3-4: at t = 1.5 only the triangle.
  const auto net = network_of({{1, 2, 2.0}, {2, 3, 2.0}, {3, 1, 2.0}, {3, 4, 1.0}});
  const auto g = build_stats_graph(net, raw_stats());
  EXPECT_DOUBLE_EQ(clusters(g, 0.0).front().shape(), 4.0 / 4);
  EXPECT_DOUBLE_EQ(clusters(g, 1.5).front().shape(), 3.0 / 3);
  EXPECT_EQ(clusters(g, 1.5).front().particles, 3u);
}

TEST(NetworkStats, EnsembleShapeParameterFollowsThePapersRule) {
  const double half_zero[] = {0.0, 1.2, 0.0, 1.4};
  EXPECT_EQ(ensemble_shape_parameter(half_zero), 0.0);
  const double few_zero[] = {0.0, 1.2, 1.4};
  EXPECT_DOUBLE_EQ(ensemble_shape_parameter(few_zero), 1.3);
  const double none_zero[] = {0.9, 1.1};
  EXPECT_DOUBLE_EQ(ensemble_shape_parameter(none_zero), 1.0);
  EXPECT_THROW(ensemble_shape_parameter({}), InputError);
}

// A d-dimensional periodic lattice (a torus) of side L: every particle has 2d contacts.
ContactNetwork torus(int d, int side) {
  ContactNetwork net(d);
  const int n = d == 2 ? side * side : side * side * side;
  for (int p = 0; p < n; ++p) net.add_particle(p);
  auto index = [&](int x, int y, int z) { return static_cast<ParticleIndex>(((z * side) + y) * side + x); };
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> force(0.1, 2.0);
  for (int z = 0; z < (d == 3 ? side : 1); ++z)
    for (int y = 0; y < side; ++y)
      for (int x = 0; x < side; ++x) {
        net.add_contact(index(x, y, z), index((x + 1) % side, y, z), force(rng));
        net.add_contact(index(x, y, z), index(x, (y + 1) % side, z), force(rng));
        if (d == 3) net.add_contact(index(x, y, z), index(x, y, (z + 1) % side), force(rng));
      }
  return net;
}

TEST(NetworkStats, PhiCOfRegularGraphsIsOneOverKMinusOne) {
  for (int d : {2, 3}) {
    const auto net = torus(d, 5);
    const auto z = contact_number(build_stats_graph(net));  // default options: nothing is a rattler
    const double k = 2.0 * d;
    EXPECT_DOUBLE_EQ(z.z, k) << d;
    EXPECT_DOUBLE_EQ(z.k2, k * k) << d;
    EXPECT_NEAR(z.phi_c, 1.0 / (k - 1), 1e-15) << d;  // 1/3 in 2D, 1/5 in 3D
  }
  // A ring: k = 2, phi_c = 1.
  const auto ring = network_of({{1, 2, 1.0}, {2, 3, 1.0}, {3, 4, 1.0}, {4, 1, 1.0}});
  EXPECT_DOUBLE_EQ(contact_number(build_stats_graph(ring)).phi_c, 1.0);
}

TEST(NetworkStats, ContactNumberMomentsOfAnIrregularGraph) {
  // A path 1-2-3-4 with rattlers kept: degrees 1 2 2 1, <k> = 1.5, <k^2> = 2.5, phi_c = 1.5.
  const auto path = network_of({{1, 2, 1.0}, {2, 3, 0.0}, {3, 4, 3.0}});
  const auto g = build_stats_graph(path, raw_stats());
  auto z = contact_number(g);
  EXPECT_EQ(z.contacts, 3u);
  EXPECT_DOUBLE_EQ(z.z, 1.5);
  EXPECT_DOUBLE_EQ(z.k2, 2.5);
  EXPECT_DOUBLE_EQ(z.phi_c, 1.5);
  // At t = 0 the zero-force contact is gone: degrees 1 1 1 1, so phi_c is undefined.
  z = contact_number(g, 0.0);
  EXPECT_EQ(z.contacts, 2u);
  EXPECT_DOUBLE_EQ(z.z, 1.0);
  EXPECT_TRUE(std::isnan(z.phi_c));
  // At t = 1: only 3-4, still averaged over all 4 particles.
  z = contact_number(g, 1.0);
  EXPECT_EQ(z.contacts, 1u);
  EXPECT_DOUBLE_EQ(z.z, 0.5);
  EXPECT_THROW(contact_number(g, -1.0), InputError);
}

TEST(NetworkStats, AgreesWithTheFiltrationOnContactsAndScale) {
  RandomNetworkSpec spec;
  spec.particles = 80;
  spec.isolated = 3;
  spec.zero_force_fraction = 0.1;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const auto net = random_contact_network(spec, seed);
    const auto g = build_stats_graph(net);
    const auto z = contact_number(g);
    EXPECT_EQ(z.contacts, g.graph.contacts);
    EXPECT_EQ(z.particles, net.particle_count() - g.graph.rattlers_removed);
    ASSERT_EQ(g.contact_values.size(), g.graph.contacts);
    if (g.graph.contacts == 0) continue;
    // Mean-normalised: the normalised forces average to 1.
    double sum = 0;
    for (double f : g.contact_values) sum += f;
    EXPECT_NEAR(sum / static_cast<double>(g.contact_values.size()), 1.0, 1e-12) << seed;
  }
}

// Cluster sizes and contact counts of the graph of edges > t, by Boost.Graph.
std::vector<std::pair<std::size_t, std::size_t>> boost_clusters(const StatsGraph& g, Force t) {
  using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS>;
  Graph graph(g.graph.vertex_count());
  std::vector<unsigned char> used(g.graph.vertex_count(), 0);
  for (const auto& e : g.graph.edges)
    if (e.value > t) {
      boost::add_edge(e.u, e.v, graph);
      used[e.u] = used[e.v] = 1;
    }
  std::vector<int> component(g.graph.vertex_count());
  boost::connected_components(graph, component.data());
  std::map<int, std::pair<std::size_t, std::size_t>> by_component;
  for (std::size_t v = 0; v < component.size(); ++v)
    if (used[v]) ++by_component[component[v]].first;
  for (const auto& e : g.graph.edges)
    if (e.value > t) ++by_component[component[e.u]].second;
  std::vector<std::pair<std::size_t, std::size_t>> out;
  for (const auto& [c, se] : by_component) out.push_back(se);
  std::sort(out.begin(), out.end());
  return out;
}

TEST(NetworkStats, ClusterCountsEqualB0AndBoostComponentsOnRandomNetworks) {
  std::size_t checked = 0;
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    RandomNetworkSpec spec;
    spec.dim = seed % 3 == 0 ? 3 : 2;
    spec.particles = 40 + seed % 50;
    spec.mean_degree = 2.0 + static_cast<double>(seed % 4);
    spec.forces = seed % 4 == 1 ? ForceLaw::Ties : ForceLaw::Exponential;
    spec.pieces = 1 + seed % 3;
    spec.isolated = seed % 5;
    spec.zero_force_fraction = seed % 2 ? 0.05 : 0.0;
    const auto net = random_contact_network(spec, seed);
    StatsOptions o;
    if (seed % 7 == 0) o.filtration.rattlers = RattlerPolicy::Keep;
    if (seed % 5 == 0) o.filtration.normalize = Normalization::None;
    const auto g = build_stats_graph(net, o);
    FiltrationOptions f = o.filtration;
    f.max_hom = 0;
    const auto result = persistence_of(net, f);

    // Every edge value (ties included: f > t is strict), a value just below, 0 and a grid.
    std::vector<Force> thresholds = {0.0};
    for (const auto& e : g.graph.edges) {
      thresholds.push_back(e.value);
      thresholds.push_back(std::nextafter(e.value, 0.0));
    }
    for (double t = 0.05; t < 4; t += 0.25) thresholds.push_back(t);
    const auto summaries = cluster_summaries(g, thresholds);
    ASSERT_EQ(summaries.size(), thresholds.size());
    for (std::size_t k = 0; k < thresholds.size(); ++k) {
      const Force t = thresholds[k];
      ASSERT_EQ(summaries[k].threshold, t);
      ASSERT_EQ(summaries[k].clusters, betti_number(result.diagram(0), t)) << "seed " << seed << " t " << t;
      if (k % 7 != 0) continue;  // the Boost cross-check on a sample of thresholds
      const auto list = clusters(g, t);
      std::vector<std::pair<std::size_t, std::size_t>> ours;
      for (const auto& c : list) ours.emplace_back(c.particles, c.contacts);
      std::sort(ours.begin(), ours.end());
      ASSERT_EQ(ours, boost_clusters(g, t)) << "seed " << seed << " t " << t;
      ASSERT_EQ(summarize_clusters(list, net.particle_count(), t).shape, summaries[k].shape);
      ++checked;
    }
  }
  EXPECT_GT(checked, 1000u);
}

// The whole summary recomputed from scratch: components by Boost.Graph, walls
// from the raw network's wall contacts (kept particles, force / scale > t).
ClusterSummary brute_force_summary(const ContactNetwork& net, const StatsGraph& g, Force t, WallRule rule) {
  using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS>;
  const auto n = g.graph.vertex_count();
  Graph graph(n);
  std::vector<unsigned char> used(n, 0);
  for (const auto& e : g.graph.edges)
    if (e.value > t) {
      boost::add_edge(e.u, e.v, graph);
      used[e.u] = used[e.v] = 1;
    }
  std::vector<int> component(n);
  boost::connected_components(graph, component.data());
  std::map<ParticleIndex, std::size_t> vertex_of;
  for (std::size_t v = 0; v < n; ++v) vertex_of[g.graph.vertex_particle[v]] = v;
  struct Totals {
    std::size_t s = 0, e = 0;
    unsigned walls = 0;
  };
  std::map<int, Totals> totals;
  for (std::size_t v = 0; v < n; ++v)
    if (used[v]) ++totals[component[v]].s;
  for (const auto& e : g.graph.edges)
    if (e.value > t) ++totals[component[e.u]].e;
  const auto degree = net.degrees(true);
  for (std::size_t c = 0; c < net.wall_contact_count(); ++c) {
    const auto p = net.wall_contact_particle(c);
    if (degree[p] < 2 || !vertex_of.count(p)) continue;  // rattler, or never a vertex
    const auto v = vertex_of[p];
    if (!used[v]) continue;
    if (rule == WallRule::Threshold && !(net.wall_contact_force(c) / g.graph.scale > t)) continue;
    totals[component[v]].walls |= 1u << static_cast<unsigned>(net.wall_contact_wall(c));
  }
  ClusterSummary s;
  s.particles = net.particle_count();
  double sum = 0, sum2 = 0, shapes = 0;
  for (const auto& [id, c] : totals) {
    ++s.clusters;
    s.particles_in_clusters += c.s;
    s.contacts_in_clusters += c.e;
    shapes += static_cast<double>(c.e) / static_cast<double>(c.s);
    const bool spans = (c.walls & 3u) == 3u || (c.walls & 12u) == 12u || (c.walls & 48u) == 48u;
    if (spans) {
      ++s.percolating_clusters;
      s.percolating_particles += c.s;
    } else {
      ++s.finite_clusters;
      sum += static_cast<double>(c.s);
      sum2 += static_cast<double>(c.s) * static_cast<double>(c.s);
    }
  }
  s.mean_size = s.finite_clusters ? sum2 / sum : 0;
  s.plain_mean_size = s.finite_clusters ? sum / static_cast<double>(s.finite_clusters) : 0;
  s.shape = s.clusters ? static_cast<double>(s.contacts_in_clusters) / static_cast<double>(s.particles_in_clusters) : 0;
  s.shape_cluster_mean = s.clusters ? shapes / static_cast<double>(s.clusters) : 0;
  return s;
}

TEST(NetworkStats, PercolationAndSizesMatchABruteForceOnRandomNetworksWithWalls) {
  std::size_t percolating = 0, not_percolating = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    RandomNetworkSpec spec;
    spec.dim = seed % 2 ? 2 : 3;
    spec.particles = 60 + seed % 40;
    spec.mean_degree = 2.5 + static_cast<double>(seed % 3);
    spec.forces = seed % 3 == 0 ? ForceLaw::Ties : ForceLaw::Exponential;
    spec.pieces = 1 + seed % 2;
    auto net = random_contact_network(spec, seed);
    // Random wall contacts with forces like the contacts': about one particle in six.
    std::mt19937_64 rng(seed * 977);
    std::exponential_distribution<double> force(1.0);
    const int walls = spec.dim == 2 ? 4 : 6;
    for (ParticleIndex p = 0; p < net.particle_count(); ++p)
      if (rng() % 6 == 0) net.add_wall_contact(p, static_cast<Wall>(rng() % walls), force(rng));
    for (WallRule rule : {WallRule::Threshold, WallRule::Any}) {
      StatsOptions o;
      o.walls = rule;
      const auto g = build_stats_graph(net, o);
      std::vector<Force> thresholds;
      for (double t = 0; t <= 3; t += 0.1) thresholds.push_back(t);
      const auto summaries = cluster_summaries(g, thresholds);
      for (std::size_t k = 0; k < thresholds.size(); ++k) {
        const auto want = brute_force_summary(net, g, thresholds[k], rule);
        const auto& got = summaries[k];
        const auto where = "seed " + std::to_string(seed) + " t " + std::to_string(thresholds[k]);
        ASSERT_EQ(got.clusters, want.clusters) << where;
        ASSERT_EQ(got.percolating_clusters, want.percolating_clusters) << where;
        ASSERT_EQ(got.percolating_particles, want.percolating_particles) << where;
        ASSERT_EQ(got.finite_clusters, want.finite_clusters) << where;
        ASSERT_DOUBLE_EQ(got.mean_size, want.mean_size) << where;
        ASSERT_DOUBLE_EQ(got.plain_mean_size, want.plain_mean_size) << where;
        ASSERT_DOUBLE_EQ(got.shape, want.shape) << where;
        ASSERT_NEAR(got.shape_cluster_mean, want.shape_cluster_mean, 1e-12) << where;
        (got.percolating_clusters ? percolating : not_percolating) += 1;
      }
    }
  }
  // Both outcomes occur often enough for the comparison to mean something.
  EXPECT_GT(percolating, 200u);
  EXPECT_GT(not_percolating, 200u);
}

TEST(NetworkStats, SummariesDoNotDependOnTheOrderOfThresholds) {
  const auto net = spanning_chain();
  const auto g = build_stats_graph(net, raw_stats());
  const Force up[] = {0.0, 1.0, 2.0, 4.0, 6.0};
  const Force shuffled[] = {2.0, 6.0, 0.0, 4.0, 1.0, 2.0};
  const auto a = cluster_summaries(g, up);
  const auto b = cluster_summaries(g, shuffled);
  const std::size_t map[] = {2, 4, 0, 3, 1, 2};
  for (std::size_t k = 0; k < std::size(shuffled); ++k) {
    EXPECT_EQ(b[k].threshold, a[map[k]].threshold);
    EXPECT_EQ(b[k].clusters, a[map[k]].clusters);
    EXPECT_EQ(b[k].percolating_particles, a[map[k]].percolating_particles);
    EXPECT_EQ(b[k].mean_size, a[map[k]].mean_size);
  }
  EXPECT_EQ(a[3].clusters, 1u);  // t = 4: only 10-11-12 (forces 5)
  EXPECT_EQ(a[4].clusters, 0u);
  const Force bad[] = {1.0, -0.5};
  EXPECT_THROW(cluster_summaries(g, bad), InputError);
  EXPECT_THROW(clusters(g, std::nan("")), InputError);
}

double integral(const Histogram& h) {
  double sum = 0;
  for (std::size_t k = 0; k < h.counts.size(); ++k) sum += h.density[k] * (h.edges[k + 1] - h.edges[k]);
  return sum;
}

TEST(NetworkStats, ForcePdfIntegratesToOne) {
  RandomNetworkSpec spec;
  spec.particles = 300;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const auto g = build_stats_graph(random_contact_network(spec, seed));
    for (std::size_t bins : {1u, 7u, 50u}) {
      const auto h = force_pdf(g, {bins, std::nullopt, std::nullopt});
      ASSERT_EQ(h.edges.size(), bins + 1);
      EXPECT_EQ(h.edges.front(), 0.0);
      EXPECT_EQ(h.edges.back(), *std::max_element(g.contact_values.begin(), g.contact_values.end()));
      EXPECT_EQ(h.total, g.contact_values.size());
      EXPECT_EQ(h.below + h.above, 0u);
      EXPECT_NEAR(integral(h), 1.0, 1e-12) << seed << " " << bins;
    }
  }
}

TEST(NetworkStats, HistogramBinsAreHalfOpenAndTheLastIsClosed) {
  const double values[] = {0.0, 0.5, 1.0, 1.5, 2.0, 2.0, 2.5, -1.0};
  HistogramOptions o;
  o.bins = 4;
  o.lo = 0.0;
  o.hi = 2.0;
  const auto h = histogram(values, o);
  EXPECT_EQ(h.edges, (std::vector<double>{0.0, 0.5, 1.0, 1.5, 2.0}));
  EXPECT_EQ(h.counts, (std::vector<std::size_t>{1, 1, 1, 3}));
  EXPECT_EQ(h.below, 1u);
  EXPECT_EQ(h.above, 1u);
  EXPECT_EQ(h.total, 8u);
  EXPECT_DOUBLE_EQ(h.density[3], 3.0 / (8 * 0.5));
  EXPECT_NEAR(integral(h), 6.0 / 8, 1e-15);  // the in-range fraction
  // All values zero: the range is [0, 1].
  const double zeros[] = {0.0, 0.0};
  const auto z = histogram(zeros, {2, std::nullopt, std::nullopt});
  EXPECT_EQ(z.edges.back(), 1.0);
  EXPECT_EQ(z.counts, (std::vector<std::size_t>{2, 0}));
  EXPECT_NEAR(integral(z), 1.0, 1e-15);
  // No value: zero density, no error.
  EXPECT_EQ(histogram({}, {3, std::nullopt, std::nullopt}).total, 0u);
  EXPECT_THROW(histogram(values, {0, std::nullopt, std::nullopt}), InputError);
  EXPECT_THROW(histogram(values, {3, 2.0, 1.0}), InputError);
  const double bad[] = {1.0, std::nan("")};
  EXPECT_THROW(histogram(bad), InputError);
}

TEST(NetworkStats, JammingFitFindsTheInflectionOfANoisyTanh) {
  // Z rises from 2.2 to 4.0 around rho_J = 0.842 with width 0.008; noise sd 0.05.
  const double rho_j = 0.842, width = 0.008;
  double worst = 0;
  for (std::uint64_t seed = 1; seed <= 25; ++seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> noise(0.0, 0.05);
    std::vector<double> rho, z;
    for (int k = 0; k <= 30; ++k) {
      const double r = 0.78 + 0.004 * k;
      rho.push_back(r);
      z.push_back(3.1 + 0.9 * std::tanh((r - rho_j) / width) + noise(rng));
    }
    const auto fit = fit_jamming(rho, z);
    worst = std::max(worst, std::abs(fit.rho_j - rho_j));
    EXPECT_TRUE(fit.bracketed);
    EXPECT_NEAR(fit.amplitude, 0.9, 0.1);
    EXPECT_NEAR(fit.rms_residual, 0.05, 0.025);
  }
  EXPECT_LT(worst, 0.002);
}

TEST(NetworkStats, JammingFitIsExactOnCleanDataInAnyOrderWithRepeats) {
  std::vector<double> rho, z;
  for (int k = 0; k <= 20; ++k)
    for (int rep = 0; rep < 2; ++rep) {
      const double r = 0.90 - 0.006 * k;  // decreasing, each rho twice
      rho.push_back(r);
      z.push_back(1.0 + 2.0 * std::tanh((r - 0.8337) / 0.01));
    }
  const auto fit = fit_jamming(rho, z);
  EXPECT_NEAR(fit.rho_j, 0.8337, 1e-6);
  EXPECT_NEAR(fit.width, 0.01, 1e-5);
  EXPECT_NEAR(fit.base, 1.0, 1e-4);
  EXPECT_NEAR(fit.amplitude, 2.0, 1e-4);
}

TEST(NetworkStats, JammingFitRejectsWhatItCannotFit) {
  const double rho[] = {0.80, 0.81, 0.82, 0.83, 0.84, 0.85};
  const double falling[] = {4.0, 3.9, 3.0, 2.5, 2.1, 2.0};
  EXPECT_THROW(fit_jamming(rho, falling), InputError);
  const double few[] = {1, 2, 3, 4};
  EXPECT_THROW(fit_jamming(std::span<const double>(rho, 4), few), InputError);
  const double rising[] = {2.0, 2.0, 2.1, 3.5, 3.9, 4.0};
  EXPECT_THROW(fit_jamming(std::span<const double>(rho, 5), rising), InputError);  // lengths differ
  const double repeated[] = {0.8, 0.8, 0.8, 0.9, 0.9};
  EXPECT_THROW(fit_jamming(repeated, std::span<const double>(rising, 5)), InputError);
  const double with_nan[] = {2.0, 2.0, std::nan(""), 3.5, 3.9, 4.0};
  EXPECT_THROW(fit_jamming(rho, with_nan), InputError);
  // Jamming at the last point is found but not bracketed.
  const double late[] = {2.0, 2.0, 2.0, 2.0, 2.0, 4.0};
  const auto fit = fit_jamming(rho, late);
  EXPECT_FALSE(fit.bracketed);
  EXPECT_GT(fit.rho_j, 0.84);
}

TEST(NetworkStats, PercolationOnsetFirstAndStable) {
  // Unsorted; percolates at 0.83, not at 0.84, then from 0.85 on.
  const double rho[] = {0.86, 0.80, 0.84, 0.83, 0.85, 0.82};
  const double frac[] = {0.9, 0.0, 0.0, 0.4, 0.7, 0.0};
  const auto onset = percolation_onset(rho, frac);
  EXPECT_EQ(onset.first, 0.83);
  EXPECT_EQ(onset.stable, 0.85);
  const double none[] = {0, 0, 0, 0, 0, 0};
  EXPECT_FALSE(percolation_onset(rho, none).first);
  EXPECT_FALSE(percolation_onset(rho, none).stable);
  const double all[] = {1, 1, 1, 1, 1, 1};
  EXPECT_EQ(percolation_onset(rho, all).first, 0.80);
  EXPECT_EQ(percolation_onset(rho, all).stable, 0.80);
  // Two realizations at 0.85, one of them not percolating: stable from 0.86.
  const double rho2[] = {0.84, 0.85, 0.85, 0.86};
  const double frac2[] = {0.0, 0.5, 0.0, 0.6};
  EXPECT_EQ(percolation_onset(rho2, frac2).first, 0.85);
  EXPECT_EQ(percolation_onset(rho2, frac2).stable, 0.86);
  EXPECT_THROW(percolation_onset(rho2, std::span<const double>(frac2, 3)), InputError);
}

TEST(NetworkStats, PercolationOnsetOfASeriesOfSnapshots) {
  // A compression series of a chain 1-2-3-4 from x- to x+ whose middle contact
  // carries no force until the fourth snapshot: it spans only from then on.
  std::vector<double> rho, frac;
  for (int k = 0; k < 6; ++k) {
    auto net = network_of({{1, 2, 1.0}, {2, 3, k >= 3 ? 1.0 : 0.0}, {3, 4, 1.0}});
    net.add_wall_contact(*net.find(1), Wall::XMinus, 1.0);
    net.add_wall_contact(*net.find(4), Wall::XPlus, 1.0);
    const Force zero[] = {0.0};
    const auto stats = network_statistics(net, {}, zero);
    rho.push_back(0.80 + 0.01 * k);
    frac.push_back(stats.clusters.front().percolating_fraction());
  }
  const auto onset = percolation_onset(rho, frac);
  EXPECT_EQ(onset.first, rho[3]);
  EXPECT_EQ(onset.stable, rho[3]);
}

// A W x W square lattice whose bonds are present with probability p, with
// walls on its four sides: a compression run in miniature, where p plays the
// part of the contact probability rising with rho.
ContactNetwork bond_lattice(int side, double p, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  ContactNetwork net(2);
  for (int k = 0; k < side * side; ++k) net.add_particle(k);
  auto at = [&](int x, int y) { return static_cast<ParticleIndex>(y * side + x); };
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x) {
      if (x + 1 < side && unit(rng) < p) net.add_contact(at(x, y), at(x + 1, y), 0.2 + unit(rng));
      if (y + 1 < side && unit(rng) < p) net.add_contact(at(x, y), at(x, y + 1), 0.2 + unit(rng));
    }
  for (int k = 0; k < side; ++k) {
    net.add_wall_contact(at(0, k), Wall::XMinus, 1.0);
    net.add_wall_contact(at(side - 1, k), Wall::XPlus, 1.0);
    net.add_wall_contact(at(k, 0), Wall::YMinus, 1.0);
    net.add_wall_contact(at(k, side - 1), Wall::YPlus, 1.0);
  }
  return net;
}

TEST(NetworkStats, RunStatisticsOfASeriesGiveRhoJAndRhoP) {
  // p(rho) rises as a tanh centred on rho = 0.84, where p = 1/2, the bond
  // percolation threshold of the square lattice: Z(rho) inflects there and a
  // spanning cluster appears near there.
  std::vector<Snapshot> run;
  for (int k = 0; k <= 40; ++k) {
    const double rho = 0.80 + 0.002 * k;
    const double p = 0.5 + 0.45 * std::tanh((rho - 0.84) / 0.012);
    Snapshot s{bond_lattice(40, p, 100 + static_cast<std::uint64_t>(k)), "stage " + std::to_string(k)};
    s.packing_fraction = rho;
    s.realization = 3;
    run.push_back(std::move(s));
  }
  VectorSnapshotSource source(std::move(run));
  StatsOptions o;
  o.walls = WallRule::Any;  // every wall contact counts: percolation is the geometry alone
  const Force zero[] = {0.0};
  const auto table = run_statistics(source, o, zero);
  ASSERT_EQ(table.size(), 41u);
  EXPECT_EQ(table[7].label, "stage 7");
  EXPECT_EQ(table[7].realization, 3);
  std::vector<double> rho, z, per;
  for (const auto& row : table) {
    rho.push_back(*row.packing_fraction);
    z.push_back(row.stats.contact_number.z);
    per.push_back(row.stats.clusters.front().percolating_fraction());
  }
  const auto fit = fit_jamming(rho, z);
  EXPECT_TRUE(fit.bracketed);
  EXPECT_NEAR(fit.rho_j, 0.84, 0.004);
  const auto onset = percolation_onset(rho, per);
  ASSERT_TRUE(onset.first);
  ASSERT_TRUE(onset.stable);
  EXPECT_NEAR(*onset.first, 0.84, 0.01);
  EXPECT_GE(*onset.stable, *onset.first);
  EXPECT_EQ(per.front(), 0.0);
  EXPECT_GT(per.back(), 0.9);
}

TEST(NetworkStats, DuplicateContactsAreRejectedAsByTheFiltration) {
  const auto net = network_of({{1, 2, 1.0}, {2, 1, 2.0}});
  EXPECT_THROW(build_stats_graph(net), InputError);
}

}  // namespace
}  // namespace forcenet::testing
