// Bounded resources (issue 6, item 4): the complex-size bound is exact on
// complete graphs and an upper bound elsewhere, budgets parse, and a network
// beyond the budget is refused by compute_persistence and by pd-tool with the
// estimate, before anything is built.
#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <random>
#include <string>

#include "forcenet/error.hpp"
#include "forcenet/topology/persistence.hpp"
#include "forcenet/topology/resources.hpp"
#include "network_builders.hpp"
#include "random_networks.hpp"
#include "run_command.hpp"

namespace forcenet::testing {
namespace {

namespace ft = topology;

ft::ContactNetwork complete(std::size_t n) {
  ft::ContactNetwork net(3);
  for (std::size_t v = 0; v < n; ++v) net.add_particle(static_cast<ParticleId>(v));
  for (std::size_t u = 0; u < n; ++u)
    for (std::size_t v = u + 1; v < n; ++v)
      net.add_contact(static_cast<ParticleIndex>(u), static_cast<ParticleIndex>(v), 1.0 + static_cast<double>(u * n + v));
  return net;
}

double choose(double n, int k) {
  double r = 1;
  for (int i = 0; i < k; ++i) r = r * (n - i) / (i + 1);
  return r;
}

TEST(Resources, BoundIsExactOnCompleteGraphs) {
  for (std::size_t n : {3u, 4u, 7u, 20u}) {
    const auto g = ft::build_filtration(complete(n), raw_options(2, 3));
    const auto e = ft::estimate_complex(g, *ft::make_backend("gudhi"));
    EXPECT_EQ(e.triangles, choose(static_cast<double>(n), 3)) << n;
    EXPECT_EQ(e.tetrahedra, choose(static_cast<double>(n), 4)) << n;
    std::size_t built = 0;
    ft::make_backend("gudhi")->compute(g, &built);
    EXPECT_EQ(e.simplices, static_cast<double>(built)) << n;
  }
}

TEST(Resources, BoundIsAnUpperBoundOnRandomNetworks) {
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    RandomNetworkSpec spec;
    spec.dim = seed % 2 ? 3 : 2;
    spec.particles = 120;
    spec.mean_degree = spec.dim == 2 ? 4.5 : 8.0;
    const auto g = ft::build_filtration(random_contact_network(spec, seed), raw_options(spec.dim - 1, spec.dim));
    std::size_t built = 0;
    ft::make_backend("gudhi")->compute(g, &built);
    const auto e = ft::estimate_complex(g, *ft::make_backend("gudhi"));
    EXPECT_GE(e.simplices, static_cast<double>(built)) << seed;
    // H0 alone builds nothing above edges, and the bound says so.
    auto h0 = g;
    h0.max_hom = 0;
    h0.max_simplex_dim = 1;
    EXPECT_EQ(ft::estimate_complex(h0, *ft::make_backend("native")).triangles, 0);
  }
}

TEST(Resources, ParsesBudgets) {
  EXPECT_EQ(ft::parse_memory_size("8G"), 8ull << 30);
  EXPECT_EQ(ft::parse_memory_size("512M"), 512ull << 20);
  EXPECT_EQ(ft::parse_memory_size("1.5KiB"), 1536u);
  EXPECT_EQ(ft::parse_memory_size("100000000"), 100000000u);
  EXPECT_EQ(ft::parse_memory_size("2 gb"), 2ull << 30);
  EXPECT_EQ(ft::parse_memory_size("none"), 0u);
  EXPECT_EQ(ft::parse_memory_size("0"), 0u);
  for (const char* bad : {"", "G", "-1G", "8X", "8 GiBs", "nan", "1e30", "inf"})
    EXPECT_THROW(ft::parse_memory_size(bad), InputError) << bad;
}

TEST(Resources, CompleteGraphBeyondTheBudgetIsAClearError) {
  auto o = raw_options(2, 3);
  o.memory_budget = 1 << 20;  // 1 MiB: K_60 in 3D would need C(60,4) = 487635 tetrahedra
  const auto net = complete(60);
  try {
    ft::compute_persistence(net, o, *ft::make_backend("gudhi"));
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("the gudhi backend would need about"), std::string::npos) << what;
    EXPECT_NE(what.find("60 vertices, 1770 edges, up to 5.24e+05 simplices"), std::string::npos) << what;
    EXPECT_NE(what.find("above the memory budget of 1 MiB"), std::string::npos) << what;
  }
  // Native lists the 34220 triangles (16 bytes each at most) for H2: 0.56 MiB, within 1 MiB.
  EXPECT_NO_THROW(ft::compute_persistence(net, o, *ft::make_backend("native")));
  o.memory_budget = 100 << 10;
  EXPECT_THROW(ft::compute_persistence(net, o, *ft::make_backend("native")), InputError);
  o.memory_budget = 0;  // no limit
  EXPECT_NO_THROW(ft::compute_persistence(net, o, *ft::make_backend("gudhi")));
}

#ifdef PD_TOOL
TEST(Resources, PdToolRefusesWithTheEstimateAndWritesNothing) {
  const auto dir = scratch_dir("memory-budget");
  const auto input = dir / "k30.contacts";
  {
    std::ofstream out(input);
    out << "# dim 3\n";
    for (int u = 0; u < 30; ++u)
      for (int v = u + 1; v < 30; ++v) out << u << ' ' << v << ' ' << 1 + u * 30 + v << '\n';
  }
  const auto output = dir / "k30.json";
  const std::string base = std::string(PD_TOOL) + " diagrams " + shell_quote(input.string()) + " -o " +
                           shell_quote(output.string()) + " --backend gudhi";
  auto r = run_command(base + " --memory-budget 100K");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("the gudhi backend would need about"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("above the memory budget of 100 KiB"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(output));
  r = run_command(base + " --memory-budget 12X");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("memory budget '12X' is not a size"), std::string::npos) << r.err;
  r = run_command(base);  // the default budget (8 GiB) is plenty
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(output));
  std::filesystem::remove_all(dir);
}
#endif

}  // namespace
}  // namespace forcenet::testing
