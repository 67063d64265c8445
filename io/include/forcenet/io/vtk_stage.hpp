// One DEM stage as VTK XML PolyData (.vtp) and a ParaView collection (.pvd)
// of stages whose time is the packing fraction. The inputs are plain arrays,
// so io needs nothing from the DEM; vtk_stage_from_network() fills most of
// them from the network a Simulation's snapshot() returns. Layout and arrays:
// docs/visualization.md "DEM stages".
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <ostream>
#include <span>
#include <string>
#include <vector>

#include "forcenet/topology/contact_network.hpp"

namespace forcenet::io {

struct VtkStage {
  int dim = 2;  // 2 or 3: a 2D stage has z = 0 and its walls are segments
  double rho = 0;   // packing fraction; also the time of the stage in a .pvd
  std::uint64_t step = 0;
  double time = 0;  // simulated time

  // Per particle.
  std::vector<std::array<double, 3>> positions;
  std::vector<double> radius;
  std::vector<double> kinetic_energy;  // translational + rotational; empty: written as 0

  // Per particle-particle contact.
  std::vector<std::uint32_t> contact_i, contact_j;
  std::vector<double> normal_force, tangential_force;  // |F_n| and |F_t|
  std::vector<double> force;                           // |F_n n + F_t|, what force_over_mean divides

  // Particles touching a wall, once per wall contact (they count in Z).
  std::vector<std::uint32_t> wall_contact_particle;

  // The box; bit 2*axis of `walls` is the lower wall of that axis, bit
  // 2*axis+1 the upper one (as topology::Wall). Only enabled walls are drawn.
  std::array<double, 3> box_lo{0, 0, 0}, box_hi{1, 1, 1};
  unsigned walls = 0x3f;
};

// The particles, contacts and wall contacts of a network with geometry (a
// Simulation's snapshot()); kinetic energy, box, walls, rho, step and time
// are the caller's. Unknown normal or tangential parts are written as NaN.
// Throws InputError if the network has no positions.
VtkStage vtk_stage_from_network(const topology::ContactNetwork& network);

// Throws InputError for inconsistent arrays (sizes, an index out of range).
void write_vtk_stage(std::ostream& out, const VtkStage& stage);
// Through forcenet::io::write_file_atomically.
void write_vtk_stage_file(const std::filesystem::path& path, const VtkStage& stage);

struct PvdEntry {
  double time = 0;   // the stage's rho
  std::string file;  // relative to the .pvd's folder, e.g. "stage-000.vtp"
};
// A ParaView data collection listing the stages in the order given.
void write_pvd(std::ostream& out, std::span<const PvdEntry> entries);
void write_pvd_file(const std::filesystem::path& path, std::span<const PvdEntry> entries);

}  // namespace forcenet::io
