// The superlevel flag filtration of a FilteredGraph as a GUDHI Simplex_tree,
// built once here for both users: the gudhi backend (diagrams) and the
// representatives (which read each pair's creating simplex back). Private to
// the library, so no public header pulls in GUDHI.
#pragma once

#include <iostream>  // GUDHI 3.7 Persistent_cohomology.h uses std::cout without including it

#include <gudhi/Persistent_cohomology.h>
#include <gudhi/Simplex_tree.h>

#include <cstddef>

#include "forcenet/topology/filtration.hpp"

namespace forcenet::topology::detail {

// GUDHI's fast-persistence options store filtration values as float; forces
// need double to compare diagrams to 1e-12. Vertex ids are 0..n-1 without gaps
// (build_filtration guarantees it), which contiguous_vertices relies on.
struct GudhiTreeOptions : Gudhi::Simplex_tree_options_fast_persistence {
  typedef double Filtration_value;
};
using GudhiSimplexTree = Gudhi::Simplex_tree<GudhiTreeOptions>;
using GudhiField = Gudhi::persistent_cohomology::Field_Zp;
using GudhiCohomology = Gudhi::persistent_cohomology::Persistent_cohomology<GudhiSimplexTree, GudhiField>;

// Fills an empty tree with the graph's flag complex up to dimension max_dim.
// GUDHI filters by sublevel sets, so the superlevel filtration enters as
// -force. Vertices go in first at -(max incident force), so no edge ever
// precedes one of its vertices (an edge below its vertices is an invalid
// filtration). expansion() gives each clique the latest (most negative =
// lowest force) value of its faces, which is the flag rule.
inline void insert_flag_complex(GudhiSimplexTree& st, const FilteredGraph& graph, int max_dim) {
  for (std::size_t v = 0; v < graph.vertex_count(); ++v) {
    const int vertex[1] = {static_cast<int>(v)};
    st.insert_simplex(vertex, -graph.vertex_value[v]);
  }
  for (const auto& e : graph.edges) {
    const int edge[2] = {static_cast<int>(e.u), static_cast<int>(e.v)};
    st.insert_simplex(edge, -e.value);
  }
  if (max_dim > 1) st.expansion(max_dim);
}

}  // namespace forcenet::topology::detail
