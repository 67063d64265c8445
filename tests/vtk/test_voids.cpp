// H2 representatives (Representatives::void_boundary) on hand-made shells
// whose voids are known, and on the shipped 3D packing.
#include <gtest/gtest.h>

#include <map>
#include <set>

#include "forcenet/error.hpp"
#include "forcenet/io/contact_file.hpp"
#include "forcenet/topology/representatives.hpp"
#include "network_builders.hpp"

namespace {

namespace ft = forcenet::topology;
using forcenet::ParticleIndex;
using forcenet::testing::network_of;
using forcenet::testing::raw_options;

// Every edge of a mod-2 2-cycle lies on an even number of its triangles, and
// every triangle is present just below the birth: its edges are contacts of
// value >= birth in the graph.
void expect_closed_surface(const ft::FilteredGraph& g, const ft::VoidRepresentative& v) {
  std::map<std::pair<ParticleIndex, ParticleIndex>, double> value;
  for (const auto& e : g.edges) {
    auto a = g.vertex_particle[e.u], b = g.vertex_particle[e.v];
    value[{std::min(a, b), std::max(a, b)}] = e.value;
  }
  std::map<std::pair<ParticleIndex, ParticleIndex>, int> uses;
  ASSERT_FALSE(v.triangles.empty());
  for (const auto& t : v.triangles) {
    for (auto [x, y] : {std::pair{t[0], t[1]}, std::pair{t[0], t[2]}, std::pair{t[1], t[2]}}) {
      ++uses[{x, y}];
      ASSERT_TRUE(value.count({x, y})) << "triangle edge " << x << "-" << y << " is no contact";
      EXPECT_GE(value[std::pair(x, y)], v.point.birth);
    }
  }
  for (const auto& [edge, count] : uses) EXPECT_EQ(count % 2, 0) << edge.first << "-" << edge.second;
  std::set<ParticleIndex> seen;
  for (const auto& t : v.triangles) seen.insert(t.begin(), t.end());
  EXPECT_EQ(std::vector<ParticleIndex>(seen.begin(), seen.end()), v.particles);
}

// Octahedron: 6 vertices, every pair but the 3 antipodal ones touches; its 8
// faces are its only triangles and it holds no tetrahedron, so one void that
// never dies, born when the weakest contact arrives.
ft::ContactNetwork octahedron() {
  return network_of({{1, 3, 2.0}, {1, 4, 2.1}, {1, 5, 2.2}, {1, 6, 2.3}, {2, 3, 2.4}, {2, 4, 2.5},
                     {2, 5, 2.6}, {2, 6, 2.7}, {3, 5, 2.8}, {3, 6, 2.9}, {4, 5, 3.0}, {4, 6, 1.5}},
                    3);
}

TEST(Voids, OctahedronBoundaryIsItsEightFaces) {
  const auto net = octahedron();
  const auto g = ft::build_filtration(net, raw_options(2, 3));
  const ft::Representatives reps(g);
  ASSERT_EQ(reps.size(2), 1u);
  EXPECT_TRUE(reps.point(2, 0).essential);
  EXPECT_EQ(reps.point(2, 0).birth, 1.5);
  const auto v = reps.void_boundary(0);
  EXPECT_EQ(v.triangles.size(), 8u);
  EXPECT_EQ(v.particles.size(), 6u);
  expect_closed_surface(g, v);
  // The diagram these points form is the backend's.
  const auto d = forcenet::testing::persistence_of(net, raw_options(2, 3));
  EXPECT_TRUE(forcenet::testing::same_diagram(reps.diagram(2), d.diagram(2)));
}

// A cube whose faces each have a centre particle touching its 4 corners: 14
// particles, 36 contacts, 24 triangles, a sphere. A particle inside touching
// all 14 (weaker contacts) fills it: the void dies when the last of those
// arrives.
ft::ContactNetwork cube_shell(bool filled) {
  ft::ContactNetwork net(3);
  auto corner = [](int x, int y, int z) { return forcenet::ParticleId(1 + x + 2 * y + 4 * z); };
  for (int k = 1; k <= 15; ++k) net.particle(k);
  double f = 3.0;
  auto touch = [&](forcenet::ParticleId a, forcenet::ParticleId b) {
    net.add_contact(*net.find(a), *net.find(b), f);
    f += 0.01;
  };
  for (int x = 0; x < 2; ++x)
    for (int y = 0; y < 2; ++y)
      for (int z = 0; z < 2; ++z) {
        if (x == 0) touch(corner(x, y, z), corner(1, y, z));
        if (y == 0) touch(corner(x, y, z), corner(x, 1, z));
        if (z == 0) touch(corner(x, y, z), corner(x, y, 1));
      }
  forcenet::ParticleId centre = 9;
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side, ++centre)
      for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b) {
          int c[3];
          c[axis] = side;
          c[(axis + 1) % 3] = a;
          c[(axis + 2) % 3] = b;
          touch(centre, corner(c[0], c[1], c[2]));
        }
  if (filled) {
    f = 1.0;
    for (forcenet::ParticleId k = 1; k <= 14; ++k) touch(15, k);
  }
  return net;
}

TEST(Voids, CubeShellBoundaryIsItsTwentyFourTriangles) {
  const auto net = cube_shell(false);
  const auto g = ft::build_filtration(net, raw_options(2, 3));
  const ft::Representatives reps(g);
  ASSERT_EQ(reps.size(2), 1u);
  const auto v = reps.void_boundary(0);
  EXPECT_EQ(v.triangles.size(), 24u);
  EXPECT_EQ(v.particles.size(), 14u);
  expect_closed_surface(g, v);
}

TEST(Voids, FilledCubeShellVoidDiesWhenTheInsideIsComplete) {
  const auto net = cube_shell(true);
  const auto g = ft::build_filtration(net, raw_options(2, 3));
  const ft::Representatives reps(g);
  // While the inside fills, short-lived voids come and go (between the
  // shell and a partial cone); the shell's is the most persistent.
  const auto top = reps.top(2, 1);
  ASSERT_EQ(top.size(), 1u);
  const auto& p = reps.point(2, top[0]);
  EXPECT_FALSE(p.essential);
  EXPECT_EQ(p.birth, 3.0);   // the weakest shell contact
  EXPECT_EQ(p.death, 1.0);   // the weakest inner contact, the last to arrive
  const auto v = reps.void_boundary(top[0]);
  expect_closed_surface(g, v);
  // At the birth only the shell is there: the inner particle is not on it.
  EXPECT_EQ(v.triangles.size(), 24u);
  EXPECT_EQ(v.particles.size(), 14u);
}

TEST(Voids, RepresentativesOfTheShippedPackingAreClosedSurfaces) {
  const auto net = forcenet::io::read_contact_file(FORCENET_SOURCE_DIR "/examples/packing3d-rho064.contacts");
  // The flag complex of this loose packing (Z = 5.7) has no void; its
  // 2-skeleton (tetrahedra hollow) has one per 4-clique, plus any larger ones.
  ft::FiltrationOptions o;
  o.max_hom = 2;
  o.max_simplex_dim = 2;
  const auto g = ft::build_filtration(net, o);
  const ft::Representatives reps(g);
  ASSERT_GT(reps.size(2), 0u);
  const auto d = forcenet::testing::persistence_of(net, o);
  EXPECT_TRUE(forcenet::testing::same_diagram(reps.diagram(2), d.diagram(2)));
  for (auto index : reps.top(2, 5)) expect_closed_surface(g, reps.void_boundary(index));
}

TEST(Voids, TwoDimensionalGraphHasNoVoidsToLocate) {
  const auto net = network_of({{1, 2, 1.0}, {2, 3, 1.0}, {3, 1, 1.0}});
  const auto g = ft::build_filtration(net, raw_options(1, 2));
  const ft::Representatives reps(g);
  EXPECT_THROW(reps.void_boundary(0), forcenet::InputError);
}

}  // namespace
