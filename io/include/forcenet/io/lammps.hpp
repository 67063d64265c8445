// Readers of LAMMPS dump files (docs/lammps.md, docs/formats.md "LAMMPS dumps"):
// `dump local` files of per-contact forces (compute property/local patom1
// patom2 + compute pair/local force p1 p2 p3 p4) and `dump custom` atom files
// of ids, positions, radii and wall-contact forces. A dump may hold any number
// of timesteps, or a run may be one file per timestep; the source reads one
// timestep at a time and never holds more than one in memory.
#pragma once

#include <cstdint>
#include <filesystem>
#include <istream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "forcenet/topology/snapshot.hpp"

namespace forcenet::io {

// Which columns of `ITEM: ENTRIES` hold what. An empty name means "the
// default mapping": the first compute in the header with columns [1] and [2]
// gives the two atom ids; the next compute gives the normal force ([1]), the
// tangential force vector ([2] [3] [4]) and its magnitude ([5]), as written by
// `compute pair/local force p1 p2 p3 p4`. Plain names `patom1`/`patom2`,
// `id1`/`id2` are taken as ids when present.
struct LammpsLocalColumns {
  std::string id1, id2;
  // A column that already is the force magnitude the filtration should use.
  // When set, normal/tangential are only recorded, not combined.
  std::string force;
  // The normal force (signed; positive = repulsive).
  std::string normal;
  // One name: the tangential magnitude; two or three names: its components.
  std::vector<std::string> tangential;
};

// A wall in a `dump custom` file: the per-atom array of a `fix wall/gran/region
// ... contacts` (or `fix wall/gran ... contacts`), whose columns f_ID[1] (contact
// flag) and f_ID[2] f_ID[3] f_ID[4] (force of the wall on the atom) are read.
// Several fixes may name the same wall (one fix per atom type): their forces add.
struct LammpsWallFix {
  topology::Wall wall;
  std::string fix;  // "f_ID" or "ID"
};

struct LammpsAtomColumns {
  std::string id = "id";
  std::string x = "x", y = "y", z = "z";  // also accepted: xu yu zu, xs ys zs (scaled by the box)
  std::string radius = "radius";          // or "diameter" (halved) when radius is absent
  std::vector<LammpsWallFix> walls;
};

struct LammpsOptions {
  LammpsLocalColumns local;
  LammpsAtomColumns atoms;
  // 2 or 3; 0: 2 if the atom dump has no z column or every z is the same, else 3
  // (without an atom dump the network's dimension stays unknown).
  int dim = 0;
};

// One run: the `dump local` files in order, each with an optional `dump custom`
// atom file whose timesteps include every timestep of the local file.
struct LammpsInput {
  std::filesystem::path local;
  std::optional<std::filesystem::path> atoms;
};

class LammpsDumpSource final : public topology::SnapshotSource {
public:
  explicit LammpsDumpSource(std::vector<LammpsInput> inputs, LammpsOptions options = {});
  ~LammpsDumpSource() override;
  LammpsDumpSource(const LammpsDumpSource&) = delete;
  LammpsDumpSource& operator=(const LammpsDumpSource&) = delete;

  // The next timestep: step = the dump's TIMESTEP, time = ITEM: TIME if present,
  // box = ITEM: BOX BOUNDS, label "FILE step N". Throws ParseError on bad input.
  std::optional<topology::Snapshot> next() override;

private:
  struct State;
  std::unique_ptr<State> state_;
};

// The companion atom dump of a local dump: same path with extension ".atoms"
// (a trailing .gz of either ignored), if such a file exists.
std::optional<std::filesystem::path> companion_atoms(const std::filesystem::path& local);

// Convenience: every timestep of one local dump (and its atom dump).
std::vector<topology::Snapshot> read_lammps_dump(const std::filesystem::path& local,
                                                 const std::optional<std::filesystem::path>& atoms = {},
                                                 const LammpsOptions& options = {});

// What a file's first lines say it is: a `dump local`, a `dump custom` atom
// dump, or not a LAMMPS dump at all.
enum class LammpsDumpKind { NotADump, Local, Atoms };
LammpsDumpKind sniff_lammps_dump(const std::filesystem::path& path);
LammpsDumpKind sniff_lammps_dump(std::istream& in);

}  // namespace forcenet::io
