// What every pd-tool subcommand shares: the network and filtration options,
// loading a network, and writing an output file (atomically) or stdout.
#pragma once

#include <signal.h>

#include <CLI/CLI.hpp>

#include <array>
#include <atomic>
#include <chrono>
#include <csignal>
#include <functional>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <memory>
#include <vector>
#include <ostream>
#include <string>

#include "forcenet/frontend/options.hpp"
#include "forcenet/frontend/thresholds.hpp"
#include "forcenet/io/snapshot_sources.hpp"
#include "forcenet/topology/contact_network.hpp"
#include "forcenet/topology/diagram.hpp"
#include "forcenet/topology/filtration.hpp"

namespace pdtool {

class StageTotals;

struct NetworkOptions {
  std::string file;
  std::string positions;       // empty: the companion FILE.positions if it exists
  bool no_positions = false;
  // Defaults: forcenet::frontend::defaults, as for the Python package.
  std::string normalize = forcenet::frontend::defaults::normalize;
  std::string rattlers = forcenet::frontend::defaults::rattlers;
  std::string three_cycles = forcenet::frontend::defaults::three_cycles;
  int dim = 0;
  int max_hom = -1;
  int max_simplex_dim = 0;  // 0: the full flag complex
  std::string backend;
  // Bytes persistence may need (docs/reliability.md): refused beyond it with the estimate.
  std::string memory_budget = forcenet::frontend::defaults::memory_budget;
  bool timing = false;
  // External formats (LAMMPS dumps, MercuryDPM .fstat; docs/lammps.md).
  std::string atoms;                         // LAMMPS atom dump; empty: FILE.atoms if it exists
  std::string lammps_id1, lammps_id2, lammps_force, lammps_normal;
  std::vector<std::string> lammps_tangential;
  std::vector<std::string> lammps_walls;     // WALL=FIX, e.g. y-=f_wylo
  std::vector<std::string> fstat_walls;      // WALL=J, e.g. y-=-1
  std::string fstat_normal = forcenet::frontend::defaults::fstat_normal;          // total, signed, clip, refuse
  std::string fstat_noncontact = forcenet::frontend::defaults::fstat_noncontact;  // drop or keep the negative-overlap lines
  std::vector<std::string> columns;          // ROLE=NAME: FILE is a contact table with a header (--columns)
};

// The option groups, so that one option has one name, one help text and one
// meaning in every subcommand (the README's table is tested against them).
// FILE, --positions, --no-positions, --normalize, --rattlers, --dim and the
// external formats: what decides which contacts and which force unit.
void add_input_options(CLI::App& cmd, NetworkOptions& options);
void add_dim_option(CLI::App& cmd, NetworkOptions& options);
void add_external_options(CLI::App& cmd, NetworkOptions& options);
void add_three_cycles_option(CLI::App& cmd, NetworkOptions& options);
// --three-cycles, --max-hom, --max-simplex-dim, --backend, --memory-budget.
void add_persistence_options(CLI::App& cmd, NetworkOptions& options);
void add_backend_options(CLI::App& cmd, NetworkOptions& options);  // --backend, --memory-budget
void add_timing_option(CLI::App& cmd, NetworkOptions& options);
void add_output_option(CLI::App& cmd, std::string& output,
                       const std::string& what = "Output file (default: standard output)");
// All of the above but the output: the options of a persistence subcommand.
void add_network_options(CLI::App& cmd, NetworkOptions& options);

forcenet::topology::FiltrationOptions filtration_options(const NetworkOptions& options);

// The command line, kept so that messages name an option as the user typed it
// (-t or --thresholds). main() calls remember_arguments first.
void remember_arguments(int argc, char** argv);
// Of an option's names (e.g. {"-t", "--thresholds"}), the one on the command
// line (`-tX` and `--name=X` count), else the last one.
std::string typed_option(std::initializer_list<const char*> names);

// --dim: the spatial dimension, 2 or 3, with a hint towards --hom-dim for 0 and 1.
CLI::Validator spatial_dimension();
// -j/--jobs N: 0 (one thread per core) to 1024 (1 = serial).
void add_jobs_option(CLI::App& cmd, int& jobs, const std::string& what);
// The threads to use for -j N.
int thread_count(int jobs);
// --p P: the order of the Wasserstein distance; given is set when the command
// line has it (with the bottleneck metric it is then an error, not ignored).
void add_wasserstein_p_option(CLI::App& cmd, double& p, bool& given);
// The error for --p with the bottleneck metric (what: "distance" or "matching").
[[noreturn]] void reject_bottleneck_p(const std::string& what);

// A network whose dimension neither a header nor positions gave (and no
// --dim): refused if it cannot be a 2D contact network (more contacts or
// triangles than a planar graph of its particles can hold), else analysed as
// 2D with one note on stderr (once per run). Sets the network's dimension.
void settle_dimension(forcenet::topology::ContactNetwork& network, const NetworkOptions& options, const std::string& name);
// Reads FILE as any snapshot source (contact file, LAMMPS dump, .fstat,
// directory) and requires exactly one snapshot in it. For an .fstat input,
// `fstat` (when given) receives what the reader counted (fn < 0, non-contact
// lines); it is left empty for every other input.
forcenet::topology::ContactNetwork load_network(const NetworkOptions& options,
                                                std::optional<forcenet::io::FstatCounts>* fstat = nullptr);
forcenet::io::SourceOptions source_options(const NetworkOptions& options);
// One line on stderr each for an .fstat snapshot's contacts with fn < 0 and
// its negative-overlap lines, saying what --fstat-normal / --fstat-noncontact
// made of them (nothing when there are none).
void note_fstat_counts(const forcenet::io::FstatCounts& counts, const forcenet::topology::Snapshot& snapshot,
                       const NetworkOptions& options);
// The same for `label` (e.g. a whole run: counts summed over its snapshots),
// `contacts` being the contacts the reader found there, left out ones included.
void note_fstat_counts(const forcenet::io::FstatCounts& counts, std::size_t contacts, const std::string& label,
                       const NetworkOptions& options);
std::unique_ptr<forcenet::topology::SnapshotSource> open_source(const NetworkOptions& options);
// Loads, filters and computes persistence, printing stage times with --timing.
// `fstat` as for load_network.
forcenet::topology::PersistenceResult run_persistence(const NetworkOptions& options, StageTotals* totals = nullptr,
                                                      std::optional<forcenet::io::FstatCounts>* fstat = nullptr);

// -t/--thresholds: forcenet::frontend::parse_thresholds, messages naming the option as typed.
std::vector<double> parse_thresholds(const std::string& spec);

// The shortest text that reads back as the same double ("nan" for NaN).
using forcenet::frontend::format_number;

// Writes to `path` through a temporary file and rename, or to stdout when path is empty or "-".
void write_output(const std::string& path, const std::function<void(std::ostream&)>& write);

// --timing over many inputs (batch, series): stage times summed over every
// input, printed once at the end.
class StageTotals {
public:
  void add(int stage, double ms);
  void count_input() { ++inputs_; }
  void print(const char* command) const;

private:
  static constexpr int kStages = 3;  // read, filtration, persistence
  std::array<std::atomic<long long>, kStages> microseconds_{};
  std::atomic<std::size_t> inputs_{0};
};

class StageTimer {
public:
  explicit StageTimer(bool enabled, StageTotals* totals = nullptr)
      : enabled_(enabled), totals_(totals), start_(std::chrono::steady_clock::now()) {}
  void lap(const char* stage);

private:
  bool enabled_;
  StageTotals* totals_;
  int stage_ = 0;
  std::chrono::steady_clock::time_point start_;
};

// Progress of batch and series on stderr: one line rewritten in place when
// stderr is a terminal, nothing otherwise (logs stay clean). At most ten
// updates a second; finish() ends the line.
class Progress {
public:
  explicit Progress(bool enabled);
  void update(const std::string& text, bool force = false);
  void finish();

private:
  bool enabled_;
  bool shown_ = false;
  std::mutex mutex_;
  std::chrono::steady_clock::time_point last_{};
  std::string last_text_, shown_text_;
};

// SIGINT and SIGTERM during batch or series: while an InterruptScope lives
// they only set a flag; the work in flight finishes (an output being written
// is completed or discarded, never left as a temporary), no new work starts,
// and check() throws Interrupted. main() prints one line and exits 128 + signal.
class InterruptScope {
public:
  InterruptScope();
  ~InterruptScope();
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;
  static bool requested() noexcept;
  static int signal() noexcept;

private:
  struct sigaction old_int_{}, old_term_{};
};

// "SIGTERM", "SIGINT", or "signal N".
std::string signal_name(int signal);

class Interrupted : public std::runtime_error {
public:
  Interrupted(int signal, const std::string& what) : std::runtime_error(what), signal_(signal) {}
  int signal() const noexcept { return signal_; }

private:
  int signal_;
};

// Subcommand registration, one per cmd_*.cpp.
void add_diagrams_command(CLI::App& app);
void add_betti_command(CLI::App& app);
void add_summary_command(CLI::App& app);
void add_stats_commands(CLI::App& app);  // stats and pdf
void add_batch_command(CLI::App& app);
void add_series_command(CLI::App& app);
void add_vtk_command(CLI::App& app);
void add_distance_command(CLI::App& app);
void add_locate_command(CLI::App& app);

}  // namespace pdtool
