#include "common.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <mutex>

#include <oneapi/tbb/task_arena.h>
#include <unistd.h>

#include "forcenet/error.hpp"
#include "forcenet/io/atomic_file.hpp"
#include "forcenet/io/contact_file.hpp"
#include "forcenet/io/input_file.hpp"
#include "forcenet/io/mercury.hpp"
#include "forcenet/topology/measures.hpp"
#include "forcenet/topology/persistence.hpp"
#include "forcenet/topology/resources.hpp"

namespace pdtool {

namespace ft = forcenet::topology;

void add_dim_option(CLI::App& cmd, NetworkOptions& o) {
  cmd.add_option("--dim", o.dim,
                 "Spatial dimension 2 or 3 (default: from the header or positions; without either, 2, said on "
                 "stderr, unless the network cannot be 2D)")
      ->check(spatial_dimension());
}

void add_external_options(CLI::App& cmd, NetworkOptions& o) {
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
  cmd.add_option("--columns", o.columns,
                 "ROLE=NAME,...: FILE is a table whose header names its columns (CSV); roles i, j, force or normal, "
                 "tangential, e.g. i=id_a,j=id_b,force=f")
      ->delimiter(',')
      ->group(group);
  cmd.add_option("--fstat-normal", o.fstat_normal,
                 "Force of a .fstat contact: total sqrt(fn^2+ft^2), signed fn (fn < 0 left out), clip max(fn,0), "
                 "or refuse a negative fn")
      ->check(CLI::IsMember(forcenet::frontend::choices::fstat_normal))
      ->capture_default_str()
      ->group(group);
  cmd.add_option("--fstat-noncontact", o.fstat_noncontact,
                 "The .fstat lines with a negative overlap (liquid bridges, no contact): drop or keep")
      ->check(CLI::IsMember(forcenet::frontend::choices::fstat_noncontact))
      ->capture_default_str()
      ->group(group);
}

void add_input_options(CLI::App& cmd, NetworkOptions& o) {
  cmd.add_option("FILE", o.file,
                 "Contact file (docs/formats.md; gzip is read as it is, - is standard input), LAMMPS dump or .fstat")
      ->required();
  cmd.add_option("--positions", o.positions,
                 "Positions file (id x y [z] r); default: FILE with extension .positions, if it exists");
  cmd.add_flag("--no-positions", o.no_positions, "Ignore any companion positions file");
  cmd.add_option("--normalize", o.normalize,
                 "mean: divide forces by the mean particle-particle force after rattler removal; none: raw forces")
      ->check(CLI::IsMember(forcenet::frontend::choices::normalize))
      ->capture_default_str();
  cmd.add_option("--rattlers", o.rattlers, "Remove particles with fewer than 2 contacts, or keep them")
      ->check(CLI::IsMember(forcenet::frontend::choices::rattlers))
      ->capture_default_str();
  add_dim_option(cmd, o);
  add_external_options(cmd, o);
}

void add_three_cycles_option(CLI::App& cmd, NetworkOptions& o) {
  cmd.add_option("--three-cycles", o.three_cycles, "Fill 3-cycles (and all cliques), or keep them as loops")
      ->check(CLI::IsMember(forcenet::frontend::choices::three_cycles))
      ->capture_default_str();
}

void add_persistence_options(CLI::App& cmd, NetworkOptions& o) {
  add_three_cycles_option(cmd, o);
  cmd.add_option("--max-hom", o.max_hom, "Highest homology dimension (default: dim - 1)")
      ->check(CLI::Range(0, 3));
  cmd.add_option("--max-simplex-dim", o.max_simplex_dim,
                 "Stop the complex at this simplex dimension, e.g. 2 in 3D: triangles filled, tetrahedra "
                 "hollow, so every 4-clique is a void (default 0: the full flag complex)")
      ->check(CLI::Range(0, 4));
  add_backend_options(cmd, o);
}

void add_backend_options(CLI::App& cmd, NetworkOptions& o) {
  std::string known;
  for (const auto& n : ft::backend_names()) known += (known.empty() ? "" : ", ") + n;
  o.backend = std::string(ft::default_backend_name());
  cmd.add_option("--backend", o.backend, "Persistence backend (" + known + ")")->capture_default_str();
  cmd.add_option("--memory-budget", o.memory_budget,
                 "Refuse a network whose persistence would need more memory than this (estimated before "
                 "building: 8G, 512M, a number of bytes, or none)")
      ->capture_default_str();
}

void add_timing_option(CLI::App& cmd, NetworkOptions& o) {
  cmd.add_flag("--timing", o.timing, "Print the time of each stage to stderr");
}

void add_output_option(CLI::App& cmd, std::string& output, const std::string& what) {
  cmd.add_option("-o,--output", output, what);
}

void add_network_options(CLI::App& cmd, NetworkOptions& o) {
  add_input_options(cmd, o);
  add_persistence_options(cmd, o);
  add_timing_option(cmd, o);
}

namespace {
std::vector<std::string> g_arguments;
}

void remember_arguments(int argc, char** argv) { g_arguments.assign(argv + 1, argv + argc); }

std::string typed_option(std::initializer_list<const char*> names) {
  for (const auto& arg : g_arguments)
    for (const char* name : names) {
      const std::string n(name);
      const bool is_long = n.size() > 2;
      if (arg == n || (is_long && arg.rfind(n + "=", 0) == 0) || (!is_long && arg.size() > 2 && arg.rfind(n, 0) == 0))
        return n;
    }
  return *(names.end() - 1);
}

CLI::Validator spatial_dimension() {
  return CLI::Validator(
      [](std::string& value) -> std::string {
        if (value == "2" || value == "3") return {};
        if (value == "0" || value == "1")
          return "the spatial dimension is 2 or 3; a homology dimension is --hom-dim " + value +
                 " in distance and locate, --max-hom " + value + " elsewhere";
        return "the spatial dimension is 2 or 3, got '" + value + "'";
      },
      "2|3");
}

void add_jobs_option(CLI::App& cmd, int& jobs, const std::string& what) {
  cmd.add_option("-j,--jobs", jobs, what + " (default 0: one per core; 1: serial; the output is the same)")
      ->check(CLI::Range(0, 1024));
}

int thread_count(int jobs) { return jobs > 0 ? jobs : tbb::this_task_arena::max_concurrency(); }

void add_wasserstein_p_option(CLI::App& cmd, double& p, bool& given) {
  cmd.add_option_function<double>(
         "--p",
         [&p, &given](double value) {
           p = value;
           given = true;
         },
         "Order of the Wasserstein distance W_p (p >= 1; only with --metric wasserstein)")
      ->default_str(std::to_string(forcenet::frontend::defaults::wasserstein_p));
}

void reject_bottleneck_p(const std::string& what) {
  throw forcenet::InputError("--p is the order of the Wasserstein distance; the bottleneck " + what +
                             " has none (drop --p, or use --metric wasserstein)");
}

namespace {

// Coin graphs (the contact graphs of non-overlapping disks) are planar, so a
// 2D network has at most 3V - 6 contacts and 3V - 8 triangles among the V
// particles that touch something. Beyond those proofs: in 2D a contact is a
// side of at most two triangles, one on each side of it, unless a disk fits in
// the gap between three touching disks (smaller than 0.155 of its neighbours
// when they are equal); a 3D packing breaks that all the time.
std::string why_not_planar(const ft::ContactNetwork& network) {
  const std::size_t n = network.particle_count();
  std::vector<std::vector<forcenet::ParticleIndex>> adjacent(n);
  for (std::size_t c = 0; c < network.contact_count(); ++c) {
    const auto i = network.contact_i(c), j = network.contact_j(c);
    adjacent[i].push_back(j);
    adjacent[j].push_back(i);
  }
  std::size_t touching = 0, edges = 0;
  for (auto& a : adjacent) {
    std::sort(a.begin(), a.end());
    a.erase(std::unique(a.begin(), a.end()), a.end());
    if (!a.empty()) ++touching;
    edges += a.size();
  }
  edges /= 2;
  if (touching < 3) return {};
  if (edges > 3 * touching - 6)
    return std::to_string(edges) + " contacts among " + std::to_string(touching) +
           " particles, more than the 3N - 6 a 2D packing can have";
  std::size_t triangles = 0, crowded = 0;  // crowded: contacts that are sides of 3 or more triangles
  for (forcenet::ParticleIndex i = 0; i < n; ++i)
    for (auto j : adjacent[i]) {
      if (j <= i) continue;
      const auto& a = adjacent[i];
      const auto& b = adjacent[j];
      std::size_t common = 0, beyond = 0;
      for (auto x = a.begin(), y = b.begin(); x != a.end() && y != b.end();) {
        if (*x < *y) ++x;
        else if (*y < *x) ++y;
        else {
          ++common;
          beyond += *x > j;
          ++x, ++y;
        }
      }
      triangles += beyond;
      crowded += common >= 3;
    }
  if (triangles > 3 * touching - 8)
    return std::to_string(triangles) + " triangles among " + std::to_string(touching) +
           " particles, more than the 3N - 8 a 2D packing can have";
  if (crowded > 0)
    return std::to_string(crowded) + " contacts are sides of three or more triangles, which in 2D takes a disk "
           "small enough to fit between three touching ones";
  return {};
}

}  // namespace

void settle_dimension(ft::ContactNetwork& network, const NetworkOptions& o, const std::string& name) {
  if (o.dim != 0 || network.dim() != 0) return;
  if (const auto why = why_not_planar(network); !why.empty())
    throw forcenet::InputError(name + ": no dimension given (no '# dim' header, no positions, no --dim) and the "
                               "network cannot be 2D (" + why + "); give --dim 3, or --dim 2 to insist");
  static std::once_flag noted;
  std::call_once(noted, [&] {
    std::fprintf(stderr, "pd-tool: note: %s has no '# dim' header or positions: analysed as 2D (--dim 3 for 3D)\n",
                 name.c_str());
  });
  network.set_dim(2);
}

ft::FiltrationOptions filtration_options(const NetworkOptions& o) {
  forcenet::frontend::FiltrationChoice c;
  c.normalize = o.normalize;
  c.rattlers = o.rattlers;
  c.three_cycles = o.three_cycles;
  c.dim = o.dim;
  if (o.max_hom >= 0) c.max_hom = o.max_hom;
  c.max_simplex_dim = o.max_simplex_dim;
  c.memory_budget = o.memory_budget;
  return forcenet::frontend::filtration_options(c, forcenet::frontend::Naming::Cli);
}

forcenet::io::SourceOptions source_options(const NetworkOptions& o) {
  forcenet::frontend::SourceChoice c;
  if (!o.positions.empty()) c.positions = o.positions;
  c.no_positions = o.no_positions;
  if (!o.atoms.empty()) c.atoms = o.atoms;
  c.dim = o.dim;
  c.lammps_id1 = o.lammps_id1;
  c.lammps_id2 = o.lammps_id2;
  c.lammps_force = o.lammps_force;
  c.lammps_normal = o.lammps_normal;
  c.lammps_tangential = o.lammps_tangential;
  for (const auto& w : o.lammps_walls) c.lammps_walls.push_back(forcenet::frontend::split_assignment(w, "--lammps-wall"));
  for (const auto& w : o.fstat_walls) c.fstat_walls.push_back(forcenet::frontend::split_assignment(w, "--fstat-wall"));
  c.fstat_normal = o.fstat_normal;
  c.fstat_noncontact = o.fstat_noncontact;
  return forcenet::frontend::source_options(c, forcenet::frontend::Naming::Cli);
}

std::unique_ptr<ft::SnapshotSource> open_source(const NetworkOptions& o) {
  if (!o.columns.empty())
    throw forcenet::InputError(typed_option({"--columns"}) + ": reads one contact table (FILE), not a run or a LAMMPS or .fstat file");
  return forcenet::io::open_snapshot_source(o.file, source_options(o));
}

void note_fstat_counts(const forcenet::io::FstatCounts& c, const ft::Snapshot& s, const NetworkOptions& o) {
  const auto& net = s.network;
  note_fstat_counts(c, net.contact_count() + net.wall_contact_count() + c.left_out_negative, s.label, o);
}

void note_fstat_counts(const forcenet::io::FstatCounts& c, std::size_t contacts, const std::string& label,
                       const NetworkOptions& o) {
  // What the reader did with MercuryDPM's signed normal forces and its
  // non-contact lines, so that no choice of the defaults goes unseen.
  if (c.negative_normal) {
    std::string how;
    if (o.fstat_normal == "signed") how = "left out (--fstat-normal signed)";
    else if (o.fstat_normal == "clip") how = "kept with force 0 (--fstat-normal clip)";
    else how = "their force is sqrt(fn^2 + ft^2) (--fstat-normal total)";
    std::cerr << "pd-tool: " << label << ": " << c.negative_normal << " of " << contacts
              << " contacts have fn < 0 (a pulling normal force): " << how << '\n';
  }
  if (c.noncontact)
    std::cerr << "pd-tool: " << label << ": " << c.noncontact << " interactions with a negative overlap (no contact) "
              << (o.fstat_noncontact == "keep" ? "kept (--fstat-noncontact keep)" : "left out (--fstat-noncontact drop)")
              << '\n';
}

ft::ContactNetwork load_network(const NetworkOptions& o, std::optional<forcenet::io::FstatCounts>* fstat_out) {
  if (fstat_out) fstat_out->reset();
  // Contact files (and anything that is not a LAMMPS dump or .fstat) keep the
  // contact reader's own messages, e.g. for a missing file or a directory.
  std::error_code ec;
  const bool external = (forcenet::io::is_standard_input(o.file) || std::filesystem::is_regular_file(o.file, ec)) &&
                        forcenet::io::detect_source_kind(o.file) != forcenet::io::SourceKind::ContactFile;
  if (!o.columns.empty() && !external) {
    std::optional<std::filesystem::path> positions;
    if (!o.positions.empty()) positions = o.positions;
    else if (!o.no_positions) positions = forcenet::io::companion_positions(o.file);
    auto network = forcenet::io::read_contact_table(
        o.file, forcenet::io::parse_contact_columns(o.columns, typed_option({"--columns"})), positions);
    settle_dimension(network, o, forcenet::io::input_name(o.file));
    return network;
  }
  if (!external) {
    std::optional<std::filesystem::path> positions;
    if (!o.positions.empty()) positions = o.positions;
    else if (!o.no_positions) positions = forcenet::io::companion_positions(o.file);
    auto network = forcenet::io::read_contact_file(o.file, positions);
    settle_dimension(network, o, forcenet::io::input_name(o.file));
    return network;
  }
  auto source = open_source(o);
  auto first = source->next();
  if (!first) throw forcenet::ParseError(o.file, 0, "holds no snapshot");
  const auto* fstat = dynamic_cast<const forcenet::io::FstatSource*>(source.get());
  const auto fstat_counts = fstat ? fstat->counts() : forcenet::io::FstatCounts{};
  if (auto second = source->next())
    throw forcenet::ParseError(o.file, 0, "holds more than one snapshot (" + first->label + ", " + second->label +
                                              ", ...); pd-tool series walks them all");
  if (fstat) {
    note_fstat_counts(fstat_counts, *first, o);
    if (fstat_out) *fstat_out = fstat_counts;
  }
  return std::move(first->network);
}

ft::PersistenceResult run_persistence(const NetworkOptions& o, StageTotals* totals,
                                      std::optional<forcenet::io::FstatCounts>* fstat) {
  StageTimer timer(o.timing, totals);
  const auto backend = ft::make_backend(o.backend);  // unknown names fail before any reading
  const auto network = load_network(o, fstat);
  timer.lap("read");
  const auto graph = ft::build_filtration(network, filtration_options(o));
  timer.lap("filtration");
  auto result = ft::compute_persistence(graph, *backend);
  result.wall_contacts = network.wall_contact_count();
  timer.lap("persistence");
  return result;
}

std::vector<double> parse_thresholds(const std::string& spec) {
  return forcenet::frontend::parse_thresholds(spec, typed_option({"-t", "--thresholds"}));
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
  if (totals_) totals_->add(stage_++, ms);
  else std::fprintf(stderr, "pd-tool: %-12s %9.3f ms\n", stage, ms);
  start_ = now;
}

void StageTotals::add(int stage, double ms) {
  if (stage >= 0 && stage < kStages)
    microseconds_[static_cast<std::size_t>(stage)] += static_cast<long long>(ms * 1000.0);
}

void StageTotals::print(const char* command) const {
  static const char* names[kStages] = {"read", "filtration", "persistence"};
  for (int k = 0; k < kStages; ++k)
    std::fprintf(stderr, "pd-tool %s: %-12s %9.3f ms (summed over %zu inputs and every thread)\n", command, names[k],
                 static_cast<double>(microseconds_[static_cast<std::size_t>(k)].load()) / 1000.0, inputs_.load());
}

Progress::Progress(bool enabled) : enabled_(enabled && ::isatty(STDERR_FILENO)) {}

void Progress::update(const std::string& text, bool force) {
  if (!enabled_) return;
  std::lock_guard lock(mutex_);
  last_text_ = text;
  const auto now = std::chrono::steady_clock::now();
  if (!force && shown_ && now - last_ < std::chrono::milliseconds(100)) return;
  last_ = now;
  // \r back to the start, \033[K clears what a longer previous line left.
  std::fprintf(stderr, "\r%s\033[K", text.c_str());
  std::fflush(stderr);
  shown_ = true;
  shown_text_ = text;
}

void Progress::finish() {
  if (!enabled_) return;
  std::lock_guard lock(mutex_);
  if (!shown_) return;
  // The last state may have come within 100 ms of the one shown: show it.
  if (shown_text_ != last_text_) std::fprintf(stderr, "\r%s\033[K", last_text_.c_str());
  std::fprintf(stderr, "\n");
  std::fflush(stderr);
  shown_ = false;
}

namespace {
volatile std::sig_atomic_t g_signal = 0;
extern "C" void note_signal(int signal) { g_signal = signal; }
}  // namespace

InterruptScope::InterruptScope() {
  struct sigaction action {};
  action.sa_handler = note_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;  // reads and writes in flight carry on
  sigaction(SIGINT, &action, &old_int_);
  sigaction(SIGTERM, &action, &old_term_);
}

InterruptScope::~InterruptScope() {
  sigaction(SIGINT, &old_int_, nullptr);
  sigaction(SIGTERM, &old_term_, nullptr);
}

std::string signal_name(int signal) {
  if (signal == SIGINT) return "SIGINT";
  if (signal == SIGTERM) return "SIGTERM";
  return "signal " + std::to_string(signal);
}

bool InterruptScope::requested() noexcept { return g_signal != 0; }
int InterruptScope::signal() noexcept { return g_signal; }

}  // namespace pdtool
