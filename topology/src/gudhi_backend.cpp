#include "gudhi_backend.hpp"

#include <cmath>
#include <limits>

#include "forcenet/topology/resources.hpp"
#include "gudhi_complex.hpp"

namespace forcenet::topology {

namespace {

using SimplexTree = detail::GudhiSimplexTree;
using Cohomology = detail::GudhiCohomology;

// Bytes per simplex, measured (docs/reliability.md: peak RSS of K_100 in 3D,
// 280-340 bytes per simplex). GUDHI keeps every simplex: a Simplex_tree node
// in a flat_map, a filtration-order handle and the cohomology's union-find,
// key and cocycle entries.
constexpr double kBytesPerSimplex = 300;

}  // namespace

double GudhiBackend::working_bytes(const FilteredGraph&, const ComplexEstimate& complex) const {
  return kBytesPerSimplex * complex.simplices;
}

std::vector<Diagram> GudhiBackend::compute(const FilteredGraph& graph, std::size_t* simplices) const {
  std::vector<Diagram> diagrams(static_cast<std::size_t>(graph.max_hom) + 1);
  for (int k = 0; k <= graph.max_hom; ++k) diagrams[static_cast<std::size_t>(k)].dim = k;
  if (simplices) *simplices = 0;
  // GUDHI misbehaves on an empty complex; an empty complex has empty diagrams.
  if (graph.vertex_count() == 0) return diagrams;

  // Only the skeleton the query needs is built: H_k needs simplices up to dimension k + 1.
  SimplexTree st;
  detail::insert_flag_complex(st, graph, graph.max_simplex_dim);
  if (simplices) *simplices = st.num_simplices();

  // persistence_dim_max = true: without it GUDHI skips the top dimension, which
  // for an unfilled complex is H1 itself.
  Cohomology pcoh(st, /*persistence_dim_max=*/true);
  pcoh.init_coefficients(2);
  pcoh.compute_persistent_cohomology(0.0);

  for (const auto& [birth_sh, death_sh, coeff] : pcoh.get_persistent_pairs()) {
    (void)coeff;
    const int k = st.dimension(birth_sh);
    if (k > graph.max_hom) continue;
    auto& diagram = diagrams[static_cast<std::size_t>(k)];
    const double birth = -st.filtration(birth_sh);
    if (death_sh == SimplexTree::null_simplex()) {
      diagram.essential.push_back(birth);
    } else {
      const double death = -st.filtration(death_sh);
      if (birth > death) diagram.pairs.push_back({birth, death});
    }
  }
  for (auto& d : diagrams) d.canonicalize();
  return diagrams;
}

}  // namespace forcenet::topology
