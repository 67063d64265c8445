// stage_bench: where the time of `pd-tool diagrams` goes, stage by stage
// (read, filtration, persistence, write), with the filtration build timed
// twice: as it is now and as it was before issue 15 (a copy of the old code
// below, kept as the baseline: hash-free already, but a comparison sort of
// 64-bit pair keys for the duplicate check and a comparison sort of the
// edges). Both builds must give the same graph, bit for bit; the program
// fails otherwise.
//
//   stage_bench FILE.contacts [FILE...] [--reps R] [--backend native|gudhi] [--normalize mean|none]
//               [--rattlers keep|remove]
//
// Runs are interleaved (one of each stage per repetition) and the medians
// printed, so that a change in machine load hits both filtration builds alike.
// Times are the thread's CPU time (CLOCK_THREAD_CPUTIME_ID, page faults
// included), not wall time: on a shared machine the wall time of a 10 ms
// stage mostly measures how long the scheduler kept us waiting.
#include <CLI/CLI.hpp>

#include <unistd.h>

#include <algorithm>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "forcenet/error.hpp"
#include "forcenet/io/atomic_file.hpp"
#include "forcenet/io/contact_file.hpp"
#include "forcenet/io/diagram_file.hpp"
#include "forcenet/topology/filtration.hpp"
#include "forcenet/topology/persistence.hpp"

namespace ft = forcenet::topology;

namespace {

// --- the filtration build before issue 15 (the baseline) -------------------

std::uint64_t pair_key(forcenet::ParticleIndex a, forcenet::ParticleIndex b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t{a} << 32) | b;
}

ft::FilteredGraph build_filtration_before(const ft::ContactNetwork& network, const ft::FiltrationOptions& options) {
  ft::FilteredGraph g;
  std::tie(g.dim, g.max_hom) = ft::resolve_dimensions(network, options);
  const bool fill = options.three_cycles == ft::ThreeCycles::Fill;
  g.max_simplex_dim = (g.max_hom == 0 || !fill) ? 1 : g.max_hom + 1;
  if (options.max_simplex_dim > 0) g.max_simplex_dim = std::min(g.max_simplex_dim, options.max_simplex_dim);
  g.normalization = options.normalize;
  g.memory_budget = options.memory_budget;
  g.particles = network.particle_count();
  std::vector<unsigned char> keep(network.particle_count(), 1);
  if (options.rattlers == ft::RattlerPolicy::Remove) {
    const auto degree = network.degrees(true);
    for (std::size_t p = 0; p < degree.size(); ++p)
      if (degree[p] < 2) {
        keep[p] = 0;
        ++g.rattlers_removed;
      }
  }
  std::vector<std::size_t> kept;
  kept.reserve(network.contact_count());
  forcenet::Force sum = 0;
  for (std::size_t c = 0; c < network.contact_count(); ++c) {
    if (!keep[network.contact_i(c)] || !keep[network.contact_j(c)]) continue;
    kept.push_back(c);
    sum += network.force(c);
    if (network.force(c) == 0) ++g.zero_force_contacts;
  }
  {
    std::vector<std::uint64_t> keys;
    keys.reserve(kept.size());
    for (std::size_t c : kept) keys.push_back(pair_key(network.contact_i(c), network.contact_j(c)));
    std::sort(keys.begin(), keys.end());
    if (std::adjacent_find(keys.begin(), keys.end()) != keys.end()) throw forcenet::InputError("duplicate contact");
  }
  g.contacts = kept.size();
  g.mean_force = kept.empty() ? 0 : sum / static_cast<forcenet::Force>(kept.size());
  g.scale = (options.normalize == ft::Normalization::Mean && g.mean_force > 0) ? g.mean_force : 1;
  constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> vertex_of(network.particle_count(), kNone);
  for (std::size_t c : kept)
    if (network.force(c) / g.scale > 0) vertex_of[network.contact_i(c)] = vertex_of[network.contact_j(c)] = 0;
  for (std::size_t p = 0; p < vertex_of.size(); ++p) {
    if (vertex_of[p] == kNone) continue;
    vertex_of[p] = static_cast<std::uint32_t>(g.vertex_particle.size());
    g.vertex_particle.push_back(static_cast<forcenet::ParticleIndex>(p));
  }
  g.vertex_value.assign(g.vertex_particle.size(), 0);
  g.edges.reserve(kept.size());
  for (std::size_t c : kept) {
    const forcenet::Force value = network.force(c) / g.scale;
    if (!(value > 0)) continue;
    std::uint32_t u = vertex_of[network.contact_i(c)], v = vertex_of[network.contact_j(c)];
    if (u > v) std::swap(u, v);
    g.edges.push_back({u, v, value});
    g.vertex_value[u] = std::max(g.vertex_value[u], value);
    g.vertex_value[v] = std::max(g.vertex_value[v], value);
  }
  std::sort(g.edges.begin(), g.edges.end(), [](const ft::FilteredEdge& a, const ft::FilteredEdge& b) {
    if (a.value != b.value) return a.value > b.value;
    if (a.u != b.u) return a.u < b.u;
    return a.v < b.v;
  });
  return g;
}

bool same_graph(const ft::FilteredGraph& x, const ft::FilteredGraph& y) {
  if (x.edges.size() != y.edges.size() || x.vertex_particle != y.vertex_particle ||
      x.vertex_value != y.vertex_value || x.contacts != y.contacts || x.rattlers_removed != y.rattlers_removed ||
      x.zero_force_contacts != y.zero_force_contacts || x.mean_force != y.mean_force || x.scale != y.scale)
    return false;
  for (std::size_t e = 0; e < x.edges.size(); ++e)
    if (x.edges[e].u != y.edges[e].u || x.edges[e].v != y.edges[e].v || x.edges[e].value != y.edges[e].value)
      return false;
  return true;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : (v.size() % 2 ? v[v.size() / 2] : (v[v.size() / 2 - 1] + v[v.size() / 2]) / 2);
}

double cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"stage_bench: pd-tool diagrams stage by stage, filtration build before and after issue 15"};
  std::vector<std::string> files;
  int reps = 11;
  std::string backend_name = "native", normalize = "none", rattlers = "keep";
  app.add_option("FILES", files, "Contact files (their .positions companions are read when present)")->required();
  app.add_option("--reps", reps, "Interleaved repetitions (medians are printed)")->capture_default_str();
  app.add_option("--backend", backend_name, "Persistence backend")->capture_default_str();
  app.add_option("--normalize", normalize, "mean or none (pd-tool's --normalize)")->capture_default_str();
  app.add_option("--rattlers", rattlers, "keep or remove (pd-tool's --rattlers)")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    const auto backend = ft::make_backend(backend_name);
    ft::FiltrationOptions options;
    options.normalize = normalize == "mean" ? ft::Normalization::Mean : ft::Normalization::None;
    // Issue 15 measured --normalize none --rattlers keep; pd-tool's defaults are mean and remove.
    options.rattlers = rattlers == "remove" ? ft::RattlerPolicy::Remove : ft::RattlerPolicy::Keep;
    const auto out = std::filesystem::temp_directory_path() / ("stage_bench_" + std::to_string(::getpid()) + ".json");
    std::printf("%-28s %8s %8s | %8s %10s %10s %7s %8s %8s | %9s\n", "file", "contacts", "MB", "read ms",
                "filt. bef.", "filt. aft.", "ratio", "pers ms", "write ms", "total aft");
    for (const auto& file : files) {
      std::vector<double> read, before, after, pers, write;
      std::size_t contacts = 0;
      for (int r = 0; r < reps; ++r) {
        double t0 = cpu_ms();
        const auto network = forcenet::io::read_contact_file(file, forcenet::io::companion_positions(file));
        read.push_back(cpu_ms() - t0);
        contacts = network.contact_count();
        // The two builds take turns at going first: on a busy VM fresh pages
        // cost ~10 us each, and the second build reuses what the first freed.
        ft::FilteredGraph old_graph, graph;
        for (int turn = 0; turn < 2; ++turn) {
          t0 = cpu_ms();
          if ((turn == 0) == (r % 2 == 0)) {
            old_graph = build_filtration_before(network, options);
            before.push_back(cpu_ms() - t0);
          } else {
            graph = ft::build_filtration(network, options);
            after.push_back(cpu_ms() - t0);
          }
        }
        if (!same_graph(old_graph, graph)) throw forcenet::Error(file + ": the two filtration builds differ");
        t0 = cpu_ms();
        auto result = ft::compute_persistence(graph, *backend);
        result.wall_contacts = network.wall_contact_count();
        pers.push_back(cpu_ms() - t0);
        t0 = cpu_ms();
        forcenet::io::write_file_atomically(out, [&](std::ostream& os) {
          forcenet::io::write_diagrams(os, result, forcenet::io::DiagramFormat::Json);
        });
        write.push_back(cpu_ms() - t0);
      }
      std::filesystem::remove(out);
      const double mb = static_cast<double>(std::filesystem::file_size(file)) / 1e6;
      const double b = median(before), a = median(after);
      std::printf("%-28s %8zu %8.2f | %8.2f %10.2f %10.2f %6.2fx %8.2f %8.2f | %9.2f\n",
                  std::filesystem::path(file).filename().string().c_str(), contacts, mb, median(read), b, a,
                  a > 0 ? b / a : 0.0, median(pers), median(write),
                  median(read) + a + median(pers) + median(write));
    }
  } catch (const forcenet::Error& e) {
    std::fprintf(stderr, "stage_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
