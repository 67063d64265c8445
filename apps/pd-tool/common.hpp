// What every pd-tool subcommand shares: the network and filtration options,
// loading a network, and writing an output file (atomically) or stdout.
#pragma once

#include <CLI/CLI.hpp>

#include <chrono>
#include <functional>
#include <memory>
#include <vector>
#include <ostream>
#include <string>

#include "forcenet/io/snapshot_sources.hpp"
#include "forcenet/topology/contact_network.hpp"
#include "forcenet/topology/diagram.hpp"
#include "forcenet/topology/filtration.hpp"

namespace pdtool {

struct NetworkOptions {
  std::string file;
  std::string positions;       // empty: the companion FILE.positions if it exists
  bool no_positions = false;
  std::string normalize = "mean";
  std::string rattlers = "remove";
  std::string three_cycles = "fill";
  int dim = 0;
  int max_hom = -1;
  int max_simplex_dim = 0;  // 0: the full flag complex
  std::string backend;
  // Bytes persistence may need (docs/reliability.md): refused beyond it with the estimate.
  std::string memory_budget = "8G";
  bool timing = false;
  // External formats (LAMMPS dumps, MercuryDPM .fstat; docs/lammps.md).
  std::string atoms;                         // LAMMPS atom dump; empty: FILE.atoms if it exists
  std::string lammps_id1, lammps_id2, lammps_force, lammps_normal;
  std::vector<std::string> lammps_tangential;
  std::vector<std::string> lammps_walls;     // WALL=FIX, e.g. y-=f_wylo
  std::vector<std::string> fstat_walls;      // WALL=J, e.g. y-=-1
};

// Adds FILE, --positions, --no-positions, --normalize and --rattlers: what
// decides which contacts and which force unit a subcommand works with.
void add_input_options(CLI::App& cmd, NetworkOptions& options);

// Adds FILE and every network/filtration option to a subcommand.
void add_network_options(CLI::App& cmd, NetworkOptions& options);

forcenet::topology::FiltrationOptions filtration_options(const NetworkOptions& options);
// Reads FILE as any snapshot source (contact file, LAMMPS dump, .fstat,
// directory) and requires exactly one snapshot in it.
forcenet::topology::ContactNetwork load_network(const NetworkOptions& options);
forcenet::io::SourceOptions source_options(const NetworkOptions& options);
std::unique_ptr<forcenet::topology::SnapshotSource> open_source(const NetworkOptions& options);
// Loads, filters and computes persistence, printing stage times with --timing.
forcenet::topology::PersistenceResult run_persistence(const NetworkOptions& options);

// --thresholds: "START:STOP:STEP" (an inclusive grid, forcenet::topology::threshold_grid)
// or a list "T1,T2,...". Throws InputError for anything else or a negative threshold.
std::vector<double> parse_thresholds(const std::string& spec);

// The shortest text that reads back as the same double ("nan" for NaN).
std::string format_number(double value);

// Writes to `path` through a temporary file and rename, or to stdout when path is empty or "-".
void write_output(const std::string& path, const std::function<void(std::ostream&)>& write);

class StageTimer {
public:
  explicit StageTimer(bool enabled) : enabled_(enabled), start_(std::chrono::steady_clock::now()) {}
  void lap(const char* stage);

private:
  bool enabled_;
  std::chrono::steady_clock::time_point start_;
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
