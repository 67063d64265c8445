// Property test: Betti numbers read off the diagrams equal a direct homology
// count of the thresholded complex K(t), over Z/2, on hundreds of random
// networks and at every threshold where K(t) changes (and between them).
// The direct count builds K(t) explicitly and ranks boundary matrices by
// Gaussian elimination: independent of every persistence backend.
#include <gtest/gtest.h>

#include <algorithm>
#include <bitset>
#include <map>
#include <set>

#include "forcenet/topology/measures.hpp"
#include "network_builders.hpp"
#include "random_networks.hpp"

namespace forcenet::testing {
namespace {

using Simplex = std::vector<std::uint32_t>;

// Rank over Z/2 of a 0/1 matrix given as rows of column indices.
std::size_t rank_mod2(const std::vector<std::vector<std::size_t>>& rows, std::size_t columns) {
  const std::size_t words = (columns + 63) / 64;
  std::vector<std::vector<std::uint64_t>> m(rows.size(), std::vector<std::uint64_t>(words, 0));
  for (std::size_t r = 0; r < rows.size(); ++r)
    for (std::size_t c : rows[r]) m[r][c / 64] ^= std::uint64_t{1} << (c % 64);
  std::size_t rank = 0;
  for (std::size_t c = 0; c < columns && rank < m.size(); ++c) {
    const std::size_t w = c / 64;
    const std::uint64_t bit = std::uint64_t{1} << (c % 64);
    std::size_t pivot = rank;
    while (pivot < m.size() && !(m[pivot][w] & bit)) ++pivot;
    if (pivot == m.size()) continue;
    std::swap(m[pivot], m[rank]);
    for (std::size_t r = 0; r < m.size(); ++r)
      if (r != rank && (m[r][w] & bit))
        for (std::size_t k = 0; k < words; ++k) m[r][k] ^= m[rank][k];
    ++rank;
  }
  return rank;
}

// Betti numbers b_0..b_max_hom of the flag complex (or graph) of the edges with value > t.
std::vector<std::size_t> direct_betti(const topology::FilteredGraph& g, double t, bool fill) {
  std::vector<std::set<std::uint32_t>> adj(g.vertex_count());
  std::vector<Simplex> edges;
  for (const auto& e : g.edges)
    if (e.value > t) {
      adj[e.u].insert(e.v);
      adj[e.v].insert(e.u);
      edges.push_back({e.u, e.v});
    }
  std::vector<std::vector<Simplex>> cells(5);
  for (std::uint32_t v = 0; v < g.vertex_count(); ++v)
    if (!adj[v].empty()) cells[0].push_back({v});
  cells[1] = edges;
  const int top = fill ? g.max_hom + 1 : 1;
  // Cliques of size k+1 from cliques of size k by adding a larger common neighbour.
  for (int k = 2; k <= top; ++k)
    for (const auto& s : cells[static_cast<std::size_t>(k - 1)])
      for (std::uint32_t w : adj[s.back()]) {
        if (w <= s.back()) continue;
        bool all = true;
        for (std::uint32_t x : s) all = all && adj[x].count(w);
        if (!all) continue;
        Simplex c = s;
        c.push_back(w);
        cells[static_cast<std::size_t>(k)].push_back(c);
      }
  // rank of the boundary map from dimension k to k-1.
  auto boundary_rank = [&](int k) -> std::size_t {
    if (k < 1 || k > top) return 0;
    std::map<Simplex, std::size_t> index;
    for (const auto& f : cells[static_cast<std::size_t>(k - 1)]) index.emplace(f, index.size());
    std::vector<std::vector<std::size_t>> rows;
    for (const auto& s : cells[static_cast<std::size_t>(k)]) {
      std::vector<std::size_t> row;
      for (std::size_t drop = 0; drop < s.size(); ++drop) {
        Simplex f;
        for (std::size_t q = 0; q < s.size(); ++q)
          if (q != drop) f.push_back(s[q]);
        row.push_back(index.at(f));
      }
      rows.push_back(row);
    }
    return rank_mod2(rows, index.size());
  };
  std::vector<std::size_t> betti;
  for (int k = 0; k <= g.max_hom; ++k) {
    const std::size_t n = cells[static_cast<std::size_t>(k)].size();
    betti.push_back(n - boundary_rank(k) - boundary_rank(k + 1));
  }
  return betti;
}

std::vector<double> interesting_thresholds(const topology::FilteredGraph& g) {
  std::vector<double> values = {0.0};
  for (const auto& e : g.edges) values.push_back(e.value);
  std::sort(values.begin(), values.end());
  values.erase(std::unique(values.begin(), values.end()), values.end());
  std::vector<double> t = values;
  for (std::size_t k = 0; k + 1 < values.size(); ++k) t.push_back(0.5 * (values[k] + values[k + 1]));
  t.push_back(values.back() * 2 + 1);
  return t;
}

struct Case {
  topology::ContactNetwork network;
  topology::FiltrationOptions options;
};

Case make_case(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const auto laws = {ForceLaw::Exponential, ForceLaw::Ties, ForceLaw::Extreme, ForceLaw::Equal};
  const ForceLaw law = *(laws.begin() + static_cast<long>(rng() % 4));
  Case c;
  const int kind = static_cast<int>(seed % 4);
  if (kind == 3) {
    c.network = random_dense_network(6 + rng() % 7, 0.35 + 0.4 * (static_cast<double>(rng() % 100) / 100), law, seed);
  } else {
    RandomNetworkSpec spec;
    spec.dim = kind == 0 ? 2 : 3;
    spec.particles = 10 + rng() % 40;
    spec.mean_degree = spec.dim == 2 ? 4.0 : 6.0;
    spec.forces = law;
    spec.isolated = rng() % 3;
    spec.pieces = 1 + rng() % 2;
    spec.zero_force_fraction = (rng() % 4 == 0) ? 0.1 : 0.0;
    c.network = random_contact_network(spec, seed);
  }
  c.options.normalize = rng() % 2 ? topology::Normalization::Mean : topology::Normalization::None;
  c.options.rattlers = rng() % 2 ? topology::RattlerPolicy::Remove : topology::RattlerPolicy::Keep;
  c.options.three_cycles = rng() % 5 == 0 ? topology::ThreeCycles::Keep : topology::ThreeCycles::Fill;
  const int dim = c.network.dim() == 0 ? 2 : c.network.dim();
  c.options.max_hom = static_cast<int>(rng() % static_cast<std::uint64_t>(dim));  // 0..dim-1
  return c;
}

class BruteForce : public ::testing::TestWithParam<std::string> {};

TEST_P(BruteForce, BettiFromDiagramsEqualsDirectHomology) {
  const auto backend = topology::make_backend(GetParam());
  const std::uint64_t cases = 400;
  std::size_t checked = 0;
  for (std::uint64_t seed = 1; seed <= cases; ++seed) {
    const Case c = make_case(seed);
    const auto g = topology::build_filtration(c.network, c.options);
    const auto result = topology::compute_persistence(g, *backend);
    ASSERT_EQ(result.diagrams.size(), static_cast<std::size_t>(g.max_hom) + 1);
    const bool fill = c.options.three_cycles == topology::ThreeCycles::Fill;
    for (double t : interesting_thresholds(g)) {
      const auto expected = direct_betti(g, t, fill);
      for (int k = 0; k <= g.max_hom; ++k) {
        ASSERT_EQ(topology::betti_number(result.diagram(k), t), expected[static_cast<std::size_t>(k)])
            << "seed " << seed << ", dimension " << k << ", threshold " << t;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 20000u);
}

INSTANTIATE_TEST_SUITE_P(Backends, BruteForce, ::testing::ValuesIn(topology::backend_names()),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace forcenet::testing
