// VTK XML PolyData (.vtp) output of a force network for ParaView: particles
// as points (with id and radius), particle-particle contacts as lines (with
// force), and per contact the H0 birth of the cluster it belongs to at its own
// threshold, so force chains can be coloured by persistence. Layout and the
// meaning of every array: docs/formats.md "VTK PolyData".
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "forcenet/topology/cluster_births.hpp"
#include "forcenet/topology/filtration.hpp"
#include "forcenet/topology/snapshot.hpp"

namespace forcenet::io {

// The H0 cluster each contact belongs to, which the writer stores per contact
// (cluster_birth): computed by topology, named here for the writer's callers.
using topology::contact_cluster_births;

// Arrays a caller adds to the network's file (pd-tool vtk --features, --fth):
// per particle, per contact (network order), and triangles drawn as
// polygons after the contacts with their own arrays. A cell array of one kind
// is -1 on the cells of the other; with triangles, the cell array `kind` says
// which is which (0 contact, 2 triangle). Field arrays hold one row per entry.
struct VtkExtras {
  using IntArray = std::pair<std::string, std::vector<std::int64_t>>;
  std::vector<IntArray> point_arrays, contact_arrays, triangle_arrays;
  std::vector<std::array<ParticleIndex, 3>> triangles;
  std::vector<std::pair<std::string, std::vector<double>>> field_arrays;
};

// Writes the network as one XML PolyData piece (ASCII). Throws InputError if
// the network has no positions and radii, or an extra array has the wrong size.
void write_vtk_polydata(std::ostream& out, const topology::Snapshot& snapshot,
                        const topology::FiltrationOptions& options, const VtkExtras& extras = {});

// The same through a temporary file and rename.
void write_vtk_file(const std::filesystem::path& path, const topology::Snapshot& snapshot,
                    const topology::FiltrationOptions& options);

}  // namespace forcenet::io
