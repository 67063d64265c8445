// The measures of one realization's snapshots, kept in a file
// (run-rr/measures.json, docs/ensembles.md "The measures of a realization"),
// so that an ensemble can be analysed again without its snapshots: every
// number is written so that it reads back to the same double, and the tables
// aggregated from the file are the tables aggregated from the snapshots, byte
// for byte.
//
// The file records the measure options it was made with (the F_th grid, the
// filtration, the bins, the PDF grid, the skeleton), and reading it under
// other options is refused: its numbers would not be those options' numbers.
//
// H0 diagrams are kept only for the snapshots `keep_h0` names (an ensemble's
// example diagram comes from one snapshot of its first realization); the
// others read back with an empty h0 and `has_h0` false.
#pragma once

#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "forcenet/ensemble/ensemble.hpp"

namespace forcenet::ensemble {

// One line naming everything in `options` that changes a measure (not the
// backend: every backend gives the same diagrams, which the tests check).
std::string measure_options_key(const MeasureOptions& options);

// The text of a measures file for these snapshots (in the order given);
// keep_h0(m) says whether m's H0 diagram goes with it.
std::string measures_json(std::span<const SnapshotMeasures> snapshots, const MeasureOptions& options,
                          const std::function<bool(const SnapshotMeasures&)>& keep_h0);

struct MeasuresFile {
  std::vector<SnapshotMeasures> snapshots;
  std::vector<bool> has_h0;  // per snapshot: its H0 diagram was kept
};

// Reads a measures file. Throws InputError naming the file for one that does
// not parse, is of another format version, or was made under other options
// than `options` (saying which).
MeasuresFile read_measures_json(const std::filesystem::path& file, const MeasureOptions& options);

}  // namespace forcenet::ensemble
