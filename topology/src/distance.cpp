#include "forcenet/topology/distance.hpp"

#include <gudhi/Bottleneck.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <string>
#include <utility>

#include "forcenet/error.hpp"

namespace forcenet::topology {

namespace {

constexpr Distance kInf = std::numeric_limits<Distance>::infinity();

void check_order(double p) {
  if (!(p >= 1) || std::isinf(p))
    throw InputError("the Wasserstein order p must be a finite number >= 1, got " + std::to_string(p));
}

// x^p, with the common orders spelled out: pow() is slow and p = 1, 2 are most used.
double power(double x, double p) {
  if (p == 1) return x;
  if (p == 2) return x * x;
  return std::pow(x, p);
}

double linf(const PersistencePair& a, const PersistencePair& b) {
  return std::max(std::abs(a.birth - b.birth), std::abs(a.death - b.death));
}

// L-infinity distance of a point to the diagonal (its nearest diagonal point is
// the midpoint ((b + d) / 2, (b + d) / 2)).
double to_diagonal(const PersistencePair& a) { return std::abs(a.birth - a.death) / 2; }

// The finite points a diagram contributes under a policy: its pairs, plus its
// essential classes as (b, 0) when they are capped.
std::vector<PersistencePair> finite_points(const Diagram& d, EssentialPolicy essential) {
  std::vector<PersistencePair> points(d.pairs.begin(), d.pairs.end());
  if (essential == EssentialPolicy::Cap)
    for (Force b : d.essential) points.push_back({b, 0});
  return points;
}

// Sum of |a_k - b_k|^p over the sorted births (the optimal matching on a line
// for any convex cost), and the largest term's base; infinite for different counts.
std::pair<double, double> essential_cost(const Diagram& a, const Diagram& b, double p) {
  if (a.essential.size() != b.essential.size()) return {kInf, kInf};
  auto x = a.essential, y = b.essential;
  std::sort(x.begin(), x.end());
  std::sort(y.begin(), y.end());
  double sum = 0, largest = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double gap = std::abs(x[k] - y[k]);
    sum += power(gap, p);
    largest = std::max(largest, gap);
  }
  return {sum, largest};
}

// A square assignment problem given by its finite entries, row by row (CSR).
struct SparseCosts {
  std::size_t size = 0;
  std::vector<std::size_t> start;  // row i's entries are [start[i], start[i + 1])
  std::vector<std::size_t> col;
  std::vector<double> cost;
};

// Minimum-cost perfect matching by successive shortest augmenting paths with
// dual potentials (the Hungarian method as Jonker and Volgenant organise it:
// column reduction, reduction of the free rows, then one Dijkstra search per
// row still free, over the finite entries only). Exact up to rounding of the
// additions; O(N E log E) in the worst case. A perfect matching of finite cost
// must exist. Returns row_of[j], the row matched to column j.
std::vector<std::size_t> solve_assignment(const SparseCosts& c) {
  constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
  const std::size_t n = c.size;
  std::vector<double> u(n, 0), v(n, kInf);
  std::vector<std::size_t> row_of(n, kNone), col_of(n, kNone);

  // Column reduction: v_j = min_i c_ij with u = 0 is dual feasible; a row
  // takes a column where its cost is that minimum (a tight edge) if both are free.
  for (std::size_t e = 0; e < c.col.size(); ++e) v[c.col[e]] = std::min(v[c.col[e]], c.cost[e]);
  for (std::size_t j = 0; j < n; ++j)
    if (std::isinf(v[j])) throw Error("assignment problem without a finite perfect matching");
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t e = c.start[i]; e < c.start[i + 1] && col_of[i] == kNone; ++e)
      if (c.cost[e] == v[c.col[e]] && row_of[c.col[e]] == kNone) {
        row_of[c.col[e]] = i;
        col_of[i] = c.col[e];
      }
  // Row reduction of the free rows: u_i = min_j (c_ij - v_j) keeps feasibility;
  // the row takes its best column when that column is free.
  for (std::size_t i = 0; i < n; ++i) {
    if (col_of[i] != kNone) continue;
    double best = kInf;
    std::size_t best_col = kNone;
    for (std::size_t e = c.start[i]; e < c.start[i + 1]; ++e) {
      const double reduced = c.cost[e] - v[c.col[e]];
      if (reduced < best || (reduced == best && row_of[c.col[e]] == kNone)) {
        best = reduced;
        best_col = c.col[e];
      }
    }
    if (best_col == kNone) throw Error("assignment problem without a finite perfect matching");
    u[i] = best;
    if (row_of[best_col] == kNone) {
      row_of[best_col] = i;
      col_of[i] = best_col;
    }
  }

  // Shortest augmenting paths from each free row, in reduced costs (>= 0).
  std::vector<double> dist(n, kInf);
  std::vector<std::size_t> pred(n, kNone);  // the row from which a column was reached
  std::vector<char> done(n, 0);
  std::vector<std::size_t> touched, scanned;
  using Entry = std::pair<double, std::size_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap;
  for (std::size_t root = 0; root < n; ++root) {
    if (col_of[root] != kNone) continue;
    auto relax = [&](std::size_t i, double base) {
      for (std::size_t e = c.start[i]; e < c.start[i + 1]; ++e) {
        const std::size_t j = c.col[e];
        if (done[j]) continue;
        const double d = base + std::max(0.0, c.cost[e] - u[i] - v[j]);
        if (d < dist[j]) {
          if (std::isinf(dist[j])) touched.push_back(j);
          dist[j] = d;
          pred[j] = i;
          heap.emplace(d, j);
        }
      }
    };
    relax(root, 0.0);
    std::size_t end = kNone;
    double total = 0;
    while (!heap.empty()) {
      const auto [d, j] = heap.top();
      heap.pop();
      if (done[j] || d > dist[j]) continue;
      if (row_of[j] == kNone) {
        end = j;
        total = d;
        break;
      }
      done[j] = 1;
      scanned.push_back(j);
      relax(row_of[j], d);  // the matched edge into row_of[j] has reduced cost 0
    }
    if (end == kNone) throw Error("assignment problem without a finite perfect matching");
    // Potentials: every scanned column and its row move by (total - dist), the
    // root by total; reduced costs stay >= 0 and the path becomes tight.
    for (std::size_t j : scanned) {
      const double shift = total - dist[j];
      v[j] -= shift;
      u[row_of[j]] += shift;
    }
    u[root] += total;
    // Augment: flip the path back from the free column to the root.
    for (std::size_t j = end;;) {
      const std::size_t i = pred[j];
      const std::size_t previous = col_of[i];
      row_of[j] = i;
      col_of[i] = j;
      if (i == root) break;
      j = previous;
    }
    for (std::size_t j : touched) {
      dist[j] = kInf;
      done[j] = 0;
    }
    touched.clear();
    scanned.clear();
    heap = {};
  }
  return row_of;
}

}  // namespace

Distance wasserstein_finite(std::span<const PersistencePair> a, std::span<const PersistencePair> b, double p) {
  check_order(p);
  const std::size_t n = a.size(), m = b.size();
  if (n == 0 && m == 0) return 0;
  // Rows: the points of a, then one diagonal slot per point of b; columns: the
  // points of b, then one diagonal slot per point of a. Point a_i may go to the
  // diagonal only through its own slot m + i (and b_j through row n + j);
  // diagonal slots pair with each other at no cost. One slot per point changes
  // no optimum (all slots are alike) and removes ties the solver would explore.
  // A pair (a_i, b_j) costing at least both their diagonal costs is left out:
  // sending both to the diagonal instead is never worse (and always possible:
  // a_i's slot and b_j's slot are then held by diagonal slots, which swap).
  std::vector<double> a_diag(n), b_diag(m);
  for (std::size_t i = 0; i < n; ++i) a_diag[i] = power(to_diagonal(a[i]), p);
  for (std::size_t j = 0; j < m; ++j) b_diag[j] = power(to_diagonal(b[j]), p);
  SparseCosts c;
  c.size = n + m;
  c.start.reserve(n + m + 1);
  c.start.push_back(0);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < m; ++j) {
      const double d = power(linf(a[i], b[j]), p);
      if (d < a_diag[i] + b_diag[j]) {
        c.col.push_back(j);
        c.cost.push_back(d);
      }
    }
    c.col.push_back(m + i);
    c.cost.push_back(a_diag[i]);
    c.start.push_back(c.col.size());
  }
  for (std::size_t j = 0; j < m; ++j) {
    c.col.push_back(j);
    c.cost.push_back(b_diag[j]);
    for (std::size_t k = 0; k < n; ++k) {
      c.col.push_back(m + k);
      c.cost.push_back(0.0);
    }
    c.start.push_back(c.col.size());
  }
  const auto row_of = solve_assignment(c);
  // The value is summed from the matching itself, not from the potentials, so
  // it is the cost of an actual matching.
  double total = 0;
  for (std::size_t j = 0; j < n + m; ++j) {
    const std::size_t i = row_of[j];
    if (i < n) total += j < m ? power(linf(a[i], b[j]), p) : a_diag[i];
    else if (j < m) total += b_diag[j];
  }
  return p == 1 ? total : std::pow(total, 1.0 / p);
}

Distance wasserstein_distance(const Diagram& a, const Diagram& b, double p, EssentialPolicy essential) {
  check_order(p);
  double essential_sum = 0;
  if (essential == EssentialPolicy::Match) {
    essential_sum = essential_cost(a, b, p).first;
    if (std::isinf(essential_sum)) return kInf;
  }
  const auto x = finite_points(a, essential), y = finite_points(b, essential);
  const double finite = wasserstein_finite(x, y, p);
  if (essential_sum == 0) return finite;
  const double sum = power(finite, p) + essential_sum;
  return p == 1 ? sum : std::pow(sum, 1.0 / p);
}

namespace {

// The bottleneck problem on the finite points, in GUDHI's sublevel coordinates
// (x, y) = (-b, -d), with GUDHI's own formulas for the two kinds of distance
// so that every value GUDHI can return is one of our candidates, bit for bit.
struct BottleneckGraph {
  std::vector<std::pair<double, double>> a, b;

  static double between(const std::pair<double, double>& p, const std::pair<double, double>& q) {
    return std::max(std::abs(p.first - q.first), std::abs(p.second - q.second));
  }
  static double diagonal(const std::pair<double, double>& p) {
    const double m = (p.first + p.second) / 2;  // the projection GUDHI uses
    return std::max(std::abs(p.first - m), std::abs(p.second - m));
  }

  // Is there a matching of cost <= r? Points of a and b may pair when within r,
  // and a point may go to the diagonal when within r of it. Equivalently (the
  // spare diagonal slots pair among themselves): some matching of a to b with
  // edges <= r covers every point farther than r from the diagonal. Found by
  // Hopcroft-Karp on the full graph with one diagonal slot per point.
  bool feasible(double r) const {
    const std::size_t n = a.size(), m = b.size(), size = n + m;
    constexpr std::size_t kFree = std::numeric_limits<std::size_t>::max();
    // Left: a_0..a_{n-1}, then diagonal slots of b (left n + j pairs with b_j or any
    // right diagonal slot). Right: b_0..b_{m-1}, then diagonal slots of a.
    std::vector<double> da(n), db(m);
    for (std::size_t i = 0; i < n; ++i) da[i] = diagonal(a[i]);
    for (std::size_t j = 0; j < m; ++j) db[j] = diagonal(b[j]);
    auto for_each_neighbor = [&](std::size_t left, const auto& visit) {
      if (left < n) {
        for (std::size_t j = 0; j < m; ++j)
          if (between(a[left], b[j]) <= r && visit(j)) return;
        if (da[left] <= r) visit(m + left);
      } else {
        const std::size_t j = left - n;
        if (db[j] <= r && visit(j)) return;
        for (std::size_t k = 0; k < n; ++k)
          if (visit(m + k)) return;
      }
    };
    std::vector<std::size_t> match_left(size, kFree), match_right(size, kFree), layer(size);
    std::vector<std::size_t> queue;
    std::size_t matched = 0;
    while (true) {
      // Breadth-first layers from the free left vertices.
      constexpr std::size_t kUnreached = std::numeric_limits<std::size_t>::max();
      queue.clear();
      for (std::size_t l = 0; l < size; ++l) {
        layer[l] = match_left[l] == kFree ? 0 : kUnreached;
        if (layer[l] == 0) queue.push_back(l);
      }
      bool found = false;
      for (std::size_t q = 0; q < queue.size(); ++q) {
        const std::size_t l = queue[q];
        for_each_neighbor(l, [&](std::size_t rv) {
          const std::size_t next = match_right[rv];
          if (next == kFree) {
            found = true;
          } else if (layer[next] == kUnreached) {
            layer[next] = layer[l] + 1;
            queue.push_back(next);
          }
          return false;
        });
      }
      if (!found) break;
      const std::size_t matched_before = matched;
      // Depth-first augmentation along the layers (iterative, no recursion depth limit).
      std::vector<std::size_t> path;
      for (std::size_t start = 0; start < size; ++start) {
        if (match_left[start] != kFree) continue;
        // Each frame: a left vertex; we search its neighbours anew (dense graph, cheap).
        path.assign(1, start);
        std::vector<std::size_t> via;  // right vertex used to go down from path[k]
        while (!path.empty()) {
          const std::size_t l = path.back();
          std::size_t chosen = kFree;
          bool free_end = false;
          for_each_neighbor(l, [&](std::size_t rv) {
            const std::size_t next = match_right[rv];
            if (next == kFree) {
              chosen = rv;
              free_end = true;
              return true;
            }
            if (layer[next] == layer[l] + 1) {
              chosen = rv;
              return true;
            }
            return false;
          });
          if (chosen == kFree) {
            layer[l] = kUnreached;  // dead end for this phase
            path.pop_back();
            if (!via.empty()) via.pop_back();
            continue;
          }
          if (free_end) {
            via.push_back(chosen);
            for (std::size_t k = 0; k < path.size(); ++k) {
              match_left[path[k]] = via[k];
              match_right[via[k]] = path[k];
            }
            ++matched;
            layer[start] = kUnreached;
            break;
          }
          via.push_back(chosen);
          path.push_back(match_right[chosen]);
        }
      }
      if (matched == matched_before) break;  // cannot happen; guards the loop
    }
    return matched == size;
  }
};

}  // namespace

Distance bottleneck_distance(const Diagram& a, const Diagram& b, EssentialPolicy essential) {
  double essential_gap = 0;
  if (essential == EssentialPolicy::Match) {
    essential_gap = essential_cost(a, b, 1).second;
    if (std::isinf(essential_gap)) return kInf;
  }
  // GUDHI wants sublevel points (x, y) with x < y: a superlevel point (b, d)
  // is (-b, -d). The L-infinity distance and the distance to the diagonal are
  // unchanged by the sign flip.
  BottleneckGraph g;
  for (const auto& q : finite_points(a, essential)) g.a.emplace_back(-q.birth, -q.death);
  for (const auto& q : finite_points(b, essential)) g.b.emplace_back(-q.birth, -q.death);
  // e = 0 asks GUDHI for the exact distance, one of the pairwise distances.
  double d = Gudhi::persistence_diagram::bottleneck_distance(g.a, g.b, 0.0);
  // GUDHI 3.7's matching can give up too early (the early exit of
  // Graph_matching::multi_augment, fixed upstream in GUDHI pull request 1367)
  // and so return a candidate above the true distance. Its answer is a
  // candidate with a matching; it is exact iff the next smaller candidate has
  // none. One matching check certifies it; otherwise search the smaller ones.
  std::vector<double> below;
  below.push_back(0.0);
  for (const auto& p : g.a) {
    below.push_back(BottleneckGraph::diagonal(p));
    for (const auto& q : g.b) below.push_back(BottleneckGraph::between(p, q));
  }
  for (const auto& q : g.b) below.push_back(BottleneckGraph::diagonal(q));
  std::erase_if(below, [&](double c) { return !(c < d); });
  if (!below.empty()) {
    const double next = *std::max_element(below.begin(), below.end());
    if (g.feasible(next)) {
      std::sort(below.begin(), below.end());
      below.erase(std::unique(below.begin(), below.end()), below.end());
      // The smallest feasible candidate; `next` (the largest) is feasible.
      std::size_t lo = 0, hi = below.size() - 1;
      while (lo < hi) {
        const std::size_t mid = lo + (hi - lo) / 2;
        if (g.feasible(below[mid])) hi = mid;
        else lo = mid + 1;
      }
      d = below[lo];
    }
  }
  return std::max(d, essential_gap);
}

Distance diagram_distance(const Diagram& a, const Diagram& b, const DistanceOptions& options) {
  if (options.metric == Metric::Bottleneck) return bottleneck_distance(a, b, options.essential);
  return wasserstein_distance(a, b, options.p, options.essential);
}

std::vector<Distance> distance_matrix(std::span<const Diagram> diagrams, const DistanceOptions& options,
                                      bool parallel) {
  if (options.metric == Metric::Wasserstein) check_order(options.p);
  const std::size_t n = diagrams.size();
  std::vector<Distance> matrix(n * n, 0);
  std::vector<std::pair<std::size_t, std::size_t>> cells;
  cells.reserve(n * (n - (n > 0)) / 2);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) cells.emplace_back(i, j);
  auto fill = [&](std::size_t k) {
    const auto [i, j] = cells[k];
    const Distance d = diagram_distance(diagrams[i], diagrams[j], options);
    matrix[i * n + j] = d;
    matrix[j * n + i] = d;
  };
  if (parallel) {
    // Each cell is written by exactly one task: no reduction, so no order effects.
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, cells.size(), 1),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t k = r.begin(); k != r.end(); ++k) fill(k);
                      });
  } else {
    for (std::size_t k = 0; k < cells.size(); ++k) fill(k);
  }
  return matrix;
}

std::vector<SeriesRow> distance_series(SnapshotSource& source, const FiltrationOptions& filtration,
                                       const PersistenceBackend& backend, const DistanceOptions& options,
                                       const std::function<void(const SeriesRow&)>& on_row) {
  if (options.metric == Metric::Wasserstein) check_order(options.p);
  std::vector<SeriesRow> rows;
  std::vector<Diagram> first, previous;
  while (auto snapshot = source.next()) {
    auto result = compute_persistence(snapshot->network, filtration, backend);
    SeriesRow row;
    row.index = rows.size();
    row.label = snapshot->label;
    if (rows.empty()) {
      first = result.diagrams;
    } else if (result.diagrams.size() != first.size()) {
      throw InputError(snapshot->label + ": has homology up to dimension " +
                       std::to_string(result.diagrams.size() - 1) + " but the first snapshot up to " +
                       std::to_string(first.size() - 1) + " (give --dim or --max-hom)");
    }
    for (std::size_t k = 0; k < result.diagrams.size(); ++k) {
      row.to_first.push_back(diagram_distance(first[k], result.diagrams[k], options));
      if (!rows.empty()) row.to_previous.push_back(diagram_distance(previous[k], result.diagrams[k], options));
    }
    previous = std::move(result.diagrams);
    if (on_row) on_row(row);
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace forcenet::topology
