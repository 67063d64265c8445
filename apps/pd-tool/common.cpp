#include "common.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "forcenet/error.hpp"
#include "forcenet/io/atomic_file.hpp"
#include "forcenet/io/contact_file.hpp"
#include "forcenet/topology/measures.hpp"
#include "forcenet/topology/persistence.hpp"
#include "forcenet/topology/resources.hpp"

namespace pdtool {

namespace ft = forcenet::topology;

void add_input_options(CLI::App& cmd, NetworkOptions& o) {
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
}

void add_network_options(CLI::App& cmd, NetworkOptions& o) {
  add_input_options(cmd, o);
  cmd.add_option("--three-cycles", o.three_cycles, "Fill 3-cycles (and all cliques), or keep them as loops")
      ->check(CLI::IsMember({"fill", "keep"}))
      ->capture_default_str();
  cmd.add_option("--dim", o.dim, "Dimension 2 or 3 (default: from the file or positions, else 2)")
      ->check(CLI::IsMember({2, 3}));
  cmd.add_option("--max-hom", o.max_hom, "Highest homology dimension (default: dim - 1)")
      ->check(CLI::Range(0, 3));
  cmd.add_option("--max-simplex-dim", o.max_simplex_dim,
                 "Stop the complex at this simplex dimension, e.g. 2 in 3D: triangles filled, tetrahedra "
                 "hollow, so every 4-clique is a void (default 0: the full flag complex)")
      ->check(CLI::Range(0, 4));
  std::string known;
  for (const auto& n : ft::backend_names()) known += (known.empty() ? "" : ", ") + n;
  o.backend = std::string(ft::default_backend_name());
  cmd.add_option("--backend", o.backend, "Persistence backend (" + known + ")")->capture_default_str();
  cmd.add_option("--memory-budget", o.memory_budget,
                 "Refuse a network whose persistence would need more memory than this (estimated before "
                 "building: 8G, 512M, a number of bytes, or none)")
      ->capture_default_str();
  cmd.add_flag("--timing", o.timing, "Print the time of each stage to stderr");
  const char* group = "External formats (docs/lammps.md)";
  cmd.add_option("--atoms", o.atoms, "LAMMPS atom dump (dump custom) of a dump local FILE; default: FILE.atoms")
      ->group(group);
  cmd.add_option("--lammps-id1", o.lammps_id1, "dump local column of the first atom id")->group(group);
  cmd.add_option("--lammps-id2", o.lammps_id2, "dump local column of the second atom id")->group(group);
  cmd.add_option("--lammps-normal", o.lammps_normal, "dump local column of the normal force")->group(group);
  cmd.add_option("--lammps-tangential", o.lammps_tangential,
                 "dump local column(s) of the tangential force: its magnitude, or 2-3 components")
      ->delimiter(',')
      ->group(group);
  cmd.add_option("--lammps-force", o.lammps_force, "dump local column that is the force magnitude itself")->group(group);
  cmd.add_option("--lammps-wall", o.lammps_walls,
                 "WALL=FIX: wall contacts from the per-atom array of a fix wall/gran(/region) ... contacts "
                 "in the atom dump, e.g. y-=f_floor (repeatable)")
      ->group(group);
  cmd.add_option("--fstat-wall", o.fstat_walls, "WALL=J: the MercuryDPM wall listed as partner j < 0, e.g. y-=-1")
      ->group(group);
}

ft::FiltrationOptions filtration_options(const NetworkOptions& o) {
  ft::FiltrationOptions f;
  f.normalize = o.normalize == "none" ? ft::Normalization::None : ft::Normalization::Mean;
  f.rattlers = o.rattlers == "keep" ? ft::RattlerPolicy::Keep : ft::RattlerPolicy::Remove;
  f.three_cycles = o.three_cycles == "keep" ? ft::ThreeCycles::Keep : ft::ThreeCycles::Fill;
  f.dim = o.dim;
  f.max_hom = o.max_hom;
  f.max_simplex_dim = o.max_simplex_dim;
  f.memory_budget = ft::parse_memory_size(o.memory_budget);
  return f;
}

namespace {

ft::Wall wall_option(const std::string& name, const std::string& option) {
  if (auto w = ft::parse_wall(name)) return *w;
  throw forcenet::InputError(option + ": unknown wall name '" + name + "' (walls are x- x+ y- y+ z- z+)");
}

std::pair<std::string, std::string> split_assignment(const std::string& text, const std::string& option) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
    throw forcenet::InputError(option + ": expected WALL=VALUE, got '" + text + "'");
  return {text.substr(0, eq), text.substr(eq + 1)};
}

}  // namespace

forcenet::io::SourceOptions source_options(const NetworkOptions& o) {
  forcenet::io::SourceOptions s;
  if (!o.positions.empty()) s.positions = o.positions;
  s.no_positions = o.no_positions;
  if (!o.atoms.empty()) s.atoms = o.atoms;
  auto& local = s.lammps.local;
  local.id1 = o.lammps_id1;
  local.id2 = o.lammps_id2;
  local.force = o.lammps_force;
  local.normal = o.lammps_normal;
  local.tangential = o.lammps_tangential;
  for (const auto& w : o.lammps_walls) {
    auto [wall, fix] = split_assignment(w, "--lammps-wall");
    s.lammps.atoms.walls.push_back({wall_option(wall, "--lammps-wall"), fix});
  }
  for (const auto& w : o.fstat_walls) {
    auto [wall, j] = split_assignment(w, "--fstat-wall");
    std::size_t used = 0;
    long long value = 0;
    try {
      value = std::stoll(j, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != j.size() || value >= 0)
      throw forcenet::InputError("--fstat-wall: J must be a negative integer (the partner index of the wall), got '" + j + "'");
    s.fstat.walls.emplace_back(value, wall_option(wall, "--fstat-wall"));
  }
  s.lammps.dim = o.dim;
  s.fstat.dim = o.dim;
  return s;
}

std::unique_ptr<ft::SnapshotSource> open_source(const NetworkOptions& o) {
  return forcenet::io::open_snapshot_source(o.file, source_options(o));
}

ft::ContactNetwork load_network(const NetworkOptions& o) {
  // Contact files (and anything that is not a LAMMPS dump or .fstat) keep the
  // contact reader's own messages, e.g. for a missing file or a directory.
  std::error_code ec;
  const bool external = std::filesystem::is_regular_file(o.file, ec) &&
                        forcenet::io::detect_source_kind(o.file) != forcenet::io::SourceKind::ContactFile;
  if (!external) {
    std::optional<std::filesystem::path> positions;
    if (!o.positions.empty()) positions = o.positions;
    else if (!o.no_positions) positions = forcenet::io::companion_positions(o.file);
    return forcenet::io::read_contact_file(o.file, positions);
  }
  auto source = open_source(o);
  auto first = source->next();
  if (!first) throw forcenet::ParseError(o.file, 0, "holds no snapshot");
  if (auto second = source->next())
    throw forcenet::ParseError(o.file, 0, "holds more than one snapshot (" + first->label + ", " + second->label +
                                              ", ...); pd-tool series walks them all");
  return std::move(first->network);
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

std::vector<double> parse_thresholds(const std::string& spec) {
  const bool grid = spec.find(':') != std::string::npos;
  const char sep = grid ? ':' : ',';
  std::vector<double> values;
  std::size_t start = 0;
  while (true) {
    const auto end = spec.find(sep, start);
    const std::string part = spec.substr(start, end == std::string::npos ? std::string::npos : end - start);
    double value = 0;
    auto [ptr, ec] = std::from_chars(part.data(), part.data() + part.size(), value);
    if (part.empty() || ec != std::errc() || ptr != part.data() + part.size())
      throw forcenet::InputError("--thresholds: '" + part + "' is not a number");
    values.push_back(value);
    if (end == std::string::npos) break;
    start = end + 1;
  }
  if (grid) {
    if (values.size() != 3)
      throw forcenet::InputError("--thresholds: a grid is START:STOP:STEP, got '" + spec + "'");
    values = ft::threshold_grid(values[0], values[1], values[2]);
  }
  for (double t : values)
    if (!(t >= 0)) throw forcenet::InputError("--thresholds: thresholds must be non-negative, got " + format_number(t));
  return values;
}

std::string format_number(double value) {
  if (std::isnan(value)) return "nan";
  char buffer[32];
  auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  (void)ec;
  return std::string(buffer, end);
}

void write_output(const std::string& path, const std::function<void(std::ostream&)>& write) {
  if (path.empty() || path == "-") {
    forcenet::io::write_standard_output(write);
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
