// persistence_bench: time and peak memory of the persistence backends on
// generated contact-network-like inputs, and of the whole pd-tool pipeline
// from a file, all in one run so the ratios come from the same machine state.
//
// Inputs: 2D, a jittered triangular lattice whose contacts are kept with
// probability 2/3 (Z ~ 4); 3D, an FCC lattice whose contacts are kept with
// probability 1/2 (Z ~ 6). Forces are exponential with mean 1 (the tail of
// real force PDFs), continuous, so ties are rare, as in real data.
//
// Every measurement runs in a fresh child process (fork): the parent builds
// the input once; the child resets its peak-RSS mark (/proc/self/clear_refs),
// runs one method, and reports its wall time, its peak RSS and that peak
// minus the RSS at the start (the memory the method itself added on top of
// the input graph; free heap pages are returned first with malloc_trim so
// that reusing them counts). Nothing measured shares a heap with anything else.
//
// Methods: uf (union-find H0 alone = native with max_hom 0), gudhi,
// collapse (GUDHI's Flag_complex_edge_collapser, then gudhi on what remains),
// native. A diagram checksum per method shows they agree.
#include <CLI/CLI.hpp>

#include <gudhi/Flag_complex_edge_collapser.h>

#include <malloc.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include "forcenet/io/atomic_file.hpp"
#include "forcenet/io/contact_file.hpp"
#include "forcenet/io/diagram_file.hpp"
#include "forcenet/topology/persistence.hpp"

namespace ft = forcenet::topology;
using Clock = std::chrono::steady_clock;

namespace {

// --- inputs ---------------------------------------------------------------

ft::ContactNetwork lattice_network(int dim, std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::exponential_distribution<double> force(1.0);
  ft::ContactNetwork net(dim);
  std::vector<std::array<int, 3>> site;
  if (dim == 2) {
    const int side = std::max(2, static_cast<int>(std::lround(std::sqrt(static_cast<double>(n)))));
    for (int y = 0; y < side; ++y)
      for (int x = 0; x < side; ++x) site.push_back({x, y, 0});
  } else {
    // FCC: cubic grid points with an even coordinate sum.
    const int side = std::max(2, static_cast<int>(std::lround(std::cbrt(2.0 * static_cast<double>(n)))));
    for (int z = 0; z < side; ++z)
      for (int y = 0; y < side; ++y)
        for (int x = 0; x < side; ++x)
          if ((x + y + z) % 2 == 0) site.push_back({x, y, z});
  }
  const int side = dim == 2 ? site.back()[0] + 1 : std::max({site.back()[0], site.back()[1], site.back()[2]}) + 1;
  auto index = [&](int x, int y, int z) -> long {
    if (x < 0 || y < 0 || z < 0 || x >= side || y >= side || z >= side) return -1;
    if (dim == 2) return static_cast<long>(y) * side + x;
    if ((x + y + z) % 2) return -1;
    return (static_cast<long>(z) * side * side + static_cast<long>(y) * side + x) / 2;
  };
  for (std::size_t i = 0; i < site.size(); ++i) {
    net.add_particle(static_cast<forcenet::ParticleId>(i));
    const auto& s = site[i];
    const double r = 0.5 * (unit(rng) < 0.5 ? 1.0 : 1.4) / 1.4;
    const double jx = 0.1 * (unit(rng) - 0.5), jy = 0.1 * (unit(rng) - 0.5);
    if (dim == 2)
      net.set_geometry(static_cast<forcenet::ParticleIndex>(i), {s[0] + 0.5 * (s[1] % 2) + jx, s[1] * 0.866 + jy, 0.0}, r);
    else
      net.set_geometry(static_cast<forcenet::ParticleIndex>(i), {s[0] * 0.7071 + jx, s[1] * 0.7071 + jy, s[2] * 0.7071}, r);
  }
  // Half of the neighbour directions, so every contact is proposed once.
  std::vector<std::array<int, 3>> dirs;
  if (dim == 2) dirs = {{1, 0, 0}, {0, 1, 0}, {-1, 1, 0}};  // triangular lattice on offset rows, see below
  else dirs = {{1, 1, 0}, {1, -1, 0}, {1, 0, 1}, {1, 0, -1}, {0, 1, 1}, {0, 1, -1}};
  const double keep = dim == 2 ? 2.0 / 3.0 : 0.5;
  for (std::size_t i = 0; i < site.size(); ++i) {
    const auto& s = site[i];
    for (auto d : dirs) {
      // Offset rows: odd rows are shifted right, so their up-diagonal goes right.
      if (dim == 2 && d[1] == 1 && d[0] == -1 && s[1] % 2 == 1) d[0] = 1;
      const long j = index(s[0] + d[0], s[1] + d[1], s[2] + d[2]);
      if (j < 0 || !(unit(rng) < keep)) continue;
      net.add_contact(static_cast<forcenet::ParticleIndex>(i), static_cast<forcenet::ParticleIndex>(j),
                      force(rng) + 1e-6);
    }
  }
  return net;
}

ft::FilteredGraph filtration(const ft::ContactNetwork& net, int max_hom) {
  ft::FiltrationOptions o;
  o.max_hom = max_hom;
  return ft::build_filtration(net, o);
}

// --- measuring in a child ---------------------------------------------------

// Stage times of the end-to-end runs (read, filtration, persistence, write),
// filled by the child and passed back in its Measurement.
double g_stage_ms[4] = {};

struct Measurement {
  double stage_ms[4] = {};
  double ms = 0;
  double peak_mb = 0;   // peak RSS of the child during the method
  double extra_mb = 0;  // that peak minus the RSS when the method started
  std::size_t simplices = 0;
  std::uint64_t checksum = 0;
  bool ok = false;
};

double status_mb(const char* field) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::size_t n = std::strlen(field);
  while (std::getline(in, line))
    if (line.compare(0, n, field) == 0) return std::atof(line.c_str() + n + 1) / 1024.0;
  return 0;
}

std::uint64_t checksum(const std::vector<ft::Diagram>& diagrams) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&](double x) {
    std::uint64_t bits;
    std::memcpy(&bits, &x, sizeof bits);
    h = (h ^ bits) * 1099511628211ull;
  };
  for (const auto& d : diagrams) {
    mix(static_cast<double>(d.dim));
    for (const auto& p : d.pairs) mix(p.birth), mix(p.death);
    for (double b : d.essential) mix(b);
  }
  return h;
}

// Runs `method` (returning simplices and a checksum) in a child process.
template <class F>
Measurement in_child(F&& method, int best_of = 1) {
  int fds[2];
  if (pipe(fds) != 0) return {};
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    Measurement m;
    // Free heap pages inherited from the parent would otherwise be reused
    // without ever counting as new resident memory.
    malloc_trim(0);
    if (std::FILE* f = std::fopen("/proc/self/clear_refs", "w")) {
      std::fputs("5", f);  // resets VmHWM to the current RSS
      std::fclose(f);
    }
    const double start_mb = status_mb("VmRSS:");
    m.ms = 1e300;
    for (int k = 0; k < best_of; ++k) {
      const auto t0 = Clock::now();
      try {
        std::tie(m.simplices, m.checksum) = method();
        m.ok = true;
      } catch (const std::exception& e) {
        std::fprintf(stderr, "persistence_bench: %s\n", e.what());
      }
      m.ms = std::min(m.ms, std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    }
    m.peak_mb = status_mb("VmHWM:");
    std::copy(std::begin(g_stage_ms), std::end(g_stage_ms), m.stage_ms);
    m.extra_mb = m.peak_mb - start_mb;
    (void)!write(fds[1], &m, sizeof m);
    _exit(0);
  }
  close(fds[1]);
  Measurement m;
  if (read(fds[0], &m, sizeof m) != static_cast<ssize_t>(sizeof m)) m = {};
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  return m;
}

std::pair<std::size_t, std::uint64_t> run_backend(const char* name, const ft::FilteredGraph& graph) {
  std::size_t simplices = 0;
  const auto diagrams = ft::make_backend(name)->compute(graph, &simplices);
  return {simplices, checksum(diagrams)};
}

std::pair<std::size_t, std::uint64_t> run_collapse(const ft::FilteredGraph& graph) {
  // Sublevel form for GUDHI: -force.
  std::vector<std::tuple<std::uint32_t, std::uint32_t, double>> edges;
  edges.reserve(graph.edges.size());
  for (const auto& e : graph.edges) edges.emplace_back(e.u, e.v, -e.value);
  auto kept = Gudhi::collapse::flag_complex_collapse_edges(std::move(edges));
  ft::FilteredGraph collapsed;
  collapsed.dim = graph.dim;
  collapsed.max_hom = graph.max_hom;
  collapsed.max_simplex_dim = graph.max_simplex_dim;
  collapsed.vertex_value = graph.vertex_value;
  collapsed.edges.reserve(kept.size());
  for (const auto& [u, v, f] : kept) collapsed.edges.push_back({std::min(u, v), std::max(u, v), -f});
  std::sort(collapsed.edges.begin(), collapsed.edges.end(), [](const ft::FilteredEdge& a, const ft::FilteredEdge& b) {
    if (a.value != b.value) return a.value > b.value;
    return std::tie(a.u, a.v) < std::tie(b.u, b.v);
  });
  std::size_t simplices = 0;
  const auto diagrams = ft::make_backend("gudhi")->compute(collapsed, &simplices);
  return {simplices, checksum(diagrams)};
}

// The pd-tool diagrams path: read, filter, compute, write JSON atomically.
std::pair<std::size_t, std::uint64_t> run_file(const char* backend, const std::filesystem::path& file,
                                               const std::filesystem::path& out, int reps) {
  std::size_t simplices = 0;
  std::uint64_t sum = 0;
  auto lap = [](Clock::time_point& t, int stage) {
    const auto now = Clock::now();
    g_stage_ms[stage] += std::chrono::duration<double, std::milli>(now - t).count();
    t = now;
  };
  for (int r = 0; r < reps; ++r) {
    auto t = Clock::now();
    const auto backend_ptr = ft::make_backend(backend);
    const auto net = forcenet::io::read_contact_file(file, forcenet::io::companion_positions(file));
    lap(t, 0);
    const auto graph = ft::build_filtration(net, ft::FiltrationOptions{});
    lap(t, 1);
    auto result = ft::compute_persistence(graph, *backend_ptr);
    result.wall_contacts = net.wall_contact_count();
    lap(t, 2);
    forcenet::io::write_file_atomically(out, [&](std::ostream& os) {
      forcenet::io::write_diagrams(os, result, forcenet::io::DiagramFormat::Json);
    });
    lap(t, 3);
    simplices = result.simplices;
    sum = checksum(result.diagrams);
  }
  return {simplices, sum};
}

std::string check_mark(const Measurement& m, const Measurement& reference) {
  if (!m.ok) return "failed";
  return m.checksum == reference.checksum ? "same" : "DIFFERENT";
}

void print_memory_line(const Measurement& m, const char* what) {
  std::printf("    %-9s %10.1f ms  peak %8.1f MB  (+%8.1f MB over input)\n", what, m.ms, m.peak_mb, m.extra_mb);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"persistence_bench: native vs gudhi persistence on generated force networks"};
  std::vector<double> sizes2{1e3, 1e4, 1e5, 1e6};
  std::vector<double> sizes3{1e3, 1e4, 1e5};
  std::vector<std::string> methods{"uf", "gudhi", "collapse", "native"};
  std::vector<std::string> files;
  std::vector<double> file_sizes2{2000}, file_sizes3{4000};
  int reps = 20;
  std::string tmp = std::filesystem::temp_directory_path() / "forcenet-bench";
  app.add_option("--sizes-2d", sizes2, "2D particle counts (H0+H1)")->capture_default_str();
  app.add_option("--sizes-3d", sizes3, "3D particle counts (H0..H2)")->capture_default_str();
  app.add_option("--methods", methods, "Any of uf, gudhi, collapse, native")->capture_default_str();
  app.add_option("--e2e-2d", file_sizes2, "2D sizes for the end-to-end run from a file")->capture_default_str();
  app.add_option("--e2e-3d", file_sizes3, "3D sizes for the end-to-end run from a file")->capture_default_str();
  app.add_option("--files", files, "Also run end to end on these contact files");
  app.add_option("--reps", reps, "Repetitions of each end-to-end run (the time is per run)")->capture_default_str();
  app.add_option("--tmp", tmp, "Directory for generated files")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  auto wants = [&](const char* m) { return std::find(methods.begin(), methods.end(), m) != methods.end(); };

  std::printf("Backends (each a fresh child process; peak = VmHWM after clear_refs)\n");
  std::printf("%3s %8s %8s %9s | %8s %9s %9s %9s | %8s %7s | %8s %8s %7s | %7s %7s | %s\n", "dim", "N", "E",
              "simplices", "uf ms", "gudhi ms", "coll. ms", "native ms", "gudhi/nat", "nat/uf", "uf+f ms",
              "nat+f ms", "ratio", "gudhiMB", "natMB", "diagrams");
  for (int dim : {2, 3}) {
    for (double size : dim == 2 ? sizes2 : sizes3) {
      const auto n = static_cast<std::size_t>(size);
      const auto net = lattice_network(dim, n, 42 + n);
      const int max_hom = dim - 1;
      const auto graph = filtration(net, max_hom);
      ft::FilteredGraph h0 = graph;
      h0.max_hom = 0;
      h0.max_simplex_dim = 1;
      // Small inputs are timed best of 3 (the machine is shared); large ones once.
      const int best = n >= 1000000 ? 1 : 3;
      Measurement uf, gudhi, collapse, native, uf_net, native_net;
      if (wants("uf")) uf = in_child([&] { return run_backend("native", h0); }, best);
      if (wants("gudhi")) gudhi = in_child([&] { return run_backend("gudhi", graph); }, best);
      if (wants("collapse")) collapse = in_child([&] { return run_collapse(graph); }, best);
      if (wants("native")) native = in_child([&] { return run_backend("native", graph); }, best);
      // The same from the network: building the filtration (sorting the
      // contacts) included, which is what an H0-only user pays too.
      if (wants("uf")) uf_net = in_child([&] { return run_backend("native", filtration(net, 0)); }, best);
      if (wants("native")) native_net = in_child([&] { return run_backend("native", filtration(net, max_hom)); }, best);
      std::printf("%3d %8zu %8zu %9zu | %8.1f %9.1f %9.1f %9.1f | %7.1fx %6.2fx | %8.1f %8.1f %6.2fx | %7.1f %7.1f | "
                  "collapse %s, native %s\n",
                  dim, graph.vertex_count(), graph.edges.size(), gudhi.simplices, uf.ms, gudhi.ms, collapse.ms,
                  native.ms, gudhi.ms / native.ms, native.ms / uf.ms, uf_net.ms, native_net.ms,
                  native_net.ms / uf_net.ms, gudhi.extra_mb, native.extra_mb, check_mark(collapse, gudhi).c_str(),
                  check_mark(native, gudhi).c_str());
      std::fflush(stdout);
      if (n >= 1000000 || (dim == 3 && n >= 100000)) {
        print_memory_line(uf, "uf");
        print_memory_line(gudhi, "gudhi");
        print_memory_line(collapse, "collapse");
        print_memory_line(native, "native");
      }
    }
  }

  // End to end from a file: the pd-tool `diagrams` path with default options.
  std::filesystem::create_directories(tmp);
  std::vector<std::filesystem::path> inputs;
  for (int dim : {2, 3})
    for (double size : dim == 2 ? file_sizes2 : file_sizes3) {
      const auto n = static_cast<std::size_t>(size);
      const auto path = std::filesystem::path(tmp) / ("lattice" + std::to_string(dim) + "d_" + std::to_string(n) + ".contacts");
      const auto net = lattice_network(dim, n, 7 + n);
      forcenet::io::write_file_atomically(path, [&](std::ostream& os) { forcenet::io::write_contacts(os, net, "persistence_bench"); });
      auto positions = path;
      positions.replace_extension(".positions");
      forcenet::io::write_file_atomically(positions, [&](std::ostream& os) { forcenet::io::write_positions(os, net, "persistence_bench"); });
      inputs.push_back(path);
    }
  for (const auto& f : files) inputs.emplace_back(f);
  std::printf("\nEnd to end from a file (read + filtration + persistence + JSON), mean of %d runs\n", reps);
  std::printf("%-28s %10s %10s %9s | %-31s | %-31s | %s\n", "file", "gudhi ms", "native ms", "gudhi/nat",
              "gudhi: read filt pers write", "native: read filt pers write", "diagrams");
  const auto out = std::filesystem::path(tmp) / "out.json";
  for (const auto& file : inputs) {
    const auto g = in_child([&] { return run_file("gudhi", file, out, reps); });
    const auto nat = in_child([&] { return run_file("native", file, out, reps); });
    const double n = reps;
    std::printf("%-28s %10.2f %10.2f %8.1fx | %7.2f %7.2f %7.2f %7.2f | %7.2f %7.2f %7.2f %7.2f | %s\n",
                file.filename().c_str(), g.ms / n, nat.ms / n, g.ms / nat.ms, g.stage_ms[0] / n, g.stage_ms[1] / n,
                g.stage_ms[2] / n, g.stage_ms[3] / n, nat.stage_ms[0] / n, nat.stage_ms[1] / n, nat.stage_ms[2] / n,
                nat.stage_ms[3] / n, check_mark(nat, g).c_str());
  }
  return 0;
}
