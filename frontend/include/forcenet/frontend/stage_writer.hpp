// What a DEM compression run writes after each stage, for compress-demo and
// forcenet.dem.compress alike: the snapshot files stage-NNN.contacts and
// .positions, and the stage table stages.csv (header and rows). The two
// front-ends give the same bytes because this is the only writer.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "forcenet/dem/protocol.hpp"
#include "forcenet/topology/contact_network.hpp"
#include "forcenet/topology/persistence.hpp"

namespace forcenet::frontend {

// "stage-007".
std::string stage_name(std::size_t stage);

// The persistence summary of a stage's snapshot in its row: B_k and TP_k at
// threshold 0, k < 3. ok is false (error says why) without a contact or when
// persistence refused the network; the row then leaves B0..TP2 empty.
struct StageTopology {
  bool ok = false;
  std::string error;
  std::array<std::size_t, 3> betti{0, 0, 0};
  std::array<double, 3> tp{0, 0, 0};
  topology::PersistenceResult result;  // the whole result, when ok
};
// The default filtration of the snapshot with `backend`.
StageTopology stage_topology(const topology::ContactNetwork& network, const topology::PersistenceBackend& backend);

class StageWriter {
public:
  // The header line of stages.csv (21 columns, line end included).
  static const char* header();
  // One row (line end included) of stage `r` of a D-dimensional run: B_k and
  // TP_k empty, never 0, when not computed (topology off or !topo.ok, and k >= D).
  static std::string row(const dem::StageResult& r, const StageTopology& topo, int dim);
  // The provenance line of the snapshot files.
  static std::string provenance(const std::string& preset, const std::string& size, std::uint64_t seed,
                                const dem::StageResult& r);

  StageWriter(std::filesystem::path dir, int dim) : dir_(std::move(dir)), dim_(dim) {}
  // The rows already in the table (a resumed run keeps those its checkpoint covers).
  void keep_rows(std::vector<std::string> rows) { rows_ = std::move(rows); }
  const std::vector<std::string>& rows() const { return rows_; }
  const std::filesystem::path& dir() const { return dir_; }

  // DIR/stage-NNN.contacts and .positions, each whole or not at all.
  void write_snapshot(const dem::StageResult& r, const std::string& provenance) const;
  // Adds the stage's row.
  void add_row(const dem::StageResult& r, const StageTopology& topo) { rows_.push_back(row(r, topo, dim_)); }
  // DIR/stages.csv: the header and every row so far, whole or not at all.
  void write_table() const;

private:
  std::filesystem::path dir_;
  int dim_;
  std::vector<std::string> rows_;
};

}  // namespace forcenet::frontend
