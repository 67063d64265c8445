// Benchmark of the diagram distances against python3-gudhi on the same
// diagrams: forcenet's exact bottleneck (topology/src/distance.cpp, its own
// matching with a certificate) and exact W_1, W_2, against gudhi.bottleneck_distance (e = 0),
// Hera (bottleneck; Wasserstein at the loosest delta whose value agrees with
// forcenet's exact one to 1e-9 relative) and POT's exact ot.emd2 (W_p as a
// transport problem), timed in a child process by
// apps/bench/distance_bench_hera.py. Prints one row per method with the CPU
// time (best of --repeats), the value, the peer's configuration and the ratio.
//
//   distance_bench A.json B.json [--dim K] [--cap] [--repeats R]
//   distance_bench --random N [--seed S] [--repeats R]
//   distance_bench --split A.json [--dim K] [--repeats R]
//
// A and B are diagram JSON files (`pd-tool diagrams FILE -o A.json`). With
// --random, two independent random diagrams of N finite points each (plus one
// essential class near birth 3, matched) are written to a temporary folder and compared:
// births uniform in [1, 2], lifespans uniform in [0.5, 1], so that every point
// lies far nearer to points of the other diagram than to the diagonal (all
// points contested, the hard case for the matching). The number of
// contested points is printed. With --split, the finite pairs of one diagram
// (in its canonical order) are dealt alternately into two diagrams, its
// essential classes dropped: two halves of one real diagram (e.g. the H1 pairs
// of apps/bench/data/big2d), as contested as real pairs of networks are.
#include <CLI/CLI.hpp>

#include <array>
#include <ctime>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <unistd.h>
#include <vector>

#include "forcenet/error.hpp"
#include "forcenet/io/atomic_file.hpp"
#include "forcenet/io/diagram_file.hpp"
#include "forcenet/io/diagram_json.hpp"
#include "forcenet/topology/distance.hpp"

namespace ft = forcenet::topology;

namespace {

// CPU seconds of this process, as the baseline script measures its own: on
// a shared machine wall time measures the other sessions as much as the method.
double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec) * 1e-9;
}

std::pair<double, double> best_of(int repeats, const std::function<double()>& f) {
  double best = 1e300, value = 0;
  for (int r = 0; r < repeats; ++r) {
    const double t0 = cpu_seconds();
    value = f();
    best = std::min(best, cpu_seconds() - t0);
  }
  return {best, value};
}

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

ft::PersistenceResult random_diagram(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> birth(1.0, 2.0), lifespan(0.5, 1.0);
  ft::PersistenceResult r;
  r.max_hom = 0;
  r.diagrams.resize(1);
  for (std::size_t k = 0; k < n; ++k) {
    const double b = birth(rng);
    r.diagrams[0].pairs.push_back({b, b - lifespan(rng)});
  }
  // Essential classes at nearly the same birth: their gap (1e-3 at most) is
  // far below the finite distance, which is what the benchmark measures.
  r.diagrams[0].essential.push_back(3 + 1e-3 * birth(rng));
  r.diagrams[0].canonicalize();
  return r;
}

// Points nearer (L-infinity) to some point of the other diagram than to the diagonal.
std::size_t contested(const ft::Diagram& x, const ft::Diagram& y) {
  std::size_t count = 0;
  for (const auto& p : x.pairs)
    for (const auto& q : y.pairs)
      if (std::max(std::abs(p.birth - q.birth), std::abs(p.death - q.death)) < p.lifespan() / 2) {
        ++count;
        break;
      }
  return count;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"distance_bench: forcenet's diagram distances against python3-gudhi on the same diagrams"};
  std::string a_path, b_path, split_path, python = "/usr/bin/python3";
  bool no_pot = false;
  int dim = 0, repeats = 3;
  bool cap = false;
  std::size_t random_points = 0;
  std::uint64_t seed = 1;
  app.add_option("A", a_path, "First diagram JSON");
  app.add_option("B", b_path, "Second diagram JSON");
  app.add_option("--random", random_points, "Compare two random all-contested diagrams of this many points");
  app.add_option("--seed", seed, "Seed of --random")->capture_default_str();
  app.add_option("--dim", dim, "Homology dimension")->capture_default_str();
  app.add_flag("--cap", cap, "Essential classes as points (b, 0)");
  app.add_option("--repeats", repeats, "Best of this many runs")->capture_default_str();
  app.add_option("--split", split_path, "Compare the two halves of this diagram's finite pairs (of --dim)");
  app.add_option("--python", python, "python3 with gudhi")->capture_default_str();
  app.add_flag("--no-pot", no_pot, "Skip POT's ot.emd (its cost matrix is (n+m)^2 doubles)");
  CLI11_PARSE(app, argc, argv);
  std::filesystem::path scratch;
  try {
    if (random_points > 0) {
      scratch = std::filesystem::temp_directory_path() / ("distance_bench_" + std::to_string(::getpid()));
      std::filesystem::create_directories(scratch);
      a_path = (scratch / "a.json").string();
      b_path = (scratch / "b.json").string();
      for (const auto& [path, s] : {std::pair{a_path, seed}, std::pair{b_path, seed + 1000}}) {
        const auto r = random_diagram(random_points, s);
        forcenet::io::write_file_atomically(path, [&](std::ostream& out) {
          forcenet::io::write_diagrams(out, r, forcenet::io::DiagramFormat::Json);
        });
      }
    } else if (!split_path.empty()) {
      scratch = std::filesystem::temp_directory_path() / ("distance_bench_" + std::to_string(::getpid()));
      std::filesystem::create_directories(scratch);
      const auto whole = forcenet::io::read_diagram_json(std::filesystem::path(split_path));
      const auto& d = whole.diagram(dim);
      ft::PersistenceResult half[2];
      for (auto& h : half) {
        h.max_hom = dim;
        h.diagrams.resize(static_cast<std::size_t>(dim) + 1);
        for (int k = 0; k <= dim; ++k) h.diagrams[static_cast<std::size_t>(k)].dim = k;
      }
      for (std::size_t k = 0; k < d.pairs.size(); ++k) half[k % 2].diagrams[static_cast<std::size_t>(dim)].pairs.push_back(d.pairs[k]);
      a_path = (scratch / "a.json").string();
      b_path = (scratch / "b.json").string();
      for (int h = 0; h < 2; ++h) {
        half[h].diagrams[static_cast<std::size_t>(dim)].canonicalize();
        forcenet::io::write_file_atomically(h ? b_path : a_path, [&](std::ostream& out) {
          forcenet::io::write_diagrams(out, half[h], forcenet::io::DiagramFormat::Json);
        });
      }
    } else if (a_path.empty() || b_path.empty()) {
      throw forcenet::InputError("give two diagram files, or --random N");
    }
    const auto a = forcenet::io::read_diagram_json(std::filesystem::path(a_path));
    const auto b = forcenet::io::read_diagram_json(std::filesystem::path(b_path));
    const auto& x = a.diagram(dim);
    const auto& y = b.diagram(dim);
    const auto policy = cap ? ft::EssentialPolicy::Cap : ft::EssentialPolicy::Match;
    std::printf("diagrams: H%d, %zu + %zu points (%zu + %zu essential), essential %s; contested: %zu + %zu\n", dim,
                x.size(), y.size(), x.essential.size(), y.essential.size(), cap ? "capped" : "matched",
                contested(x, y), contested(y, x));

    struct Row {
      const char* name;
      std::function<double()> run;
      std::vector<const char*> against;
    };
    const Row rows[] = {
        {"forcenet_bottleneck", [&] { return ft::bottleneck_distance(x, y, policy); }, {"gudhi_bottleneck_e0", "hera_bottleneck"}},
        {"forcenet_wasserstein_p1", [&] { return ft::wasserstein_distance(x, y, 1, policy); }, {"hera_wasserstein_p1", "pot_emd_p1"}},
        {"forcenet_wasserstein_p2", [&] { return ft::wasserstein_distance(x, y, 2, policy); }, {"hera_wasserstein_p2", "pot_emd_p2"}},
    };
    // forcenet first: its exact W_1 and W_2 tell the baseline script which Hera delta is accurate enough.
    std::vector<std::pair<double, double>> ours;
    for (const auto& r : rows) ours.push_back(best_of(repeats, r.run));
    char values[128];
    std::snprintf(values, sizeof values, " %.17g %.17g", ours[1].second, ours[2].second);

    // The baselines, same diagrams, in a child process.
    const std::string script = std::string(FORCENET_BENCH_DIR) + "/distance_bench_hera.py";
    const std::string command = quote(python) + " " + quote(script) + " " + quote(a_path) + " " + quote(b_path) + " " +
                                std::to_string(dim) + " " + (cap ? "1" : "0") + " " + std::to_string(repeats) + values +
                                (no_pot ? " --no-pot" : "");
    struct Baseline {
      double seconds = 0;
      std::string value, note;
    };
    std::map<std::string, Baseline> baseline;
    std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
    if (!pipe) throw forcenet::Error("cannot run " + command);
    std::array<char, 512> line{};
    while (std::fgets(line.data(), static_cast<int>(line.size()), pipe.get())) {
      char name[128], value[128], note[128] = "";
      double seconds = 0;
      if (std::sscanf(line.data(), "%127s %lf %127s %127s", name, &seconds, value, note) >= 3)
        baseline[name] = {seconds, value, note};
    }
    std::printf("%-24s %12s %22s   %-20s %-12s %12s %22s %8s\n", "method", "seconds", "value", "baseline", "config",
                "seconds", "value", "ratio");
    for (std::size_t k = 0; k < std::size(rows); ++k)
      for (const char* against : rows[k].against) {
        const auto [t, v] = ours[k];
        const auto it = baseline.find(against);
        const double bt = it == baseline.end() ? 0 : it->second.seconds;
        std::printf("%-24s %12.6f %22.17g   %-20s %-12s %12.6f %22s %8.2f\n", rows[k].name, t, v, against,
                    it == baseline.end() ? "" : it->second.note.c_str(), bt,
                    it == baseline.end() ? "(missing)" : it->second.value.c_str(), t > 0 ? bt / t : 0.0);
      }
  } catch (const forcenet::Error& e) {
    std::fprintf(stderr, "distance_bench: %s\n", e.what());
    if (!scratch.empty()) std::filesystem::remove_all(scratch);
    return 2;
  }
  if (!scratch.empty()) std::filesystem::remove_all(scratch);
  return 0;
}
