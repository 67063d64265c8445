// peer_bench: forcenet's persistence against the other codes a user could
// run on the same filtration, on the same contact files, in one run:
//
//   GUDHI   forcenet's "gudhi" backend: Simplex_tree (fast-persistence
//           options) with the vertices at max incident force and the edges at
//           their force, expansion(2), Persistent_cohomology over Z/2;
//   PHAT    the boundary matrix of the same filtration (vertices, edges and
//           filled 3-cycles in filtration order), reduced over Z/2 with
//           PHAT's default column type (bit_tree_pivot_column), by
//           twist_reduction on the matrix and on its dual (cohomology); the
//           reduction alone and the whole thing (building the matrix from
//           the sorted edges included) are timed;
//   ripser  the Debian ripser CLI on the same weighted graph as a sparse
//           distance matrix (`--format sparse --dim 1`, one line `i j d` per
//           edge with d = f_max - f: the superlevel filtration in force is
//           ripser's sublevel filtration in d, and its Rips complex with these
//           edge values is the flag complex, the 3-cycles filled); a process,
//           so it is timed as one (reading its text input included), beside
//           `--threshold 0` on the same file (reading and set-up) and, with --pd-tool,
//           the whole `pd-tool diagrams` process on the contact file.
//
// Every peer's diagram is checked against forcenet's native one: GUDHI's and
// PHAT's exactly (the same doubles); ripser's to float precision (it reads
// and computes in float), H1 fully and H0 by its deaths (ripser starts every
// vertex at d = 0, which moves H0 births only: its deaths are the merge
// values of the graph, which hold forcenet's H0 deaths). Times are CPU time,
// best of --reps: this process's for the in-process methods, the child's
// (user + system) for the processes; pin it (taskset -c 1).
//
//   peer_bench [--reps R] [--ripser ripser] [--pd-tool PATH] FILE...
//
// Only 2D networks (H0 and H1, simplices up to triangles).
#include <CLI/CLI.hpp>

#include <phat/algorithms/twist_reduction.h>
#include <phat/boundary_matrix.h>
#include <phat/compute_persistence_pairs.h>
#include <phat/persistence_pairs.h>
#include <phat/representations/default_representations.h>

#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "bench_timing.hpp"
#include "forcenet/error.hpp"
#include "forcenet/io/contact_file.hpp"
#include "forcenet/topology/persistence.hpp"

namespace ft = forcenet::topology;
namespace fs = std::filesystem;

namespace {

// CPU time of this process: on a shared machine wall time measures the other
// sessions as much as the method (every method here runs on one thread).
constexpr auto kClock = forcenet::bench::CpuClock::Process;
double now_ms() { return forcenet::bench::cpu_ms(kClock); }

template <class F>
double best_ms(int reps, F&& f) {
  return forcenet::bench::best_of(forcenet::bench::time_runs(reps, kClock, f));
}

// --- PHAT -------------------------------------------------------------------

// The filtration as PHAT columns: for each edge in decreasing force, its
// vertices not seen yet (a vertex's value is its largest incident force, so it
// enters with its first edge), the edge, then the triangles it completes (both
// other edges already in). Column values kept for reading the pairs back.
struct PhatFiltration {
  phat::boundary_matrix<phat::bit_tree_pivot_column> matrix;
  std::vector<double> value;
  std::vector<phat::dimension> dim;  // the reductions change the matrix (the dual one its dimensions too)
};

PhatFiltration phat_filtration(const ft::FilteredGraph& g) {
  const std::size_t n = g.vertex_count();
  std::vector<std::int64_t> vertex_col(n, -1);
  // Adjacency of the edges seen so far: neighbour -> column of the edge, kept
  // sorted by neighbour for the intersection.
  std::vector<std::vector<std::pair<std::uint32_t, std::int64_t>>> adj(n);
  std::vector<std::vector<phat::index>> cols;
  std::vector<phat::dimension> dims;
  std::vector<double> value;
  cols.reserve(n + 3 * g.edges.size());
  for (const auto& e : g.edges) {
    for (const std::uint32_t x : {e.u, e.v})
      if (vertex_col[x] < 0) {
        vertex_col[x] = static_cast<std::int64_t>(cols.size());
        cols.emplace_back();
        dims.push_back(0);
        value.push_back(g.vertex_value[x]);
      }
    const auto edge_col = static_cast<phat::index>(cols.size());
    cols.push_back({std::min(vertex_col[e.u], vertex_col[e.v]), std::max(vertex_col[e.u], vertex_col[e.v])});
    dims.push_back(1);
    value.push_back(e.value);
    // Triangles u v w with u-w and v-w already present.
    const auto& a = adj[e.u];
    const auto& b = adj[e.v];
    std::size_t p = 0, q = 0;
    while (p < a.size() && q < b.size()) {
      if (a[p].first < b[q].first) ++p;
      else if (b[q].first < a[p].first) ++q;
      else {
        std::vector<phat::index> t{a[p].second, b[q].second, edge_col};
        std::sort(t.begin(), t.end());
        cols.push_back(std::move(t));
        dims.push_back(2);
        value.push_back(e.value);
        ++p, ++q;
      }
    }
    auto insert = [](auto& list, std::uint32_t w, std::int64_t col) {
      list.insert(std::upper_bound(list.begin(), list.end(), std::make_pair(w, col)), {w, col});
    };
    insert(adj[e.u], e.v, edge_col);
    insert(adj[e.v], e.u, edge_col);
  }
  PhatFiltration f;
  f.matrix.set_num_cols(static_cast<phat::index>(cols.size()));
  for (std::size_t c = 0; c < cols.size(); ++c) {
    f.matrix.set_dim(static_cast<phat::index>(c), dims[c]);
    f.matrix.set_col(static_cast<phat::index>(c), cols[c]);
  }
  f.value = std::move(value);
  f.dim = std::move(dims);
  return f;
}

std::vector<ft::Diagram> phat_diagrams(const PhatFiltration& f, const phat::persistence_pairs& pairs) {
  std::vector<ft::Diagram> d(2);
  d[0].dim = 0, d[1].dim = 1;
  const auto n = static_cast<phat::index>(f.value.size());
  std::vector<char> paired(static_cast<std::size_t>(n), 0);
  for (phat::index k = 0; k < pairs.get_num_pairs(); ++k) {
    const auto [b, x] = pairs.get_pair(k);
    paired[static_cast<std::size_t>(b)] = paired[static_cast<std::size_t>(x)] = 1;
    const double vb = f.value[static_cast<std::size_t>(b)], vx = f.value[static_cast<std::size_t>(x)];
    if (vb > vx) d[static_cast<std::size_t>(f.dim[static_cast<std::size_t>(b)])].pairs.push_back({vb, vx});
  }
  for (phat::index c = 0; c < n; ++c)
    if (!paired[static_cast<std::size_t>(c)] && f.dim[static_cast<std::size_t>(c)] < 2)
      d[static_cast<std::size_t>(f.dim[static_cast<std::size_t>(c)])].essential.push_back(f.value[static_cast<std::size_t>(c)]);
  for (auto& x : d) x.canonicalize();
  return d;
}

// --- ripser -----------------------------------------------------------------

// Runs argv with stdout to `out`; returns the child's CPU milliseconds (user
// + system, from wait4), or -1 on failure.
double run_process(const std::vector<std::string>& argv, const fs::path& out) {
  std::fflush(nullptr);  // else the child's copy of our stdout buffer is written twice
  const pid_t pid = fork();
  if (pid == 0) {
    std::FILE* f = std::freopen(out.c_str(), "w", stdout);
    if (!f) _exit(127);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execvp(args[0], args.data());
    _exit(127);
  }
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  const double ms = (static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) * 1e3 +
                     static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec) * 1e-3);
  return WIFEXITED(status) && WEXITSTATUS(status) == 0 ? ms : -1;
}

// ripser's intervals per dimension: " [b,d)" or " [b, )".
std::vector<std::vector<std::pair<double, double>>> read_ripser(const fs::path& path) {
  std::vector<std::vector<std::pair<double, double>>> dims;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("persistence intervals in dim", 0) == 0) dims.emplace_back();
    const auto open = line.find('[');
    if (open == std::string::npos || dims.empty()) continue;
    const auto comma = line.find(',', open);
    const double b = std::stod(line.substr(open + 1, comma - open - 1));
    const std::string rest = line.substr(comma + 1);
    const double d = rest.find_first_not_of(' ') == rest.find(')') ? INFINITY : std::stod(rest);
    dims.back().push_back({b, d});
  }
  return dims;
}

// --- checks -----------------------------------------------------------------

bool same(const std::vector<ft::Diagram>& a, const std::vector<ft::Diagram>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (a[k].pairs != b[k].pairs || a[k].essential != b[k].essential) return false;
  return true;
}

// ripser's diagram in d = fmax - f against forcenet's in f, to tolerance tol
// (absolute, in force units): H1 pairs and essential births; H0 deaths and
// the number of essential classes.
// The values of the edges that merge two components (Kruskal over the sorted
// edges): the deaths of every H0 class, the zero-length ones included.
std::vector<double> merge_values(const ft::FilteredGraph& g) {
  std::vector<std::uint32_t> parent(g.vertex_count());
  for (std::uint32_t k = 0; k < parent.size(); ++k) parent[k] = k;
  auto find = [&](std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  std::vector<double> out;
  for (const auto& e : g.edges) {
    const auto a = find(e.u), b = find(e.v);
    if (a != b) parent[a] = b, out.push_back(e.value);
  }
  return out;
}

std::string compare_ripser(const std::vector<ft::Diagram>& ours, const std::vector<std::vector<std::pair<double, double>>>& r,
                           const std::vector<double>& merges, double fmax, double tol) {
  if (r.size() < 2) return "ripser printed " + std::to_string(r.size()) + " dimensions";
  std::ostringstream why;
  auto close_sets = [&](std::vector<double> x, std::vector<double> y, const char* what) {
    std::sort(x.begin(), x.end()), std::sort(y.begin(), y.end());
    if (x.size() != y.size()) {
      why << what << ": " << x.size() << " against " << y.size() << "; ";
      return;
    }
    double worst = 0;
    for (std::size_t k = 0; k < x.size(); ++k) worst = std::max(worst, std::abs(x[k] - y[k]));
    if (worst > tol) why << what << ": differ by " << worst << "; ";
  };
  // H1 pairs: compare births and deaths as sorted lists of pairs (lexicographic by birth).
  std::vector<std::pair<double, double>> h1_ours, h1_rip;
  std::vector<double> e1_ours, e1_rip, d0_ours, d0_rip;
  for (const auto& p : ours[1].pairs) h1_ours.push_back({fmax - p.birth, fmax - p.death});
  for (double b : ours[1].essential) e1_ours.push_back(fmax - b);
  for (const auto& [b, d] : r[1]) (std::isinf(d) ? e1_rip.push_back(b) : h1_rip.push_back({b, d}));
  // ripser starts every vertex at d = 0, so each merge is a pair (0, d) for
  // it, while forcenet's vertex enters with its first edge and a vertex merged
  // by that edge gives a zero-length pair (dropped): H0 is compared as the
  // merge values of the same graph, which hold forcenet's H0 deaths.
  for (double m : merges) d0_ours.push_back(fmax - m);
  std::size_t e0_rip = 0;
  for (const auto& [b, d] : r[0]) std::isinf(d) ? ++e0_rip : (d0_rip.push_back(d), 0);
  // ripser drops pairs with d == b in float; forcenet's dropped those with equal doubles.
  auto drop_short = [&](std::vector<std::pair<double, double>>& v) {
    v.erase(std::remove_if(v.begin(), v.end(), [&](const auto& p) { return p.second - p.first <= tol; }), v.end());
    std::sort(v.begin(), v.end());
  };
  drop_short(h1_ours), drop_short(h1_rip);
  d0_ours.erase(std::remove_if(d0_ours.begin(), d0_ours.end(), [&](double d) { return d <= tol; }), d0_ours.end());
  d0_rip.erase(std::remove_if(d0_rip.begin(), d0_rip.end(), [&](double d) { return d <= tol; }), d0_rip.end());
  std::vector<double> hb_o, hd_o, hb_r, hd_r;
  for (auto& [b, d] : h1_ours) hb_o.push_back(b), hd_o.push_back(d);
  for (auto& [b, d] : h1_rip) hb_r.push_back(b), hd_r.push_back(d);
  close_sets(hb_o, hb_r, "H1 births");
  close_sets(hd_o, hd_r, "H1 deaths");
  close_sets(e1_ours, e1_rip, "H1 essential");
  close_sets(d0_ours, d0_rip, "H0 deaths");
  if (ours[0].essential.size() != e0_rip)
    why << "H0 essential: " << ours[0].essential.size() << " against " << e0_rip << "; ";
  const std::string s = why.str();
  return s.empty() ? "same (to " + std::to_string(tol) + ")" : "DIFFERENT: " + s;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"peer_bench: forcenet's persistence against GUDHI, PHAT and ripser on the same filtration"};
  std::vector<std::string> files;
  int reps = 5;
  std::string ripser = "ripser", pd_tool;
  std::string tmp = fs::temp_directory_path() / "forcenet-peer-bench";
  app.add_option("files", files, "Contact files (2D)")->required();
  app.add_option("--reps", reps, "Best of this many runs")->capture_default_str();
  app.add_option("--ripser", ripser, "The ripser executable ('' to skip)")->capture_default_str();
  app.add_option("--pd-tool", pd_tool, "Also time the whole pd-tool diagrams process");
  app.add_option("--tmp", tmp, "Scratch directory")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    fs::create_directories(tmp);
    for (const auto& file : files) {
      ft::ContactNetwork net(2);
      const double t_read =
          best_ms(reps, [&] { net = forcenet::io::read_contact_file(file, forcenet::io::companion_positions(file)); });
      if (net.dim() != 2) throw forcenet::InputError(file + ": peer_bench handles 2D networks only");
      ft::FiltrationOptions opts;
      opts.normalize = ft::Normalization::None;
      opts.rattlers = ft::RattlerPolicy::Keep;
      ft::FilteredGraph graph;
      const double t_filt = best_ms(reps, [&] { graph = ft::build_filtration(net, opts); });
      const auto native = ft::make_backend("native");
      const auto gudhi = ft::make_backend("gudhi");
      std::vector<ft::Diagram> d_native, d_gudhi, d_phat, d_phat_dual;
      std::size_t simplices = 0;
      const double t_native = best_ms(reps, [&] { d_native = native->compute(graph); });
      const double t_gudhi = best_ms(reps, [&] { d_gudhi = gudhi->compute(graph, &simplices); });
      // PHAT: build the matrix, then reduce (primal and dual), each timed.
      double t_phat_build = 1e300, t_phat_reduce = 1e300, t_phat_dual = 1e300;
      std::size_t columns = 0;
      for (int r = 0; r < reps; ++r) {
        double t0 = now_ms();
        auto f = phat_filtration(graph);
        t_phat_build = std::min(t_phat_build, now_ms() - t0);
        columns = static_cast<std::size_t>(f.matrix.get_num_cols());
        auto copy = f.matrix;
        phat::persistence_pairs pairs;
        t0 = now_ms();
        phat::compute_persistence_pairs<phat::twist_reduction>(pairs, f.matrix);
        t_phat_reduce = std::min(t_phat_reduce, now_ms() - t0);
        d_phat = phat_diagrams(f, pairs);
        phat::persistence_pairs dual_pairs;
        t0 = now_ms();
        phat::compute_persistence_pairs_dualized<phat::twist_reduction>(dual_pairs, copy);
        t_phat_dual = std::min(t_phat_dual, now_ms() - t0);
        d_phat_dual = phat_diagrams(f, dual_pairs);
      }
      const double fmax = graph.edges.empty() ? 0.0 : graph.edges.front().value;
      std::printf("== %s: %zu particles, %zu contacts, %zu vertices, %zu edges, %zu simplices (PHAT columns %zu); "
                  "H0 %zu + %zu, H1 %zu + %zu essential\n",
                  fs::path(file).filename().c_str(), net.particle_count(), net.contact_count(), graph.vertex_count(),
                  graph.edges.size(), simplices, columns, d_native[0].pairs.size(), d_native[0].essential.size(),
                  d_native[1].pairs.size(), d_native[1].essential.size());
      std::printf("  forcenet read %.2f ms, filtration %.2f ms, persistence (native) %.2f ms; filtration + persistence %.2f ms\n",
                  t_read, t_filt, t_native, t_filt + t_native);
      const double ours = t_native;
      std::printf("  %-58s %9.2f ms  %6.2fx  diagrams %s\n", "GUDHI (forcenet's gudhi backend, from the same sorted edges)",
                  t_gudhi, t_gudhi / ours, same(d_gudhi, d_native) ? "same" : "DIFFERENT");
      std::printf("  %-58s %9.2f ms  %6.2fx  diagrams %s\n", "PHAT twist, bit_tree_pivot_column: reduction only", t_phat_reduce,
                  t_phat_reduce / ours, same(d_phat, d_native) ? "same" : "DIFFERENT");
      std::printf("  %-58s %9.2f ms  %6.2fx\n", "PHAT twist: matrix build + reduction", t_phat_build + t_phat_reduce,
                  (t_phat_build + t_phat_reduce) / ours);
      std::printf("  %-58s %9.2f ms  %6.2fx  diagrams %s\n", "PHAT twist dualized (cohomology): reduction only", t_phat_dual,
                  t_phat_dual / ours, same(d_phat_dual, d_native) ? "same" : "DIFFERENT");
      std::printf("  %-58s %9.2f ms  %6.2fx\n", "PHAT twist dualized: matrix build + reduction", t_phat_build + t_phat_dual,
                  (t_phat_build + t_phat_dual) / ours);
      double best_peer = std::min({t_gudhi, t_phat_reduce, t_phat_dual});
      const char* best_name = best_peer == t_gudhi ? "GUDHI" : best_peer == t_phat_reduce ? "PHAT twist" : "PHAT twist dualized";
      if (!ripser.empty()) {
        const fs::path sparse = fs::path(tmp) / "graph.sparse", out = fs::path(tmp) / "ripser.out";
        {
          std::ofstream s(sparse);
          s.precision(17);
          for (const auto& e : graph.edges) s << e.u << ' ' << e.v << ' ' << fmax - e.value << '\n';
        }
        // The read and set-up alone: the same file with --threshold 0 (no edge
        // enters; ripser's --dim 0 asserts on sparse input in this version).
        double t_r1 = 1e300, t_r0 = 1e300;
        for (int r = 0; r < reps; ++r) {
          const double a = run_process({ripser, "--format", "sparse", "--dim", "1", sparse.string()}, out);
          if (a < 0) throw forcenet::Error("ripser failed on " + sparse.string());
          t_r1 = std::min(t_r1, a);
        }
        const auto rip = read_ripser(out);
        for (int r = 0; r < reps; ++r)
          t_r0 = std::min(t_r0, run_process({ripser, "--format", "sparse", "--dim", "1", "--threshold", "0", sparse.string()},
                                            fs::path(tmp) / "ripser0.out"));
        const double tol = 1e-5 * std::max(1.0, fmax);
        std::printf("  %-58s %9.2f ms  %6.2fx  diagrams %s\n", "ripser --format sparse --dim 1 (process, text input)",
                    t_r1, t_r1 / ours, compare_ripser(d_native, rip, merge_values(graph), fmax, tol).c_str());
        std::printf("  %-58s %9.2f ms  (so the computation %.2f ms: %.2fx)\n", "ripser --threshold 0 (process: read and set-up)", t_r0,
                    t_r1 - t_r0, (t_r1 - t_r0) / ours);
        if (t_r1 - t_r0 < best_peer) best_peer = t_r1 - t_r0, best_name = "ripser (computation)";
        if (!pd_tool.empty()) {
          double t_pd = 1e300;
          for (int r = 0; r < reps; ++r)
            t_pd = std::min(t_pd, run_process({pd_tool, "diagrams", file, "--normalize", "none", "--rattlers", "keep",
                                               "-o", (fs::path(tmp) / "pd.json").string()},
                                              fs::path(tmp) / "pd.out"));
          std::printf("  %-58s %9.2f ms  (ripser process / pd-tool process = %.2fx)\n",
                      "pd-tool diagrams FILE --normalize none --rattlers keep", t_pd, t_r1 / t_pd);
        }
      }
      std::printf("  fastest peer: %s, %.2f ms: forcenet persistence is %.2fx faster (goal 5x)\n", best_name, best_peer,
                  best_peer / ours);
      std::fflush(stdout);
    }
  } catch (const forcenet::Error& e) {
    std::fprintf(stderr, "peer_bench: %s\n", e.what());
    return 2;
  }
  return 0;
}
