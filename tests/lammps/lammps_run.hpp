// Running Debian's `lmp` on the test scripts of tests/lammps, and a tiny
// independent parser of LAMMPS text dumps for the reference numbers (the
// reader under test is not used to read what it is checked against).
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "run_command.hpp"

namespace forcenet::testing {

// Runs a script in a fresh directory; returns the directory. Fails the test
// (not skips it) when lmp is missing or fails.
// launcher (e.g. "mpirun -np 2") goes before lmp.
inline std::filesystem::path run_lammps(const std::string& script, const std::string& name,
                                        const std::string& launcher = "") {
  const auto dir = scratch_dir(name);
  const std::string lmp = FORCENET_LMP;
  const auto r = run_command(launcher + (launcher.empty() ? "" : " ") + shell_quote(lmp) + " -in " + shell_quote(std::string(FORCENET_LAMMPS_DIR) + "/" + script) +
                             " -var outdir " + shell_quote(dir.string()) + " -log none -screen none");
  if (r.exit_code == 127)  // the shell could not find the program
    ADD_FAILURE() << "LAMMPS is missing: '" << launcher << (launcher.empty() ? "" : " ") << lmp
                  << "' cannot be run. These tests need a real LAMMPS with the "
                  << "GRANULAR package: run scripts/install-deps.sh (Debian package lammps).\n" << r.err;
  else if (r.exit_code != 0)
    ADD_FAILURE() << "lmp failed (exit " << r.exit_code << ") on " << script << ":\n" << r.out << r.err;
  return dir;
}

// One block of a dump: its timestep, box and rows as named columns.
struct RawBlock {
  long long step = 0;
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  int col(const std::string& name) const {
    for (std::size_t k = 0; k < columns.size(); ++k)
      if (columns[k] == name) return static_cast<int>(k);
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
};

inline std::vector<RawBlock> read_raw_dump(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::vector<RawBlock> blocks;
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("ITEM: TIMESTEP", 0) != 0) continue;
    RawBlock b;
    std::size_t n = 0;
    std::getline(in, line);
    b.step = std::stoll(line);
    while (std::getline(in, line)) {
      if (line.rfind("ITEM: NUMBER OF", 0) == 0) {
        std::getline(in, line);
        n = std::stoul(line);
      } else if (line.rfind("ITEM: BOX BOUNDS", 0) == 0) {
        for (int a = 0; a < 3; ++a) {
          std::getline(in, line);
          std::istringstream s(line);
          s >> b.lo[a] >> b.hi[a];
        }
      } else if (line.rfind("ITEM: ENTRIES", 0) == 0 || line.rfind("ITEM: ATOMS", 0) == 0) {
        std::istringstream s(line.substr(line.find(':') + 1));
        std::string word;
        s >> word;  // ENTRIES / ATOMS
        while (s >> word) b.columns.push_back(word);
        break;
      }
    }
    for (std::size_t k = 0; k < n && std::getline(in, line); ++k) {
      std::istringstream s(line);
      std::vector<double> row;
      double v;
      while (s >> v) row.push_back(v);
      b.rows.push_back(row);
    }
    blocks.push_back(std::move(b));
  }
  return blocks;
}

// lammps.values: "step pressure sum_normal sum_tangential" per snapshot.
struct LammpsValues {
  long long step;
  double pressure, sum_normal, sum_tangential;
};

inline std::vector<LammpsValues> read_values(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::vector<LammpsValues> v;
  LammpsValues x{};
  while (in >> x.step >> x.pressure >> x.sum_normal >> x.sum_tangential) v.push_back(x);
  return v;
}

}  // namespace forcenet::testing
