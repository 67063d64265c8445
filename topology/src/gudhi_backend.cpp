#include "gudhi_backend.hpp"

#include <iostream>  // GUDHI 3.7 Persistent_cohomology.h uses std::cout without including it

#include <gudhi/Persistent_cohomology.h>
#include <gudhi/Simplex_tree.h>

#include <cmath>
#include <limits>

namespace forcenet::topology {

namespace {

// GUDHI's fast-persistence options store filtration values as float; forces
// need double to compare diagrams to 1e-12. Vertex ids are 0..n-1 without gaps
// (build_filtration guarantees it), which contiguous_vertices relies on.
struct StOptions : Gudhi::Simplex_tree_options_fast_persistence {
  typedef double Filtration_value;
};
using SimplexTree = Gudhi::Simplex_tree<StOptions>;
using Field = Gudhi::persistent_cohomology::Field_Zp;
using Cohomology = Gudhi::persistent_cohomology::Persistent_cohomology<SimplexTree, Field>;

}  // namespace

std::vector<Diagram> GudhiBackend::compute(const FilteredGraph& graph, std::size_t* simplices) const {
  std::vector<Diagram> diagrams(static_cast<std::size_t>(graph.max_hom) + 1);
  for (int k = 0; k <= graph.max_hom; ++k) diagrams[static_cast<std::size_t>(k)].dim = k;
  if (simplices) *simplices = 0;
  // GUDHI misbehaves on an empty complex; an empty complex has empty diagrams.
  if (graph.vertex_count() == 0) return diagrams;

  // GUDHI filters by sublevel sets, so the superlevel filtration enters as -force.
  // Vertices go in first at -(max incident force), so no edge ever precedes one
  // of its vertices (an edge below its vertices is an invalid filtration).
  SimplexTree st;
  for (std::size_t v = 0; v < graph.vertex_count(); ++v) {
    const int vertex[1] = {static_cast<int>(v)};
    st.insert_simplex(vertex, -graph.vertex_value[v]);
  }
  for (const auto& e : graph.edges) {
    const int edge[2] = {static_cast<int>(e.u), static_cast<int>(e.v)};
    st.insert_simplex(edge, -e.value);
  }
  // expansion() gives each clique the latest (most negative = lowest force)
  // value of its faces, which is the flag rule. Only the skeleton the query
  // needs is built: H_k needs simplices up to dimension k + 1.
  if (graph.max_simplex_dim > 1) st.expansion(graph.max_simplex_dim);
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
