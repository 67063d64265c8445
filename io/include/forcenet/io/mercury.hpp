// Reader of MercuryDPM `.fstat` files (docs/formats.md "MercuryDPM .fstat"):
// per time step a few `#` header lines, then one line per contact
//   t i j cx cy cz delta delta_t Fn |Ft| nx ny nz tx ty tz
// with j < 0 a wall (wall index -j-1). A contact may be listed twice (once
// from each side); the two lines are merged. The source reads one time step
// at a time.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "forcenet/topology/snapshot.hpp"

namespace forcenet::io {

struct FstatOptions {
  // Wall names by the j value the file uses for them (negative: -1, -2, ...).
  // A wall not named here is named from its contacts when it is flat, normal to
  // an axis and on one side of every particle-particle contact point (see
  // docs/formats.md); otherwise reading fails and says which j to name.
  std::vector<std::pair<std::int64_t, topology::Wall>> walls;
  // 2 or 3; 0: 3 if any contact point or normal has a non-zero z, else 2.
  int dim = 0;
};

class FstatSource final : public topology::SnapshotSource {
public:
  explicit FstatSource(const std::filesystem::path& path, FstatOptions options = {});
  ~FstatSource() override;
  FstatSource(const FstatSource&) = delete;
  FstatSource& operator=(const FstatSource&) = delete;
  // time = the t column, label "FILE t=T". Throws ParseError on bad input.
  std::optional<topology::Snapshot> next() override;

private:
  struct State;
  std::unique_ptr<State> state_;
};

std::vector<topology::Snapshot> read_fstat(const std::filesystem::path& path, const FstatOptions& options = {});

// The J of a WALL=J wall option (pd-tool --fstat-wall, Python fstat_wall): a
// negative integer, the partner index MercuryDPM writes for that wall. Throws
// InputError naming `option` otherwise.
long long parse_fstat_wall_index(const std::string& j, const std::string& option);

}  // namespace forcenet::io
