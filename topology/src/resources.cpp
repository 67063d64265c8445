#include "forcenet/topology/resources.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <vector>

#include "forcenet/error.hpp"

namespace forcenet::topology {

ComplexEstimate estimate_complex(const FilteredGraph& graph, const PersistenceBackend& backend) {
  ComplexEstimate e;
  e.vertices = graph.vertex_count();
  e.edges = graph.edges.size();
  if (graph.max_simplex_dim >= 2) {
    std::vector<std::size_t> degree(graph.vertex_count(), 0);
    for (const auto& edge : graph.edges) {
      ++degree[edge.u];
      ++degree[edge.v];
    }
    double triangle_incidences = 0, tetrahedron_incidences = 0;
    for (const auto& edge : graph.edges) {
      const double apexes = static_cast<double>(std::min(degree[edge.u], degree[edge.v]) - 1);
      triangle_incidences += apexes;
      tetrahedron_incidences += apexes * (apexes - 1) / 2;
    }
    e.triangles = triangle_incidences / 3;
    if (graph.max_simplex_dim >= 3) e.tetrahedra = tetrahedron_incidences / 6;
  }
  e.simplices = static_cast<double>(e.vertices) + static_cast<double>(e.edges) + e.triangles + e.tetrahedra;
  e.backend_bytes = backend.working_bytes(graph, e);
  e.network_bytes = static_cast<double>(graph.network_bytes);
  e.filtration_bytes = static_cast<double>(graph.edges.size() * sizeof(FilteredEdge) +
                                           graph.vertex_particle.size() * sizeof(ParticleIndex) +
                                           graph.vertex_value.size() * sizeof(Force));
  e.bytes = e.network_bytes + e.filtration_bytes + e.backend_bytes;
  return e;
}

std::string format_bytes(double bytes) {
  static constexpr const char* kUnits[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  std::size_t unit = 0;
  while (bytes >= 1024 && unit + 1 < std::size(kUnits)) {
    bytes /= 1024;
    ++unit;
  }
  char buffer[64];
  if (unit == 0) std::snprintf(buffer, sizeof buffer, "%.0f B", bytes);
  else std::snprintf(buffer, sizeof buffer, "%.3g %s", bytes, kUnits[unit]);
  return buffer;
}

std::size_t parse_memory_size(std::string_view text) {
  const std::string original(text);
  auto bad = [&]() -> std::size_t {
    throw InputError("memory budget '" + original + "' is not a size (e.g. 8G, 512M, 100000000, none)");
  };
  while (!text.empty() && text.front() == ' ') text.remove_prefix(1);
  while (!text.empty() && text.back() == ' ') text.remove_suffix(1);
  if (text == "none" || text == "unlimited") return 0;
  double value = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || ptr == text.data() || !std::isfinite(value) || value < 0) return bad();
  std::string suffix(ptr, text.data() + text.size());
  while (!suffix.empty() && suffix.front() == ' ') suffix.erase(0, 1);
  for (auto& c : suffix) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  double scale = 1;
  if (!suffix.empty() && suffix != "b") {
    const char unit = suffix[0];
    const std::string rest = suffix.substr(1);
    if (rest != "" && rest != "b" && rest != "ib") return bad();
    switch (unit) {
      case 'k': scale = 1024.0; break;
      case 'm': scale = 1024.0 * 1024; break;
      case 'g': scale = 1024.0 * 1024 * 1024; break;
      case 't': scale = 1024.0 * 1024 * 1024 * 1024; break;
      default: return bad();
    }
  }
  const double bytes = std::floor(value * scale);
  if (bytes >= 1.8e19) return bad();
  return static_cast<std::size_t>(bytes);
}

void check_memory_budget(const FilteredGraph& graph, const PersistenceBackend& backend) {
  if (graph.memory_budget == 0) return;
  const ComplexEstimate e = estimate_complex(graph, backend);
  if (e.bytes <= static_cast<double>(graph.memory_budget)) return;
  char simplices[32];
  std::snprintf(simplices, sizeof simplices, "%.3g", e.simplices);
  const std::string name(backend.name());
  throw InputError("the " + name + " backend would need about " + format_bytes(e.bytes) +
                   " for this network (" + std::to_string(e.vertices) + " vertices, " + std::to_string(e.edges) +
                   " edges, up to " + simplices + " simplices; network " + format_bytes(e.network_bytes) +
                   ", filtration " + format_bytes(e.filtration_bytes) + ", " + name + " " +
                   format_bytes(e.backend_bytes) + "), above the memory budget of " +
                   format_bytes(static_cast<double>(graph.memory_budget)) +
                   " (raise it with --memory-budget, or lower --max-hom)");
}

}  // namespace forcenet::topology
