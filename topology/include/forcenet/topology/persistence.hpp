// Persistence backends behind one interface, and the one call that runs the
// whole path: network -> filtration -> diagrams.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "forcenet/topology/contact_network.hpp"
#include "forcenet/topology/diagram.hpp"
#include "forcenet/topology/filtration.hpp"

namespace forcenet::topology {

struct ComplexEstimate;  // resources.hpp

class PersistenceBackend {
public:
  virtual ~PersistenceBackend() = default;
  virtual std::string_view name() const noexcept = 0;
  // Diagrams of dims 0..graph.max_hom, canonicalised, zero-length pairs dropped.
  // simplices (if not null) receives the number of simplices built.
  virtual std::vector<Diagram> compute(const FilteredGraph& graph,
                                       std::size_t* simplices = nullptr) const = 0;
  // What compute() is expected to allocate for this graph, in bytes, at most
  // about, from the bounds on the complex's size in `complex` (its counts are
  // filled in; its byte figures are not yet). Read by the memory budget
  // (resources.hpp) before anything is built.
  virtual double working_bytes(const FilteredGraph& graph, const ComplexEstimate& complex) const = 0;
};

// "gudhi": GUDHI Simplex_tree + Persistent_cohomology over Z/2 (the reference);
// "native" (the default): union-find and implicit cohomology, same diagrams.
std::unique_ptr<PersistenceBackend> make_backend(std::string_view name);
std::vector<std::string> backend_names();
std::string_view default_backend_name() noexcept;

PersistenceResult compute_persistence(const ContactNetwork& network, const FiltrationOptions& options,
                                      const PersistenceBackend& backend);
PersistenceResult compute_persistence(const FilteredGraph& graph, const PersistenceBackend& backend);

}  // namespace forcenet::topology
