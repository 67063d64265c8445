// Representatives: the points they are attached to are the backend's diagram;
// every cluster is a connected, closed component at its thresholds whose
// oldest particle is the class's birth (the elder rule); every cycle is a
// closed loop of contacts above the birth threshold, created at the birth, and
// (checked by linear algebra over Z/2) not a boundary of filled triangles.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

#include "forcenet/error.hpp"
#include "forcenet/topology/representatives.hpp"
#include "network_builders.hpp"
#include "random_networks.hpp"

namespace forcenet::testing {
namespace {

using topology::FilteredGraph;
using topology::Representatives;

// Contacts of a filtered graph by particle index, with their filtration values.
struct ContactValues {
  std::map<std::pair<ParticleIndex, ParticleIndex>, Force> value;
  std::map<ParticleIndex, Force> vertex_value;

  explicit ContactValues(const FilteredGraph& g) {
    for (const auto& e : g.edges) value[key(g.vertex_particle[e.u], g.vertex_particle[e.v])] = e.value;
    for (std::size_t v = 0; v < g.vertex_count(); ++v) vertex_value[g.vertex_particle[v]] = g.vertex_value[v];
  }
  static std::pair<ParticleIndex, ParticleIndex> key(ParticleIndex a, ParticleIndex b) {
    return a < b ? std::make_pair(a, b) : std::make_pair(b, a);
  }
  Force get(ParticleIndex a, ParticleIndex b) const {
    auto it = value.find(key(a, b));
    return it == value.end() ? -1.0 : it->second;
  }
};

// The set is a connected component of the graph of contacts accepted by `in`.
template <typename In>
void expect_component(const ContactValues& cv, const std::vector<ParticleIndex>& members, In in, const std::string& what) {
  ASSERT_FALSE(members.empty()) << what;
  const std::set<ParticleIndex> set(members.begin(), members.end());
  ASSERT_EQ(set.size(), members.size()) << what << ": repeated particle";
  std::set<ParticleIndex> reached{members.front()};
  std::vector<ParticleIndex> stack{members.front()};
  while (!stack.empty()) {
    const auto x = stack.back();
    stack.pop_back();
    for (const auto& [k, f] : cv.value) {
      if (!in(f) || (k.first != x && k.second != x)) continue;
      const auto y = k.first == x ? k.second : k.first;
      ASSERT_TRUE(set.count(y)) << what << ": contact " << x << "-" << y << " (" << f << ") leaves the cluster";
      if (reached.insert(y).second) stack.push_back(y);
    }
  }
  EXPECT_EQ(reached.size(), set.size()) << what << ": not connected";
}

void check_clusters(const FilteredGraph& g, const Representatives& reps, const std::string& name) {
  const ContactValues cv(g);
  for (std::size_t i = 0; i < reps.size(0); ++i) {
    const auto r = reps.cluster(i);
    const Force b = r.point.birth, d = r.point.death;
    const std::string what = name + " H0 point " + std::to_string(i);
    expect_component(cv, r.at_birth, [&](Force f) { return f >= b; }, what + " at birth");
    expect_component(cv, r.before_death, [&](Force f) { return f > d; }, what + " before death");
    EXPECT_TRUE(std::includes(r.before_death.begin(), r.before_death.end(), r.at_birth.begin(), r.at_birth.end()))
        << what;
    // Elder rule: the class is the oldest part of its cluster, which was born at b.
    for (const auto* set : {&r.at_birth, &r.before_death}) {
      Force oldest = 0;
      for (auto p : *set) oldest = std::max(oldest, cv.vertex_value.at(p));
      EXPECT_EQ(oldest, b) << what;
    }
    // A finite class dies by a contact of force d joining it to an older cluster.
    if (!r.point.essential) {
      bool merge = false;
      const std::set<ParticleIndex> set(r.before_death.begin(), r.before_death.end());
      for (const auto& [k, f] : cv.value)
        merge = merge || (f == d && (set.count(k.first) != set.count(k.second)));
      EXPECT_TRUE(merge) << what << ": no contact of force " << d << " leaves the cluster";
    }
  }
}

// Gaussian elimination over Z/2: is `target` in the span of `rows`?
bool in_span(std::vector<std::vector<char>> rows, std::vector<char> target) {
  const std::size_t n = target.size();
  std::size_t rank = 0;
  std::vector<std::size_t> pivot_col;
  for (std::size_t c = 0; c < n && rank < rows.size(); ++c) {
    std::size_t r = rank;
    while (r < rows.size() && !rows[r][c]) ++r;
    if (r == rows.size()) continue;
    std::swap(rows[r], rows[rank]);
    for (std::size_t k = 0; k < rows.size(); ++k)
      if (k != rank && rows[k][c])
        for (std::size_t x = 0; x < n; ++x) rows[k][x] ^= rows[rank][x];
    pivot_col.push_back(c);
    ++rank;
  }
  for (std::size_t k = 0; k < rank; ++k)
    if (target[pivot_col[k]])
      for (std::size_t x = 0; x < n; ++x) target[x] ^= rows[k][x];
  return std::none_of(target.begin(), target.end(), [](char c) { return c != 0; });
}

void check_cycles(const FilteredGraph& g, const Representatives& reps, bool filled, const std::string& name,
                  bool algebra) {
  const ContactValues cv(g);
  std::map<std::pair<ParticleIndex, ParticleIndex>, std::size_t> edge_index;
  for (const auto& [k, f] : cv.value) edge_index.emplace(k, edge_index.size());
  for (std::size_t i = 0; i < reps.size(1); ++i) {
    const auto r = reps.cycle(i);
    const Force b = r.point.birth;
    const std::string what = name + " H1 point " + std::to_string(i);
    ASSERT_GE(r.cycle.size(), filled ? 4u : 3u) << what;
    EXPECT_EQ(std::set<ParticleIndex>(r.cycle.begin(), r.cycle.end()).size(), r.cycle.size()) << what << ": not simple";
    Force weakest = std::numeric_limits<Force>::infinity();
    std::vector<char> chain(edge_index.size(), 0);
    for (std::size_t k = 0; k < r.cycle.size(); ++k) {
      const auto x = r.cycle[k], y = r.cycle[(k + 1) % r.cycle.size()];
      const Force f = cv.get(x, y);
      ASSERT_GE(f, b) << what << ": contact " << x << "-" << y << " missing or below the birth";
      weakest = std::min(weakest, f);
      chain[edge_index.at(ContactValues::key(x, y))] ^= 1;
    }
    EXPECT_EQ(weakest, b) << what << ": the loop is not created at its birth";
    if (!algebra || !filled) continue;
    // Boundaries of the triangles present just below b (all three contacts >= b).
    std::vector<std::vector<char>> boundaries;
    for (const auto& [k1, f1] : cv.value) {
      if (f1 < b) continue;
      for (const auto& [k2, f2] : cv.value) {
        if (f2 < b || k2.first != k1.first || k2.second <= k1.second) continue;
        const Force f3 = cv.get(k1.second, k2.second);
        if (f3 < b) continue;
        std::vector<char> row(edge_index.size(), 0);
        row[edge_index.at(k1)] = row[edge_index.at(k2)] = row[edge_index.at(ContactValues::key(k1.second, k2.second))] = 1;
        boundaries.push_back(std::move(row));
      }
    }
    EXPECT_FALSE(in_span(boundaries, chain)) << what << ": the cycle bounds filled triangles";
  }
}

void check_network(const topology::ContactNetwork& net, const topology::FiltrationOptions& options,
                   const std::string& name, bool algebra) {
  const auto g = topology::build_filtration(net, options);
  const Representatives reps(g);
  const auto expected = topology::make_backend("gudhi")->compute(g);
  for (int k = 0; k <= reps.max_hom(); ++k)
    ASSERT_TRUE(same_diagram(reps.diagram(k), expected[static_cast<std::size_t>(k)], 0)) << name << " H" << k;
  check_clusters(g, reps, name);
  if (reps.max_hom() >= 1) check_cycles(g, reps, options.three_cycles == topology::ThreeCycles::Fill, name, algebra);
}

TEST(Representatives, SquareAndTriangle) {
  // Square 10-20-30-40 (forces 1..4) and triangle 50-60-70 (6, 5, 0.5).
  const auto net = network_of({{10, 20, 1.0}, {20, 30, 2.0}, {30, 40, 3.0}, {40, 10, 4.0},
                               {50, 60, 6.0}, {60, 70, 5.0}, {70, 50, 0.5}});
  auto options = raw_options();
  const auto g = topology::build_filtration(net, options);
  const Representatives reps(g);
  ASSERT_EQ(reps.size(0), 2u);
  ASSERT_EQ(reps.size(1), 1u);  // the triangle is filled
  auto id_set = [&](const std::vector<ParticleIndex>& members) {
    std::set<ParticleId> ids;
    for (auto p : members) ids.insert(net.id(p));
    return ids;
  };
  // Canonical order: essential births 6 (triangle), then 4 (square).
  const auto triangle = reps.cluster(0);
  EXPECT_EQ(triangle.point.birth, 6.0);
  EXPECT_TRUE(triangle.point.essential);
  EXPECT_EQ(id_set(triangle.at_birth), (std::set<ParticleId>{50, 60}));
  EXPECT_EQ(id_set(triangle.before_death), (std::set<ParticleId>{50, 60, 70}));
  const auto square = reps.cluster(1);
  EXPECT_EQ(square.point.birth, 4.0);
  EXPECT_EQ(id_set(square.at_birth), (std::set<ParticleId>{40, 10}));
  EXPECT_EQ(id_set(square.before_death), (std::set<ParticleId>{10, 20, 30, 40}));
  const auto loop = reps.cycle(0);
  EXPECT_EQ(loop.point.birth, 1.0);
  ASSERT_EQ(loop.cycle.size(), 4u);
  EXPECT_EQ(id_set(loop.cycle), (std::set<ParticleId>{10, 20, 30, 40}));
  EXPECT_EQ(reps.top(0, 1), std::vector<std::size_t>{0});
  EXPECT_THROW(reps.cycle(1), InputError);
  EXPECT_THROW(reps.cluster(2), InputError);
  // With 3-cycles kept as loops the triangle is a second loop, of persistence 0.5.
  options.three_cycles = topology::ThreeCycles::Keep;
  const auto g2 = topology::build_filtration(net, options);
  const Representatives kept(g2);
  ASSERT_EQ(kept.size(1), 2u);
  EXPECT_EQ(id_set(kept.cycle(1).cycle), (std::set<ParticleId>{50, 60, 70}));
}

TEST(Representatives, MergingClustersFollowTheElderRule) {
  // Two strong pairs (9 and 8) joined by a weak contact (2): the younger dies at 2.
  const auto net = network_of({{1, 2, 9.0}, {3, 4, 8.0}, {2, 3, 2.0}, {4, 5, 1.0}, {5, 1, 0.5}});
  const auto g = topology::build_filtration(net, raw_options(0));
  const Representatives reps(g);
  ASSERT_EQ(reps.size(0), 2u);
  const auto young = reps.cluster(0);  // the finite pair (8, 2) comes first
  EXPECT_EQ(young.point.birth, 8.0);
  EXPECT_EQ(young.point.death, 2.0);
  std::set<ParticleId> ids;
  for (auto p : young.before_death) ids.insert(net.id(p));
  EXPECT_EQ(ids, (std::set<ParticleId>{3, 4}));
  EXPECT_THROW(reps.cycle(0), InputError);  // H1 was not computed
}

TEST(Representatives, RandomContactNetworks) {
  int networks = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    RandomNetworkSpec spec;
    spec.particles = 30 + seed % 40;
    spec.mean_degree = 3.5 + static_cast<double>(seed % 3);
    spec.forces = seed % 5 == 0 ? ForceLaw::Ties : ForceLaw::Exponential;
    spec.pieces = 1 + seed % 2;
    const auto net = random_contact_network(spec, seed);
    for (auto cycles : {topology::ThreeCycles::Fill, topology::ThreeCycles::Keep}) {
      auto options = raw_options(1, 2);
      options.three_cycles = cycles;
      check_network(net, options, "seed " + std::to_string(seed), /*algebra=*/true);
      ++networks;
    }
  }
  EXPECT_EQ(networks, 80);
}

TEST(Representatives, DenseNetworksWithManyTriangles) {
  for (std::uint64_t seed = 1; seed <= 15; ++seed) {
    const auto net = random_dense_network(14, 0.35, seed % 2 ? ForceLaw::Exponential : ForceLaw::Ties, seed, 2);
    check_network(net, raw_options(1, 2), "dense seed " + std::to_string(seed), /*algebra=*/true);
  }
}

// H2 (voids) is answered since issue 18 (tests/vtk/test_voids.cpp checks the
// surfaces); its diagram is the backend's on dense random 3D networks, and
// anything above H2 is refused.
TEST(Representatives, H2DiagramIsTheBackendsAndH3IsRefused) {
  std::size_t voids = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const auto net = random_dense_network(10, 0.6, ForceLaw::Exponential, seed, 3);
    auto options = raw_options(2, 3);
    options.max_simplex_dim = 2;  // hollow tetrahedra: voids that never die
    const auto g = topology::build_filtration(net, options);
    const Representatives reps(g);
    EXPECT_EQ(reps.max_hom(), 2);
    EXPECT_TRUE(same_diagram(reps.diagram(2), persistence_of(net, options).diagram(2))) << seed;
    for (std::size_t k = 0; k < reps.size(2); ++k) EXPECT_FALSE(reps.void_boundary(k).triangles.empty());
    voids += reps.size(2);
    EXPECT_THROW(reps.point(3, 0), InputError);
  }
  EXPECT_GT(voids, 0u);  // the check saw voids at all
}

}  // namespace
}  // namespace forcenet::testing
