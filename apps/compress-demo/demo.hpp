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

namespace compress_demo {

namespace dem = forcenet::dem;

struct Config {
  std::string preset = "2d-hertz";
  std::string size = "small";
  std::uint64_t seed = 1;
  std::string out_dir = "compress-out";
  bool resume = false;
  std::string integrator;  // empty: the preset's
  double dt = 0;           // 0: the preset's
  double restitution = 0.5;
  double mu = 0.5;
  std::uint64_t relax_window = 0;  // 0: the preset's
  double rho_max = 0;              // 0: the preset's
  double mean_force_cap = 0;       // 0: none
  double damping_limit = -1;       // < 0: the library default
  bool topology = true;
  std::size_t stop_after = 0;  // 0: run to the end; else stop after this many stages (as if killed)
};

// What the options resolve to for one seed.
struct Setup {
  dem::Preset preset;
  dem::Units units;
  dem::SimulationOptions sim;
};

// Throws InputError for impossible values (before anything is written).
Setup make_setup(const Config& cfg, std::uint64_t seed);

// Everything that determines the trajectory, one "key = value" per line:
// a resumed run must match it exactly (run.txt).
std::string fingerprint(const dem::Preset& p, const dem::SimulationOptions& so);

std::string read_text(const std::filesystem::path& path);
std::string stage_name(std::size_t stage);  // "stage-007"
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
  std::string thresholds = "0:3:0.1";
  std::optional<double> mean_force_max;  // newtons
  bool out_dir_given = false;
};

// The whole ensemble command (runs, then --analyze); returns the exit code.
int run_ensemble(const Config& cfg, const EnsembleConfig& ens, int argc, char** argv);

}  // namespace compress_demo
