// The native backend: union-find for H0 and cohomology with clearing and
// apparent pairs over the implicit flag complex for H1 and above (see
// native/cohomology.hpp). Needs no GUDHI; gives the same diagrams as the
// gudhi backend (tests/topology/test_native_vs_gudhi.cpp).
#pragma once

#include "forcenet/topology/persistence.hpp"

namespace forcenet::topology {

class NativeBackend final : public PersistenceBackend {
public:
  std::string_view name() const noexcept override { return "native"; }
  // simplices receives 0: the backend stores no simplex (it keeps the graph's
  // adjacency and the few cochains reduction could not avoid).
  std::vector<Diagram> compute(const FilteredGraph& graph, std::size_t* simplices) const override;
  double working_bytes(const FilteredGraph& graph, const ComplexEstimate& complex) const override;
};

}  // namespace forcenet::topology
