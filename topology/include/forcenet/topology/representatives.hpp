// Where a diagram point lives in the packing: for an H0 point the particles of
// its cluster at birth and just before it merges; for an H1 point one cycle of
// particles that carries the loop. Points are numbered as the diagram prints
// them; for an H2 point the triangles of a closed surface around the void
// (docs/conventions.md's canonical order: finite pairs first, then the
// essential classes), so index I here is entry I of `pd-tool diagrams`.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "forcenet/topology/diagram.hpp"
#include "forcenet/topology/filtration.hpp"
#include "forcenet/topology/types.hpp"

namespace forcenet::topology {

struct DiagramPoint {
  Force birth = 0;
  Force death = 0;         // 0 for an essential class (the t = 0 convention)
  bool essential = false;
  Force persistence() const noexcept { return birth - death; }
};

struct ClusterRepresentative {
  DiagramPoint point;
  // The cluster in K(t) for t just below the birth: contacts with f >= b.
  std::vector<ParticleIndex> at_birth;
  // The cluster in K(d), the last complex in which it is still alive (contacts
  // with f > d); for an essential class, its whole component above 0.
  std::vector<ParticleIndex> before_death;
};

struct CycleRepresentative {
  DiagramPoint point;
  // Particles around the loop in order; consecutive particles (and the last
  // and the first) share a contact with f >= birth. The loop is a shortest
  // cycle through the contact whose arrival created the class.
  std::vector<ParticleIndex> cycle;
};

struct VoidRepresentative {
  DiagramPoint point;
  // A 2-cycle (mod 2) that carries the void: every edge of these triangles
  // is shared by an even number of them, every triangle is in K(t) for t
  // just below the birth, and the triangle whose arrival created the class is
  // one of them. Vertices sorted within a triangle, triangles sorted.
  std::vector<std::array<ParticleIndex, 3>> triangles;
  std::vector<ParticleIndex> particles;  // their vertices, sorted
};

// Runs the persistence pairing once (GUDHI, remembering which simplex created
// each class) and answers for any point of H0, H1 and H2 (voids need a 3D
// graph with max_hom >= 2).
class Representatives {
public:
  explicit Representatives(const FilteredGraph& graph);

  int max_hom() const noexcept { return max_hom_; }
  // Number of points (finite + essential) of diagram `dim`.
  std::size_t size(int dim) const;
  const DiagramPoint& point(int dim, std::size_t index) const;
  // The diagram these points form, in canonical order (equal to the backends').
  Diagram diagram(int dim) const;
  // Indices of the n points of largest persistence (essential: b), ties by index.
  std::vector<std::size_t> top(int dim, std::size_t n) const;

  ClusterRepresentative cluster(std::size_t index) const;  // an H0 point
  CycleRepresentative cycle(std::size_t index) const;      // an H1 point
  VoidRepresentative void_boundary(std::size_t index) const;  // an H2 point

private:
  struct Origin {
    DiagramPoint point;
    std::uint32_t u = 0, v = 0;  // creating simplex: vertex u (H0), edge (u, v) (H1), triangle (u, w, v) (H2)
    std::uint32_t w = 0;
    std::size_t order = 0;       // its position in the filtration's total order
  };
  struct Neighbor {
    std::uint32_t vertex;
    Force value;
    std::size_t order;  // position of the contact in the filtration's total order
  };
  // Vertices reachable from `start` through contacts with value > threshold
  // (or >= when inclusive), sorted; as particle indices.
  std::vector<ParticleIndex> component(std::uint32_t start, Force threshold, bool inclusive) const;
  const Origin& origin(int dim, std::size_t index) const;

  const FilteredGraph* graph_;
  int max_hom_ = 0;
  std::vector<std::vector<Origin>> origins_;  // per dim, canonical order
  std::vector<std::size_t> offsets_;          // CSR adjacency
  std::vector<Neighbor> neighbors_;
  // H2: for each class's creating triangle (by its position in the filtration
  // order), the triangles (dense vertices) of the 2-cycle the boundary-matrix
  // reduction closed there.
  std::unordered_map<std::size_t, std::vector<std::array<std::uint32_t, 3>>> void_cycles_;
};

}  // namespace forcenet::topology
