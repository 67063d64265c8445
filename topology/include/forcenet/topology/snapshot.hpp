// Snapshot and SnapshotSource: the plug of the pluggable front-ends. A
// snapshot is one network of a run with what is known about when and where it
// was taken; every front-end (the built-in DEM protocol, a LAMMPS dump with
// many timesteps, a directory of contact files) is a source that yields them
// in order. Whatever walks a run consumes a source and never asks where the
// snapshots came from.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "forcenet/topology/contact_network.hpp"

namespace forcenet::topology {

struct Box {
  std::array<Coord, 3> lo{0, 0, 0};
  std::array<Coord, 3> hi{0, 0, 0};
};

struct Snapshot {
  ContactNetwork network;
  std::string label;                        // where it came from: a file name, "stage 7", "step 120000"
  std::optional<std::int64_t> step;         // integration step or dump timestep
  std::optional<double> time;               // simulation time, in the source's units
  std::optional<double> packing_fraction;   // rho
  std::optional<Box> box;                   // wall positions / simulation box
  std::optional<int> realization;
  std::optional<std::uint64_t> seed;
};

class SnapshotSource {
public:
  virtual ~SnapshotSource() = default;
  // The next snapshot, or nullopt when the run is exhausted. Throws
  // forcenet::ParseError / InputError on bad input.
  virtual std::optional<Snapshot> next() = 0;
};

// A source over snapshots already in memory (tests, small runs).
class VectorSnapshotSource final : public SnapshotSource {
public:
  explicit VectorSnapshotSource(std::vector<Snapshot> snapshots) : snapshots_(std::move(snapshots)) {}
  std::optional<Snapshot> next() override {
    if (next_ >= snapshots_.size()) return std::nullopt;
    return std::move(snapshots_[next_++]);
  }

private:
  std::vector<Snapshot> snapshots_;
  std::size_t next_ = 0;
};

}  // namespace forcenet::topology
