// Persistence diagrams in the superlevel convention of docs/conventions.md:
// a point (birth b, death d) has b > d and is alive for d <= t < b; classes
// that never die are listed apart by their birth alone.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "forcenet/topology/filtration.hpp"
#include "forcenet/topology/types.hpp"

namespace forcenet::topology {

struct PersistencePair {
  Force birth;
  Force death;
  Force lifespan() const noexcept { return birth - death; }
  friend bool operator==(const PersistencePair&, const PersistencePair&) = default;
};

struct Diagram {
  int dim = 0;
  std::vector<PersistencePair> pairs;  // finite points, birth > death
  std::vector<Force> essential;        // births of classes alive at every t >= 0

  std::size_t size() const noexcept { return pairs.size() + essential.size(); }
  // Canonical order: pairs by decreasing birth then decreasing death, essential
  // by decreasing birth. Every backend returns diagrams in this order.
  void canonicalize();
};

// Everything one persistence run reports.
struct PersistenceResult {
  std::vector<Diagram> diagrams;  // dims 0..max_hom
  int dim = 2;
  int max_hom = 1;
  std::string backend;
  Normalization normalization = Normalization::Mean;
  Force mean_force = 0;
  Force scale = 1;
  std::size_t particles = 0;
  std::size_t contacts = 0;           // particle-particle contacts after rattler removal
  std::size_t wall_contacts = 0;      // of the input network
  std::size_t rattlers_removed = 0;
  std::size_t vertices = 0;           // particles that enter the filtration
  std::size_t edges = 0;              // contacts that enter it (force > 0)
  std::size_t simplices = 0;          // simplices the backend built (0 if it builds none)

  const Diagram& diagram(int k) const { return diagrams.at(static_cast<std::size_t>(k)); }
};

}  // namespace forcenet::topology
