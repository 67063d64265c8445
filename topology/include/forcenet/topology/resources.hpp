// Bounded resources: a cheap upper bound on the size of the flag complex a
// query would build, and the memory the process needs while the backend runs
// (the network, the filtration's graph and the backend's own structures),
// computed from the vertex degrees before the complex is built, so that an oversized
// network (a dense clique, a 10^7-contact file with too little memory) is
// refused with a clear error instead of being killed by the OOM killer.
// docs/reliability.md states the model and its constants.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "forcenet/topology/filtration.hpp"
#include "forcenet/topology/persistence.hpp"

namespace forcenet::topology {

struct ComplexEstimate {
  std::size_t vertices = 0;
  std::size_t edges = 0;
  // Upper bounds (doubles: a dense network's bound can exceed 2^64). Zero for
  // dimensions the query does not build (graph.max_simplex_dim).
  double triangles = 0;
  double tetrahedra = 0;
  double simplices = 0;  // vertices + edges + triangles + tetrahedra (bounds)
  // Memory while persistence runs, in bytes: the network the graph came from
  // (FilteredGraph::network_bytes), the graph itself, and what the backend is
  // expected to allocate, at most about. bytes is their sum, the figure the
  // budget is held to.
  double network_bytes = 0;
  double filtration_bytes = 0;
  double backend_bytes = 0;
  double bytes = 0;
};

// A triangle on edge {u, v} needs a common neighbour, so edge e lies in at most
// min(deg u, deg v) - 1 triangles and C(min - 1, 2) tetrahedra; every triangle
// has 3 edges and every tetrahedron 6. Exact for complete graphs. O(edges).
// The backend's own structures (backend_bytes) are the backend's estimate
// (PersistenceBackend::working_bytes).
ComplexEstimate estimate_complex(const FilteredGraph& graph, const PersistenceBackend& backend);

// "8 GiB", "512 MiB", "1.5 KiB", "17 B".
std::string format_bytes(double bytes);

// Parses a budget: a number of bytes with an optional suffix K, M, G, T
// (powers of 1024; "KiB", "MB", "g" … accepted), or "none"/"0" for no limit.
// Throws InputError on anything else.
std::size_t parse_memory_size(std::string_view text);

// Throws InputError naming the estimate and the budget when
// graph.memory_budget != 0 and the estimate exceeds it.
void check_memory_budget(const FilteredGraph& graph, const PersistenceBackend& backend);

}  // namespace forcenet::topology
