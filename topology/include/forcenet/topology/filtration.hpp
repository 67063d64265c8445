// The superlevel flag filtration of a force network (docs/conventions.md).
//
// At threshold t the complex K(t) holds every contact with force > t, every
// particle with such a contact, and (when cliques are filled) every clique of
// those contacts. build_filtration() reduces a ContactNetwork to the weighted
// 1-skeleton that determines K(t) for all t >= 0: the backends expand cliques
// from it themselves, so nothing above edges is stored.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "forcenet/topology/contact_network.hpp"
#include "forcenet/topology/types.hpp"

namespace forcenet::topology {

enum class Normalization { Mean, None };
enum class RattlerPolicy { Remove, Keep };
enum class ThreeCycles { Fill, Keep };

struct FiltrationOptions {
  // Mean: divide every force by the mean particle-particle force of the
  // contacts that remain after rattler removal. None: raw force units.
  Normalization normalize = Normalization::Mean;
  // Remove: drop particles with fewer than 2 contacts (wall contacts count),
  // decided once on the input network (not iterated).
  RattlerPolicy rattlers = RattlerPolicy::Remove;
  // Fill: every clique is a simplex (3-cycles are not loops). Keep: the
  // complex is the contact graph alone, so 3-cycles count as loops.
  ThreeCycles three_cycles = ThreeCycles::Fill;
  // 2 or 3; 0 takes the network's dimension, else 2.
  int dim = 0;
  // Highest homology dimension computed; -1 means dim - 1.
  int max_hom = -1;
  // Bytes the persistence computation may need (resources.hpp estimates it
  // before anything is built and compute_persistence refuses beyond it with
  // an InputError); 0 means no limit. pd-tool's default is 8 GiB.
  std::size_t memory_budget = 0;
  // Largest simplex dimension of the complex; 0 means every simplex the
  // homology needs (max_hom + 1, the full flag complex). 2 in 3D gives the
  // 2-skeleton: triangles filled, tetrahedra not, so every 4-clique leaves a
  // void and H2 classes never die. Must be 0 or at least 1; with three_cycles
  // Keep the complex stops at edges whatever this says.
  int max_simplex_dim = 0;
};

struct FilteredEdge {
  std::uint32_t u;  // dense vertex indices, u < v
  std::uint32_t v;
  Force value;      // (normalised) force, > 0
};

// The weighted graph behind the filtration. Vertices are the particles that
// enter K(t) for some t >= 0 (a positive-force contact among kept particles).
struct FilteredGraph {
  int dim = 2;
  int max_hom = 1;
  // Largest simplex dimension the query needs: 1 (edges) for H0 alone or
  // unfilled 3-cycles, else max_hom + 1.
  int max_simplex_dim = 2;

  std::vector<ParticleIndex> vertex_particle;  // vertex -> particle index in the network
  std::vector<Force> vertex_value;             // max incident (normalised) force
  // Sorted by decreasing value; ties by (u, v) so the order is reproducible.
  std::vector<FilteredEdge> edges;

  // Bookkeeping for reports.
  std::size_t particles = 0;         // N of the input network
  std::size_t rattlers_removed = 0;  // particles dropped as rattlers
  std::size_t contacts = 0;          // particle-particle contacts among kept particles
  std::size_t zero_force_contacts = 0;  // of those, with force 0 (never in K(t), t >= 0)
  Force mean_force = 0;              // mean raw force of those contacts (0 if none)
  Force scale = 1;                   // forces were divided by this (mean, or 1)
  Normalization normalization = Normalization::Mean;
  std::size_t memory_budget = 0;     // FiltrationOptions::memory_budget
  // ContactNetwork::memory_bytes() of the network the graph was built from:
  // it is still in memory while persistence runs, so the budget counts it.
  std::size_t network_bytes = 0;

  std::size_t vertex_count() const noexcept { return vertex_value.size(); }
};

// Resolves the dimension and homology range of the options against a network:
// returns {dim, max_hom}. Throws InputError for values out of range.
std::pair<int, int> resolve_dimensions(const ContactNetwork& network, const FiltrationOptions& options);

// Throws InputError on an invalid network (duplicate contacts) or options.
FilteredGraph build_filtration(const ContactNetwork& network, const FiltrationOptions& options);
// The same into `graph`, reusing the memory of its arrays: a caller that keeps
// one graph per thread (the Python package does) touches no fresh memory for
// the graph after its first network. Leaves `graph` unspecified on a throw.
void build_filtration(const ContactNetwork& network, const FiltrationOptions& options, FilteredGraph& graph);

}  // namespace forcenet::topology
