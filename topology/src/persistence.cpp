#include "forcenet/topology/persistence.hpp"

#include <string>

#include "forcenet/error.hpp"
#include "forcenet/topology/resources.hpp"
#include "gudhi_backend.hpp"
#include "native_backend.hpp"

namespace forcenet::topology {

std::unique_ptr<PersistenceBackend> make_backend(std::string_view name) {
  if (name == "gudhi") return std::make_unique<GudhiBackend>();
  if (name == "native") return std::make_unique<NativeBackend>();
  std::string known;
  for (const auto& n : backend_names()) known += (known.empty() ? "" : ", ") + n;
  throw InputError("unknown backend '" + std::string(name) + "' (known: " + known + ")");
}

std::vector<std::string> backend_names() { return {"gudhi", "native"}; }

// native is the default since it matched gudhi on every property test
// (tests/topology/test_native_vs_gudhi.cpp); gudhi stays for cross-checks.
std::string_view default_backend_name() noexcept { return "native"; }

PersistenceResult compute_persistence(const FilteredGraph& graph, const PersistenceBackend& backend) {
  check_memory_budget(graph, backend.name());  // before anything is built
  PersistenceResult result;
  result.diagrams = backend.compute(graph, &result.simplices);
  result.dim = graph.dim;
  result.max_hom = graph.max_hom;
  result.backend = std::string(backend.name());
  result.normalization = graph.normalization;
  result.mean_force = graph.mean_force;
  result.scale = graph.scale;
  result.particles = graph.particles;
  result.contacts = graph.contacts;
  result.rattlers_removed = graph.rattlers_removed;
  result.vertices = graph.vertex_count();
  result.edges = graph.edges.size();
  return result;
}

PersistenceResult compute_persistence(const ContactNetwork& network, const FiltrationOptions& options,
                                      const PersistenceBackend& backend) {
  PersistenceResult result = compute_persistence(build_filtration(network, options), backend);
  result.wall_contacts = network.wall_contact_count();
  return result;
}

}  // namespace forcenet::topology
