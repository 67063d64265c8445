// The named options of the front-ends (pd-tool's flags, the Python package's
// keyword arguments) and what they mean: their defaults, and their mapping to
// the library's FiltrationOptions and io::SourceOptions. A front-end fills a
// Choice from its flags or keywords and calls the mapping; it holds no
// default and no rule of its own.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "forcenet/io/snapshot_sources.hpp"
#include "forcenet/topology/filtration.hpp"
#include "forcenet/topology/network_stats.hpp"

namespace forcenet::frontend {

// How messages name an option: pd-tool's "--three-cycles" or Python's "three_cycles".
enum class Naming { Cli, Python };
// `key` is the Python spelling (three_cycles); Cli gives "--three-cycles".
std::string option_name(const std::string& key, Naming naming);

// `value` if it is one of `allowed`, else InputError "KEY: 'value' is not one of a, b".
const std::string& one_of(const std::string& key, const std::string& value, const std::vector<std::string>& allowed,
                          Naming naming);

// The values a named option takes (pd-tool's CLI checks and one_of use the same lists).
namespace choices {
inline const std::vector<std::string> normalize{"mean", "none"};
inline const std::vector<std::string> rattlers{"remove", "keep"};
inline const std::vector<std::string> three_cycles{"fill", "keep"};
inline const std::vector<std::string> walls{"threshold", "any"};
inline const std::vector<std::string> fstat_normal{"total", "signed", "clip", "refuse"};
inline const std::vector<std::string> fstat_noncontact{"drop", "keep"};
inline const std::vector<std::string> metric{"bottleneck", "wasserstein"};  // distances
inline const std::vector<std::string> essential{"match", "cap"};            // distances: essential classes
}  // namespace choices

// Every default of the front-ends, in one place.
namespace defaults {
inline constexpr const char* normalize = "mean";      // mean or none
inline constexpr const char* rattlers = "remove";     // remove or keep
inline constexpr const char* three_cycles = "fill";   // fill or keep
inline constexpr const char* memory_budget = "8G";    // persistence's memory limit
inline constexpr const char* fstat_normal = "total";  // total, signed, clip, refuse
inline constexpr const char* fstat_noncontact = "drop";
inline constexpr const char* walls = "threshold";     // stats: threshold or any
inline constexpr const char* thresholds = "0:3:0.05";  // pd-tool betti and stats, forcenet.stats
inline constexpr const char* ensemble_thresholds = "0:3:0.1";   // compress-demo --analyze
inline constexpr int pdf_bins = 50;
inline constexpr const char* metric = "bottleneck";  // pd-tool distance, forcenet.distance
inline constexpr int wasserstein_p = 2;               // W_p of the distances
inline constexpr const char* essential = "match";     // the distances' essential classes
}  // namespace defaults

// What decides the filtration: the options of pd-tool diagrams and of forcenet.persistence.
struct FiltrationChoice {
  std::string normalize = defaults::normalize;
  std::string rattlers = defaults::rattlers;
  std::string three_cycles = defaults::three_cycles;
  int dim = 0;              // 0: from the network
  std::optional<int> max_hom;          // 0..3; not given: dim - 1
  std::optional<int> max_simplex_dim;  // 0..4; not given or 0: the full flag complex
  std::string memory_budget = defaults::memory_budget;  // "none" or "0": no limit
};

// Checks every field (InputError naming the option) and maps it.
topology::FiltrationOptions filtration_options(const FiltrationChoice& choice, Naming naming);

// stats and pdf: the filtration's normalize, rattlers and dim, and the wall rule.
topology::StatsOptions stats_options(const FiltrationChoice& choice, const std::string& walls, Naming naming);

// What decides how a file is read: the options of pd-tool's FILE and of forcenet.read.
struct SourceChoice {
  std::optional<std::string> positions, atoms;  // not given: the companion file, if it exists
  bool no_positions = false;
  int dim = 0;
  std::string lammps_id1, lammps_id2, lammps_force, lammps_normal;
  std::vector<std::string> lammps_tangential;
  std::vector<std::pair<std::string, std::string>> lammps_walls;  // (WALL, FIX)
  std::vector<std::pair<std::string, std::string>> fstat_walls;   // (WALL, J)
  std::string fstat_normal = defaults::fstat_normal;
  std::string fstat_noncontact = defaults::fstat_noncontact;
};

io::SourceOptions source_options(const SourceChoice& choice, Naming naming);

// "WALL=VALUE" (--lammps-wall, --fstat-wall and their keywords) split at '='.
std::pair<std::string, std::string> split_assignment(const std::string& text, const std::string& option);

}  // namespace forcenet::frontend
