#include "forcenet/topology/persistence.hpp"

#include <string>

#include "forcenet/error.hpp"
#include "forcenet/topology/resources.hpp"
#include "gudhi_backend.hpp"
#include "native_backend.hpp"
#include "workspace.hpp"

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
  check_memory_budget(graph, backend);  // before anything is built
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
  // The graph's arrays come from the scratch pool and go back to it, so that
  // after the first network a call writes into memory the process already
  // has (workspace.hpp says why).
  detail::Pooled<ParticleIndex> vertex_particle;
  detail::Pooled<Force> vertex_value;
  detail::Pooled<FilteredEdge> edges;
  FilteredGraph graph;
  graph.vertex_particle.swap(*vertex_particle);
  graph.vertex_value.swap(*vertex_value);
  graph.edges.swap(*edges);
  struct GiveBack {
    FilteredGraph& g;
    detail::Pooled<ParticleIndex>& a;
    detail::Pooled<Force>& b;
    detail::Pooled<FilteredEdge>& c;
    ~GiveBack() {
      g.vertex_particle.swap(*a);
      g.vertex_value.swap(*b);
      g.edges.swap(*c);
    }
  } give_back{graph, vertex_particle, vertex_value, edges};
  build_filtration(network, options, graph);
  PersistenceResult result = compute_persistence(graph, backend);
  result.wall_contacts = network.wall_contact_count();
  return result;
}

}  // namespace forcenet::topology
