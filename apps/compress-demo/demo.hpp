// compress-demo's pieces shared by the single run (main.cpp) and the
// ensemble driver (ensemble_run.cpp): the options, the set-up they resolve
// to, and the fingerprint of a run (run.txt).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "forcenet/dem/protocol.hpp"
#include "forcenet/dem/run_setup.hpp"
#include "forcenet/frontend/options.hpp"
#include "forcenet/frontend/stage_writer.hpp"

namespace CLI {
class App;
}
struct rusage;

namespace compress_demo {

namespace dem = forcenet::dem;

// The trajectory-deciding options live in the dem library (run_setup.hpp),
// shared with the Python package; these are the ones only the program has.
struct Config : dem::RunOptions {
  std::uint64_t seed = 1;
  std::string out_dir = "compress-out";
  bool resume = false;
  bool topology = true;
  bool vtk = false;  // also OUT/stage-NNN.vtp and OUT/stages.pvd (ParaView)
  std::size_t stop_after = 0;  // 0: run to the end; else stop after this many stages (as if killed)
  double refine_step = -1;     // --refine-step: < 0 the preset's (0.0025), 0 off (ensemble_run.cpp)
  bool refine_only = false;    // --refine-only: with --resume, refine a run the DEM stopped (main.cpp)
};

using Setup = dem::RunSetup;

// Throws InputError for impossible values (before anything is written).
inline Setup make_setup(const Config& cfg, std::uint64_t seed) {
  Setup s = dem::make_run_setup(cfg, seed);
  if (cfg.refine_step >= 0) s.preset.protocol.refine_step = cfg.refine_step;
  return s;
}

// Registers --refine-step (the refinement of rho_J, docs/data/README.md) on the
// command line (defined in ensemble_run.cpp).
void add_refine_option(CLI::App& app, Config& cfg);

// Everything that determines the trajectory (run.txt): dem::run_fingerprint.
inline std::string fingerprint(const dem::Preset& p, const dem::SimulationOptions& so) {
  return dem::run_fingerprint(p, so);
}

// run.txt is the fingerprint plus the build that made the run:
//   build = COMMIT                  (the binary that started it)
//   resumed_build = COMMIT at stage N (each later binary that continued it)
// COMMIT is `git describe --always --dirty` of the source tree at build time
// ("unknown" outside git). Those lines are a record, not part of the
// fingerprint: a run is resumed by its parameters, and the report lists the
// builds behind its data.
const char* build_id() noexcept;
std::string run_record(const std::string& fingerprint);
std::string without_build_lines(const std::string& run_txt);
// The build lines' commits in order (the start, then every resume); empty
// for runs made before run.txt named them.
std::vector<std::string> recorded_builds(const std::string& run_txt);

std::string read_text(const std::filesystem::path& path);

// The last `state = ` line of DIR/progress.txt ("running", "finished ...",
// "failed: ..."), or "" without one.
std::string last_state(const std::filesystem::path& dir);

// User + system CPU seconds of a getrusage/wait4 record.
double cpu_seconds(const rusage& ru);

// DIR/cpu.txt, the CPU record of a run: one line per process that ran it,
// "CPU WALL HOW" (user + system seconds, wall seconds, how it ended; '-' for
// what was not measured). Appends `before` (whole lines, for processes that
// ran unmeasured) and then this process's line, with the header first when
// the file is new.
void append_cpu_line(const std::filesystem::path& dir, const std::string& before, double cpu, double wall,
                     const char* how);

// Takes DIR/.lock (flock, exclusive, not waiting) for the rest of the
// process, so that two compress-demo processes never write one run or
// ensemble directory at the same time (a command started twice, a batch job
// beside an interactive one). The lock goes with the process, however it
// ends. Throws InputError "DIR: in use by another compress-demo (...)" when
// another process holds it, or naming the file when it cannot be made.
void hold_directory_lock(const std::filesystem::path& dir, const char* what);

using forcenet::frontend::stage_name;  // "stage-007"
std::string format_seconds(double s);
// A double that reads back exactly (%.17g): arguments and parameter files.
std::string exact(double v);

// The options of `cfg` that a single run needs, as command-line arguments
// (everything except --seed, --out-dir, --resume).
std::vector<std::string> single_run_arguments(const Config& cfg);

// The ensemble options.
struct EnsembleConfig {
  bool active = false;  // --realizations > 1 or --analyze
  std::size_t realizations = 1;
  std::size_t jobs = 1;
  bool analyze = false;
  bool figures = true;
  std::string thresholds = forcenet::frontend::defaults::ensemble_thresholds;
  std::optional<double> mean_force_max;  // newtons
  bool keep_stopped = false;              // --keep-stopped: realizations the DEM stopped are analysed as they are
  bool out_dir_given = false;
};

// The whole ensemble command (runs, then --analyze); returns the exit code.
int run_ensemble(const Config& cfg, const EnsembleConfig& ens, int argc, char** argv);

}  // namespace compress_demo
