// Benchmark of the diagram distances against python3-gudhi on the same
// diagrams: forcenet's bottleneck (GUDHI's Bottleneck.h plus the exactness
// certificate) and exact W_1, W_2, against gudhi.bottleneck_distance (e = 0)
// and Hera (bottleneck, and Wasserstein with relative error 1e-12), timed in a
// child process by apps/bench/distance_bench_hera.py. Prints one row per
// method with the time (best of --repeats), the value and the ratio.
//
//   distance_bench A.json B.json [--dim K] [--cap] [--repeats R]
//
// A and B are diagram JSON files (`pd-tool diagrams FILE -o A.json`).
#include <CLI/CLI.hpp>

#include <array>
#include <chrono>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <string>

#include "forcenet/error.hpp"
#include "forcenet/io/diagram_json.hpp"
#include "forcenet/topology/distance.hpp"

namespace ft = forcenet::topology;

namespace {

std::pair<double, double> best_of(int repeats, const std::function<double()>& f) {
  double best = 1e300, value = 0;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    value = f();
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return {best, value};
}

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"distance_bench: forcenet's diagram distances against python3-gudhi on the same diagrams"};
  std::string a_path, b_path, python = "/usr/bin/python3";
  int dim = 0, repeats = 3;
  bool cap = false;
  app.add_option("A", a_path, "First diagram JSON")->required();
  app.add_option("B", b_path, "Second diagram JSON")->required();
  app.add_option("--dim", dim, "Homology dimension")->capture_default_str();
  app.add_flag("--cap", cap, "Essential classes as points (b, 0)");
  app.add_option("--repeats", repeats, "Best of this many runs")->capture_default_str();
  app.add_option("--python", python, "python3 with gudhi")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    const auto a = forcenet::io::read_diagram_json(std::filesystem::path(a_path));
    const auto b = forcenet::io::read_diagram_json(std::filesystem::path(b_path));
    const auto& x = a.diagram(dim);
    const auto& y = b.diagram(dim);
    const auto policy = cap ? ft::EssentialPolicy::Cap : ft::EssentialPolicy::Match;
    std::printf("diagrams: H%d, %zu + %zu points (%zu + %zu essential), essential %s\n", dim, x.size(), y.size(),
                x.essential.size(), y.essential.size(), cap ? "capped" : "matched");

    // The baseline, same diagrams, in a child process.
    const std::string script = std::string(FORCENET_BENCH_DIR) + "/distance_bench_hera.py";
    const std::string command = quote(python) + " " + quote(script) + " " + quote(a_path) + " " + quote(b_path) + " " +
                                std::to_string(dim) + " " + (cap ? "1" : "0") + " " + std::to_string(repeats);
    std::map<std::string, std::pair<double, std::string>> baseline;
    std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
    if (!pipe) throw forcenet::Error("cannot run " + command);
    std::array<char, 512> line{};
    while (std::fgets(line.data(), static_cast<int>(line.size()), pipe.get())) {
      char name[128], value[128];
      double seconds = 0;
      if (std::sscanf(line.data(), "%127s %lf %127s", name, &seconds, value) == 3) baseline[name] = {seconds, value};
    }

    struct Row {
      const char* name;
      std::function<double()> run;
      const char* against;
    };
    const Row rows[] = {
        {"forcenet_bottleneck", [&] { return ft::bottleneck_distance(x, y, policy); }, "gudhi_bottleneck_e0"},
        {"forcenet_bottleneck", [&] { return ft::bottleneck_distance(x, y, policy); }, "hera_bottleneck"},
        {"forcenet_wasserstein_p1", [&] { return ft::wasserstein_distance(x, y, 1, policy); }, "hera_wasserstein_p1"},
        {"forcenet_wasserstein_p2", [&] { return ft::wasserstein_distance(x, y, 2, policy); }, "hera_wasserstein_p2"},
    };
    std::printf("%-24s %12s %22s   %-22s %12s %22s %8s\n", "method", "seconds", "value", "baseline", "seconds",
                "value", "ratio");
    for (const auto& r : rows) {
      const auto [t, v] = best_of(repeats, r.run);
      const auto it = baseline.find(r.against);
      const double bt = it == baseline.end() ? 0 : it->second.first;
      std::printf("%-24s %12.6f %22.17g   %-22s %12.6f %22s %8.2f\n", r.name, t, v, r.against, bt,
                  it == baseline.end() ? "(missing)" : it->second.second.c_str(), t > 0 ? bt / t : 0.0);
    }
  } catch (const forcenet::Error& e) {
    std::fprintf(stderr, "distance_bench: %s\n", e.what());
    return 2;
  }
  return 0;
}
