#include "common.hpp"

#include <cstdio>
#include <iostream>

#include "forcenet/error.hpp"
#include "forcenet/io/atomic_file.hpp"
#include "forcenet/io/contact_file.hpp"
#include "forcenet/topology/persistence.hpp"

namespace pdtool {

namespace ft = forcenet::topology;

void add_network_options(CLI::App& cmd, NetworkOptions& o) {
  cmd.add_option("FILE", o.file, "Contact file (docs/formats.md)")->required();
  cmd.add_option("--positions", o.positions,
                 "Positions file (id x y [z] r); default: FILE with extension .positions, if it exists");
  cmd.add_flag("--no-positions", o.no_positions, "Ignore any companion positions file");
  cmd.add_option("--normalize", o.normalize, "Divide forces by the mean contact force, or not")
      ->check(CLI::IsMember({"mean", "none"}))
      ->capture_default_str();
  cmd.add_option("--rattlers", o.rattlers, "Remove particles with fewer than 2 contacts, or keep them")
      ->check(CLI::IsMember({"remove", "keep"}))
      ->capture_default_str();
  cmd.add_option("--three-cycles", o.three_cycles, "Fill 3-cycles (and all cliques), or keep them as loops")
      ->check(CLI::IsMember({"fill", "keep"}))
      ->capture_default_str();
  cmd.add_option("--dim", o.dim, "Dimension 2 or 3 (default: from the file or positions, else 2)")
      ->check(CLI::IsMember({2, 3}));
  cmd.add_option("--max-hom", o.max_hom, "Highest homology dimension (default: dim - 1)")
      ->check(CLI::Range(0, 3));
  std::string known;
  for (const auto& n : ft::backend_names()) known += (known.empty() ? "" : ", ") + n;
  o.backend = std::string(ft::default_backend_name());
  cmd.add_option("--backend", o.backend, "Persistence backend (" + known + ")")->capture_default_str();
  cmd.add_flag("--timing", o.timing, "Print the time of each stage to stderr");
}

ft::FiltrationOptions filtration_options(const NetworkOptions& o) {
  ft::FiltrationOptions f;
  f.normalize = o.normalize == "none" ? ft::Normalization::None : ft::Normalization::Mean;
  f.rattlers = o.rattlers == "keep" ? ft::RattlerPolicy::Keep : ft::RattlerPolicy::Remove;
  f.three_cycles = o.three_cycles == "keep" ? ft::ThreeCycles::Keep : ft::ThreeCycles::Fill;
  f.dim = o.dim;
  f.max_hom = o.max_hom;
  return f;
}

ft::ContactNetwork load_network(const NetworkOptions& o) {
  std::optional<std::filesystem::path> positions;
  if (!o.positions.empty()) positions = o.positions;
  else if (!o.no_positions) positions = forcenet::io::companion_positions(o.file);
  return forcenet::io::read_contact_file(o.file, positions);
}

ft::PersistenceResult run_persistence(const NetworkOptions& o) {
  StageTimer timer(o.timing);
  const auto backend = ft::make_backend(o.backend);  // unknown names fail before any reading
  const auto network = load_network(o);
  timer.lap("read");
  const auto graph = ft::build_filtration(network, filtration_options(o));
  timer.lap("filtration");
  auto result = ft::compute_persistence(graph, *backend);
  result.wall_contacts = network.wall_contact_count();
  timer.lap("persistence");
  return result;
}

void write_output(const std::string& path, const std::function<void(std::ostream&)>& write) {
  if (path.empty() || path == "-") {
    write(std::cout);
    std::cout.flush();
    if (!std::cout) throw forcenet::Error("cannot write to standard output");
    return;
  }
  forcenet::io::write_file_atomically(path, write);
}

void StageTimer::lap(const char* stage) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  const double ms = std::chrono::duration<double, std::milli>(now - start_).count();
  std::fprintf(stderr, "pd-tool: %-12s %9.3f ms\n", stage, ms);
  start_ = now;
}

}  // namespace pdtool
