// Distances between persistence diagrams: the bottleneck distance and the
// Wasserstein distance W_p, both exact with a certificate and searching
// neighbours only (docs/distances.md, last section), with the L-infinity ground metric and
// the usual matching of points to the diagonal; pairwise matrices and the
// distances along a run of snapshots. docs/distances.md states the rules.
#pragma once

#include <cstddef>
#include <functional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "forcenet/topology/diagram.hpp"
#include "forcenet/topology/filtration.hpp"
#include "forcenet/topology/persistence.hpp"
#include "forcenet/topology/snapshot.hpp"
#include "forcenet/topology/types.hpp"

namespace forcenet::topology {

using Distance = double;

enum class Metric { Bottleneck, Wasserstein };

// How classes that never die (listed apart by their birth) enter a distance.
enum class EssentialPolicy {
  // Essential classes are matched only among themselves, by sorted birth (the
  // optimal matching on a line); a diagram with a different number of them is
  // at infinite distance.
  Match,
  // Essential classes are the points (b, 0), as in every measure
  // (docs/conventions.md), and are matched like any other point: always finite.
  Cap
};

struct DistanceOptions {
  Metric metric = Metric::Bottleneck;
  double p = 2;  // order of W_p, p >= 1 (ignored by the bottleneck distance)
  EssentialPolicy essential = EssentialPolicy::Match;
};

// Throws InputError for p < 1 or NaN. Return +infinity when the essential
// classes cannot be matched (EssentialPolicy::Match, different counts).
Distance bottleneck_distance(const Diagram& a, const Diagram& b,
                             EssentialPolicy essential = EssentialPolicy::Match);
Distance wasserstein_distance(const Diagram& a, const Diagram& b, double p,
                              EssentialPolicy essential = EssentialPolicy::Match);
Distance diagram_distance(const Diagram& a, const Diagram& b, const DistanceOptions& options);

// The finite part only: W_p between point sets (birth, death) with the
// diagonal, exactly: the shortest-augmenting-path assignment algorithm on
// near-neighbour pairs, certified optimal on all of them by its duals.
// Exposed for tests and benchmarks.
Distance wasserstein_finite(std::span<const PersistencePair> a, std::span<const PersistencePair> b, double p);

// One optimal matching behind diagram_distance(a, b, options). Points are
// numbered as the diagrams list them: finite pairs 0..pairs-1, then the
// essential classes. `matched` holds (i, j): point i of a goes to point j of
// b; every other point goes to the diagonal (under EssentialPolicy::Match an
// essential class is always matched, by sorted birth). For the bottleneck
// distance the matching is one whose largest cost is the distance; for W_p
// it minimises the sum of costs. Throws InputError when the distance is
// infinite (different numbers of essential classes under Match).
struct DiagramMatching {
  Distance distance = 0;
  std::vector<std::pair<std::size_t, std::size_t>> matched;  // sorted by i
  std::vector<std::size_t> a_to_diagonal, b_to_diagonal;     // sorted
};
DiagramMatching optimal_matching(const Diagram& a, const Diagram& b, const DistanceOptions& options);

// Symmetric n x n matrix, row-major, zero diagonal. parallel = true spreads
// the pairs over TBB's threads; every entry is computed by the same code on
// the same data, so the result is identical to the serial one.
std::vector<Distance> distance_matrix(std::span<const Diagram> diagrams, const DistanceOptions& options,
                                      bool parallel = true);

// Distances along a run: for each snapshot, to the previous one and to the
// first, in every homology dimension 0..max_hom.
struct SeriesRow {
  std::size_t index = 0;
  std::string label;
  std::vector<Distance> to_previous;  // empty for the first snapshot
  std::vector<Distance> to_first;
};

// Consumes the source; diagrams come from build_filtration(options) and the
// backend. on_row (if set) is called as each row is ready.
std::vector<SeriesRow> distance_series(SnapshotSource& source, const FiltrationOptions& filtration,
                                       const PersistenceBackend& backend, const DistanceOptions& options,
                                       const std::function<void(const SeriesRow&)>& on_row = {});

}  // namespace forcenet::topology
