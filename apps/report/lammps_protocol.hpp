// The "A second DEM on the same protocol" section of the report: LAMMPS
// (gran/hertz/history) run through the paper's compression protocol by
// apps/report/lammps-protocol/ from forcenet's own start of the same seeds,
// its stages read by forcenet's LAMMPS reader, against the committed
// compress-demo realizations of those seeds.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "report.hpp"

namespace forcenet::report {

// One seed, both DEMs.
struct ProtocolPair {
  int seed = 0;
  double rho_j_forcenet = 0, rho_j_lammps = 0;   // steepest_rise of Z(rho), per realization
  double rho_jammed_forcenet = 0, z_jammed_forcenet = 0;  // first stage with rho >= rho_J: rho, Z (every particle)
  double rho_jammed_lammps = 0, z_jammed_lammps = 0;
  double z_nr_jammed_lammps = 0;                 // Z without rattlers there
  bool percolating_jammed_lammps = false;        // the LAMMPS network percolates there (F_th = 0)
  std::size_t stages = 0, same_compression = 0;  // stages of both; those whose compression steps are equal
  double ke_last_forcenet = 0, ke_last_lammps = 0;  // kinetic energy at the last stage
  double lammps_seconds = 0;                     // setup.txt lammps_seconds (NaN if absent)
};

struct ProtocolComparison {
  std::string size;                    // "small" or "paper"
  std::filesystem::path lammps_dir;    // DIR/SIZE
  std::filesystem::path forcenet_dir;  // the compress-demo ensemble paired with it
  std::vector<ProtocolPair> pairs;     // by seed
  std::map<std::string, std::string> setup;  // the first seed's setup.txt (the converted constants)
};

// Reads DIR/SIZE/seed-NN/stages.csv (as lammps-protocol measure writes them)
// and the same seeds' run-NN/stages.csv of `forcenet_dir` (base seed 1).
// Throws InputError naming the file on bad input or a seed without a partner.
ProtocolComparison compare_protocol(const std::filesystem::path& lammps_dir, const std::string& size,
                                    const std::filesystem::path& forcenet_dir);

// The section, from DIR = the directory `lammps-protocol` beside the 2d-hertz
// ensembles given in `options` (the main system and the size checks; each is
// paired with the LAMMPS runs of its size). Empty when there is no such
// directory.
std::string lammps_protocol_section(const Options& options);

}  // namespace forcenet::report
