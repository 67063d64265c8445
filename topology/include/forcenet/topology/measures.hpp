// Measures read off persistence diagrams: Betti numbers at thresholds, Betti
// curves, total persistence and the paper's B0 bins. Essential classes count
// as dying at t = 0 in all of them (docs/conventions.md).
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "forcenet/topology/diagram.hpp"
#include "forcenet/topology/types.hpp"

namespace forcenet::topology {

// Betti number of the diagram's dimension at each threshold t >= 0:
// #{points with d <= t < b}. Throws InputError for a negative or NaN threshold.
std::vector<std::size_t> betti_numbers(const Diagram& diagram, std::span<const Force> thresholds);
std::size_t betti_number(const Diagram& diagram, Force threshold);

// Thresholds start, start+step, ... up to stop inclusive (within step * 1e-9),
// each rounded to 12 significant digits.
std::vector<Force> threshold_grid(Force start, Force stop, Force step);

// Sum of lifespans b - d, essential classes contributing b.
Force total_persistence(const Diagram& diagram);

// The paper's bins (Kovalcinova, Taranto, Kondic, Sec. V B), meant for
// mean-normalised forces.
struct BinEdges {
  Force rough_max_lifespan = 0.1;  // rough: b - d <= 0.1
  Force medium_min_birth = 1.0;    // weak: b < 1 (and b - d > 0.1)
  Force strong_min_birth = 2.5;    // medium: 1 <= b < 2.5; strong: b >= 2.5
};

struct PersistenceBins {
  std::size_t rough = 0, weak = 0, medium = 0, strong = 0;
  std::size_t total() const noexcept { return rough + weak + medium + strong; }
};

PersistenceBins persistence_bins(const Diagram& diagram, const BinEdges& edges = {});

}  // namespace forcenet::topology
