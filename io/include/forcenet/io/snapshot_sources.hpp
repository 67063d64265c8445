// Snapshot sources over files on disk, and the one factory that picks the
// right one for a path: a LAMMPS dump local file, a MercuryDPM .fstat file, a
// directory of contact files (or of per-timestep LAMMPS dumps), or a single
// contact file.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "forcenet/io/lammps.hpp"
#include "forcenet/io/mercury.hpp"
#include "forcenet/topology/snapshot.hpp"

namespace forcenet::io {

// "snap2" < "snap10": runs of digits compare as numbers, the rest byte by byte.
bool natural_less(std::string_view a, std::string_view b);

// The *.contacts (and *.contacts.gz) files of a directory (not recursive) in
// natural order, each with its companion .positions file when one exists.
// Metadata comments in a file's leading comment block (`# step N`, `# time T`,
// `# rho R`, or those pairs on a `# forcenet contacts:` line) fill the
// snapshot's step, time and packing fraction.
class ContactDirectorySource final : public topology::SnapshotSource {
public:
  explicit ContactDirectorySource(const std::filesystem::path& directory);
  std::optional<topology::Snapshot> next() override;
  std::size_t size() const noexcept { return files_.size(); }

private:
  std::vector<std::filesystem::path> files_;
  std::size_t next_ = 0;
};

// One contact file (and its positions) as a snapshot, metadata comments included.
topology::Snapshot read_contact_snapshot(const std::filesystem::path& contacts,
                                         const std::optional<std::filesystem::path>& positions);

enum class SourceKind { ContactFile, LammpsDump, Fstat, ContactDirectory, LammpsDirectory };

struct SourceOptions {
  LammpsOptions lammps;
  // The atom dump of a single LAMMPS dump local file (default: FILE.atoms if it exists).
  std::optional<std::filesystem::path> atoms;
  FstatOptions fstat;
  // The positions file of a single contact file (default: FILE.positions if it exists).
  std::optional<std::filesystem::path> positions;
  bool no_positions = false;
};

// Throws ParseError for a path that does not exist or a directory with nothing to read.
SourceKind detect_source_kind(const std::filesystem::path& path);

// LAMMPS dump local file (first line `ITEM: TIMESTEP`, then ITEM: ENTRIES) ->
// LammpsDumpSource with its atom dump; extension .fstat -> FstatSource;
// directory -> its *.contacts files, else its LAMMPS dump local files (one
// timestep each, with their .atoms companions), in natural order; anything
// else -> a single contact file.
std::unique_ptr<topology::SnapshotSource> open_snapshot_source(const std::filesystem::path& path,
                                                               const SourceOptions& options = {});

}  // namespace forcenet::io
