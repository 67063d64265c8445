// The reference backend: GUDHI's Simplex_tree and Persistent_cohomology over
// Z/2. Private to the library so no public header pulls in GUDHI.
#pragma once

#include "forcenet/topology/persistence.hpp"

namespace forcenet::topology {

class GudhiBackend final : public PersistenceBackend {
public:
  std::string_view name() const noexcept override { return "gudhi"; }
  std::vector<Diagram> compute(const FilteredGraph& graph, std::size_t* simplices) const override;
  double working_bytes(const FilteredGraph& graph, const ComplexEstimate& complex) const override;
};

}  // namespace forcenet::topology
