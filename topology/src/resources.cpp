#include "forcenet/topology/resources.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <vector>

#include "forcenet/error.hpp"

namespace forcenet::topology {

namespace {

// Bytes per simplex, measured (docs/reliability.md: peak RSS of K_100 in 3D,
// 280-340 bytes per simplex). GUDHI keeps every simplex: a Simplex_tree node
// in a flat_map, a filtration-order handle and the cohomology's union-find,
// key and cocycle entries.
constexpr double kGudhiBytesPerSimplex = 300;
// The native backend keeps the adjacency (two 8-byte neighbours per edge plus
// offsets), the apparent-pair table (4 bytes per edge), the union-find and,
// for H2 and above, the list of uncleared triangles (8 bytes each, up to 16
// with the vector's growth) or tetrahedra (12, up to 24). Cochains of
// non-apparent pairs come on top; they are few on contact networks and are
// not bounded here.
constexpr double kNativeBytesPerEdge = 16 + 4 + 1;
constexpr double kNativeBytesPerVertex = 8 + 4 + 1;

}  // namespace

ComplexEstimate estimate_complex(const FilteredGraph& graph, std::string_view backend) {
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
  if (backend == "gudhi") {
    e.backend_bytes = kGudhiBytesPerSimplex * e.simplices;
  } else {
    e.backend_bytes = kNativeBytesPerEdge * static_cast<double>(e.edges) +
                      kNativeBytesPerVertex * static_cast<double>(e.vertices);
    // Only the top built dimension's simplices are listed (H_k needs the (k+1)-simplices
    // as cofacets, which are enumerated, never stored; the k-simplices are the columns).
    if (graph.max_hom >= 2) e.backend_bytes += 16 * e.triangles;
    if (graph.max_hom >= 3) e.backend_bytes += 24 * e.tetrahedra;
  }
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

void check_memory_budget(const FilteredGraph& graph, std::string_view backend) {
  if (graph.memory_budget == 0) return;
  const ComplexEstimate e = estimate_complex(graph, backend);
  if (e.bytes <= static_cast<double>(graph.memory_budget)) return;
  char simplices[32];
  std::snprintf(simplices, sizeof simplices, "%.3g", e.simplices);
  throw InputError("the " + std::string(backend) + " backend would need about " + format_bytes(e.bytes) +
                   " for this network (" + std::to_string(e.vertices) + " vertices, " + std::to_string(e.edges) +
                   " edges, up to " + simplices + " simplices; network " + format_bytes(e.network_bytes) +
                   ", filtration " + format_bytes(e.filtration_bytes) + ", " + std::string(backend) + " " +
                   format_bytes(e.backend_bytes) + "), above the memory budget of " +
                   format_bytes(static_cast<double>(graph.memory_budget)) +
                   " (raise it with --memory-budget, or lower --max-hom)");
}

}  // namespace forcenet::topology
