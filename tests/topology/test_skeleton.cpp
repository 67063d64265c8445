// FiltrationOptions::max_simplex_dim: the 2-skeleton of the flag complex in
// 3D (triangles filled, tetrahedra not). Checked on hand-built cliques, the
// two backends against each other, and the Euler characteristic: in the
// 2-skeleton B2(t) = V(t) - E(t) + T(t) - B0(t) + B1(t), with B0 and B1 those
// of the full flag complex (the 2-skeleton decides H0 and H1).
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <vector>

#include "forcenet/error.hpp"
#include "forcenet/topology/filtration.hpp"
#include "forcenet/topology/measures.hpp"
#include "forcenet/topology/persistence.hpp"
#include "random_networks.hpp"

namespace forcenet::testing {
namespace {

namespace ft = topology;

ft::ContactNetwork clique(std::size_t n, double base) {
  ft::ContactNetwork net(3);
  for (std::size_t i = 0; i < n; ++i) net.add_particle(static_cast<ParticleId>(i + 1));
  double f = base;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      net.add_contact(static_cast<ParticleIndex>(i), static_cast<ParticleIndex>(j), f);
      f += 1.0;
    }
  return net;
}

ft::FiltrationOptions raw(int max_simplex_dim) {
  ft::FiltrationOptions o;
  o.normalize = ft::Normalization::None;
  o.rattlers = ft::RattlerPolicy::Keep;
  o.dim = 3;
  o.max_simplex_dim = max_simplex_dim;
  return o;
}

TEST(Skeleton, TetrahedronIsAVoidOnlyInTheTwoSkeleton) {
  const auto net = clique(4, 1.0);  // forces 1..6; the last edge (force 1) closes every triangle
  for (const char* name : {"native", "gudhi"}) {
    auto backend = ft::make_backend(name);
    const auto flag = ft::compute_persistence(net, raw(0), *backend);
    ASSERT_EQ(flag.diagrams.size(), 3u);
    EXPECT_TRUE(flag.diagrams[2].pairs.empty()) << name;
    EXPECT_TRUE(flag.diagrams[2].essential.empty()) << name;
    const auto skel = ft::compute_persistence(net, raw(2), *backend);
    ASSERT_EQ(skel.diagrams[2].essential.size(), 1u) << name;
    EXPECT_DOUBLE_EQ(skel.diagrams[2].essential[0], 1.0) << name;
    EXPECT_TRUE(skel.diagrams[2].pairs.empty()) << name;
    // H0 and H1 do not see the difference.
    EXPECT_EQ(skel.diagrams[0].pairs, flag.diagrams[0].pairs) << name;
    EXPECT_EQ(skel.diagrams[1].pairs, flag.diagrams[1].pairs) << name;
  }
}

TEST(Skeleton, FiveCliqueHasFourVoids) {
  // K5's 2-skeleton: H2 rank = C(5,3) - (E - V + 1) = 10 - 6 = 4.
  const auto net = clique(5, 1.0);
  for (const char* name : {"native", "gudhi"}) {
    auto backend = ft::make_backend(name);
    EXPECT_EQ(ft::betti_number(ft::compute_persistence(net, raw(2), *backend).diagrams[2], 0.0), 4u) << name;
    EXPECT_EQ(ft::betti_number(ft::compute_persistence(net, raw(0), *backend).diagrams[2], 0.0), 0u) << name;
  }
}

TEST(Skeleton, RejectsANegativeDimension) {
  EXPECT_THROW(ft::build_filtration(clique(4, 1.0), raw(-1)), InputError);
  EXPECT_THROW(ft::build_filtration(clique(4, 1.0), raw(5)), InputError);
}

// V, E, T of K(t): the simplices with value > t.
struct Counts {
  std::size_t v = 0, e = 0, t = 0;
};

Counts count_simplices(const ft::FilteredGraph& g, double threshold) {
  Counts c;
  std::vector<std::set<std::uint32_t>> adj(g.vertex_count());
  std::set<std::uint32_t> verts;
  for (const auto& e : g.edges)
    if (e.value > threshold) {
      adj[e.u].insert(e.v);
      adj[e.v].insert(e.u);
      verts.insert(e.u);
      verts.insert(e.v);
      ++c.e;
    }
  c.v = verts.size();
  for (std::uint32_t u = 0; u < adj.size(); ++u)
    for (auto v : adj[u])
      if (v > u)
        for (auto w : adj[v])
          if (w > v && adj[u].count(w)) ++c.t;
  return c;
}

TEST(Skeleton, EulerCharacteristicAndBackendsAgreeOnRandomNetworks) {
  auto native = ft::make_backend("native");
  auto gudhi = ft::make_backend("gudhi");
  std::size_t checks = 0;
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    RandomNetworkSpec spec;
    spec.dim = 3;
    spec.particles = 40 + seed % 30;
    spec.mean_degree = 5.0 + static_cast<double>(seed % 4);
    spec.forces = seed % 3 == 0 ? ForceLaw::Ties : ForceLaw::Exponential;
    const auto net = random_contact_network(spec, seed);
    const auto opts = raw(2);
    const auto a = ft::compute_persistence(net, opts, *native);
    const auto b = ft::compute_persistence(net, opts, *gudhi);
    const auto flag = ft::compute_persistence(net, raw(0), *native);
    for (int k = 0; k < 3; ++k) {
      auto ea = a.diagrams[k].essential, eb = b.diagrams[k].essential;
      std::sort(ea.begin(), ea.end());
      std::sort(eb.begin(), eb.end());
      EXPECT_EQ(ea, eb) << "seed " << seed << " H" << k;
      EXPECT_EQ(a.diagrams[k].pairs, b.diagrams[k].pairs) << "seed " << seed << " H" << k;
    }
    const auto g = ft::build_filtration(net, opts);
    std::vector<double> values;
    for (const auto& e : g.edges) values.push_back(e.value);
    values.push_back(0.0);
    std::sort(values.begin(), values.end());
    values.erase(std::unique(values.begin(), values.end()), values.end());
    for (std::size_t i = 0; i < values.size(); ++i) {
      const double t = values[i];  // K(t) changes just above each edge value
      const Counts c = count_simplices(g, t);
      const long euler = static_cast<long>(c.v) - static_cast<long>(c.e) + static_cast<long>(c.t);
      const long b0 = static_cast<long>(ft::betti_number(flag.diagrams[0], t));
      const long b1 = static_cast<long>(ft::betti_number(flag.diagrams[1], t));
      EXPECT_EQ(static_cast<long>(ft::betti_number(a.diagrams[2], t)), euler - b0 + b1) << "seed " << seed << " t " << t;
      ++checks;
    }
  }
  EXPECT_GT(checks, 1000u);
}

}  // namespace
}  // namespace forcenet::testing
