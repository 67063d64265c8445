#include "forcenet/topology/distance.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <functional>
#include <iterator>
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

// W_p as a transportation problem with one node for each diagonal. Rows:
// the points a_0..a_{n-1} (one unit each), then D, the diagonal of a's side,
// which supplies m units; columns: the points b_0..b_{m-1} (one unit each),
// then E, the diagonal of b's side, which takes n units. Edges: a_i -> b_j
// at c_ij for the pairs given (CSR), a_i -> E at a_i's diagonal cost, D ->
// b_j at b_j's, and D -> E at 0 with no limit. One node per diagonal instead
// of a slot per point keeps the diagonal's duals single numbers, so nothing
// about the diagonal ever needs certifying, and no search wanders among
// thousands of equivalent slots.
struct DiagonalProblem {
  std::size_t n = 0, m = 0;
  std::vector<std::size_t> start;  // a_i's pairs are [start[i], start[i + 1])
  std::vector<std::size_t> col;
  std::vector<double> cost;
  std::vector<double> a_diag, b_diag;
};

// A flow of minimum cost by successive shortest augmenting paths with dual
// potentials, one unit per search (Dijkstra over the residual edges in
// reduced costs). Duals: u (rows, u[n] = D's), v (columns, v[m] = E's), with
// c - u - v >= 0 on every edge and = 0 on every edge that carries flow;
// that is the optimality condition the certificate extends to the pairs
// left out. The flow: a_i sends to col_of[i] (a column, m = E, or kNone
// while a_i is unassigned); b_j receives from row_of[j] (a row, n = D, or
// kNone); D also sends to_e units straight to E.
class DiagonalFlow {
public:
  static constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();

  // Dual feasible potentials and as much tight flow as a greedy pass finds
  // (Jonker and Volgenant's column and row reductions, per kind of node).
  void start_cold(const DiagonalProblem& c) {
    const std::size_t n = c.n, m = c.m;
    u.assign(n + 1, 0);
    v.assign(m + 1, 0);
    col_of.assign(n, kNone);
    row_of.assign(m, kNone);
    e_rows.clear();
    e_position.assign(n, kNone);
    to_e = into_e = out_of_d = 0;
    // Column reduction: v_j = the cheapest edge into b_j (D's included); v_E
    // = 0, D's edge. All costs are >= 0, so u = 0 is feasible with these.
    for (std::size_t j = 0; j < m; ++j) v[j] = c.b_diag[j];
    for (std::size_t e = 0; e < c.col.size(); ++e) v[c.col[e]] = std::min(v[c.col[e]], c.cost[e]);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t e = c.start[i]; e < c.start[i + 1] && col_of[i] == kNone; ++e)
        if (c.cost[e] == v[c.col[e]] && row_of[c.col[e]] == kNone) assign(i, c.col[e]);
    for (std::size_t j = 0; j < m; ++j)
      if (row_of[j] == kNone && c.b_diag[j] == v[j]) {
        row_of[j] = n;
        ++out_of_d;
      }
    // Row reduction of the free points: u_i = their smallest reduced cost;
    // a point takes that column when it is free.
    for (std::size_t i = 0; i < n; ++i) {
      if (col_of[i] != kNone) continue;
      double best = c.a_diag[i] - v[m];
      std::size_t best_col = m;
      for (std::size_t e = c.start[i]; e < c.start[i + 1]; ++e) {
        const double reduced = c.cost[e] - v[c.col[e]];
        if (reduced < best || (reduced == best && row_of[c.col[e]] == kNone)) {
          best = reduced;
          best_col = c.col[e];
        }
      }
      u[i] = best;
      if (best_col == m ? into_e < n : row_of[best_col] == kNone) assign(i, best_col);
    }
    // u_D = 0 keeps D's edges feasible (b_diag_j >= v_j, and v_E = 0), and
    // D -> E is tight: D's spare units go straight to E while E has room.
    const std::size_t spare = std::min(m - out_of_d, n - into_e);
    to_e += spare;
    into_e += spare;
    out_of_d += spare;
  }

  // After pairs joined the problem: a point whose new edges break
  // c - u - v >= 0 lowers u_i until they hold, which loosens the edge it
  // sends on, so it is unassigned and searches anew; the others keep theirs.
  void restore_feasibility(const DiagonalProblem& c) {
    for (std::size_t i = 0; i < c.n; ++i) {
      double lowest = 0;
      for (std::size_t e = c.start[i]; e < c.start[i + 1]; ++e)
        lowest = std::min(lowest, c.cost[e] - u[i] - v[c.col[e]]);
      if (lowest >= 0) continue;
      u[i] += lowest;
      if (col_of[i] == c.m) --into_e;
      else if (col_of[i] != kNone) row_of[col_of[i]] = kNone;
      set_col(i, kNone);
    }
  }

  // Routes every unit still unassigned: each free point, then D's spare units.
  void solve(const DiagonalProblem& c) {
    const std::size_t n = c.n, m = c.m;
    reduce_free_rows(c);
    dist.assign(m + 1, kInf);
    pred.assign(m + 1, kNone);
    done.assign(m + 1, 0);
    row_dist.assign(n + 1, 0);
    via.assign(n + 1, kNone);
    reached.assign(n + 1, 0);
    // D's edges in increasing order of b_diag_j - v_j as it stands now: v
    // only falls during the searches, so these keys stay lower bounds of the
    // reduced costs (plus u_D), and a search offers D's edges lazily in this
    // order, only as far as its distances reach, instead of all m each time.
    d_order.resize(m);
    d_key.resize(m);
    for (std::size_t j = 0; j < m; ++j) d_order[j] = j;
    std::sort(d_order.begin(), d_order.end(), [&](std::size_t s, std::size_t t) {
      const double ks = c.b_diag[s] - v[s], kt = c.b_diag[t] - v[t];
      return ks < kt || (ks == kt && s < t);
    });
    for (std::size_t k = 0; k < m; ++k) d_key[k] = c.b_diag[d_order[k]] - v[d_order[k]];
    for (std::size_t i = 0; i < n; ++i)
      if (col_of[i] == kNone) augment(c, i);
    while (out_of_d < m) augment(c, n);
  }

  // The cost of the flow, summed from its edges (not from the duals).
  double cost(const DiagonalProblem& c, const std::function<double(std::size_t, std::size_t)>& pair_cost) const {
    double total = 0;
    for (std::size_t i = 0; i < c.n; ++i) total += col_of[i] == c.m ? c.a_diag[i] : pair_cost(i, col_of[i]);
    for (std::size_t j = 0; j < c.m; ++j)
      if (row_of[j] == c.n) total += c.b_diag[j];
    return total;
  }

  std::vector<double> u, v;
  std::vector<std::size_t> col_of, row_of;

private:
  // Jonker and Volgenant's augmenting row reduction, on the points only: a
  // free point takes its cheapest column j1, lowering v_j1 until its second
  // cheapest is as good (so u_i + v = c on both, and no other edge breaks:
  // v only fell), and the point that held j1 is freed to do the same. An
  // auction without a search; it settles most free points of a round at the
  // cost of a scan of their entries. Where the move would loosen an edge
  // that carries flow (E, whose v the D -> E flow pins, or a column D
  // serves), or on a tie with a held column, the point is left to the
  // searches; the steps are bounded, so ties cannot cycle.
  void reduce_free_rows(const DiagonalProblem& c) {
    const std::size_t n = c.n, m = c.m;
    std::deque<std::size_t> queue;
    for (std::size_t i = 0; i < n; ++i)
      if (col_of[i] == kNone) queue.push_back(i);
    for (std::size_t steps = 0, limit = 4 * queue.size() + 16; !queue.empty() && steps < limit; ++steps) {
      const std::size_t i = queue.front();
      queue.pop_front();
      double u1 = c.a_diag[i] - v[m], u2 = kInf;
      std::size_t j1 = m;
      for (std::size_t e = c.start[i]; e < c.start[i + 1]; ++e) {
        const double reduced = c.cost[e] - v[c.col[e]];
        if (reduced < u1) {
          u2 = u1;
          u1 = reduced;
          j1 = c.col[e];
        } else if (reduced < u2) {
          u2 = reduced;
        }
      }
      if (j1 == m) {
        if (into_e < n) {
          u[i] = u1;
          assign(i, m);
        }
        continue;  // else E is full: a search moves a unit out of it
      }
      const std::size_t holder = row_of[j1];
      if (holder == n || !(u1 < u2)) {
        if (holder == kNone) {  // a tie, with a free column: take it
          u[i] = u1;
          assign(i, j1);
        }
        continue;
      }
      v[j1] -= u2 - u1;
      u[i] = u2;
      if (holder != kNone) {
        set_col(holder, kNone);
        queue.push_front(holder);
      }
      assign(i, j1);
    }
  }

  void assign(std::size_t i, std::size_t j) {
    set_col(i, j);
    if (j == row_of.size()) ++into_e;
    else row_of[j] = i;
  }

  // col_of[i] = j, keeping e_rows, the points that send to E, up to date (a
  // search that reaches E reaches them all, and they are few).
  void set_col(std::size_t i, std::size_t j) {
    const std::size_t e = row_of.size();
    if (col_of[i] == e && j != e) {
      const std::size_t last = e_rows.back();
      e_rows[e_position[i]] = last;
      e_position[last] = e_position[i];
      e_rows.pop_back();
      e_position[i] = kNone;
    } else if (col_of[i] != e && j == e) {
      e_position[i] = e_rows.size();
      e_rows.push_back(i);
    }
    col_of[i] = j;
  }

  // One shortest path from row `root` (a point, or D when root == n) to a
  // column with room: a free b_j, or E while it has taken fewer than n units.
  void augment(const DiagonalProblem& c, std::size_t root) {
    const std::size_t n = c.n, m = c.m;
    auto offer = [&](std::size_t r, double base, std::size_t j, double edge_cost) {
      if (done[j]) return;
      const double d = base + std::max(0.0, edge_cost - u[r] - v[j]);
      if (d < dist[j]) {
        if (std::isinf(dist[j])) touched.push_back(j);
        dist[j] = d;
        pred[j] = r;
        heap.emplace(d, j);
      }
    };
    auto relax = [&](std::size_t r, double base) {
      if (r < n) {
        for (std::size_t e = c.start[r]; e < c.start[r + 1]; ++e) offer(r, base, c.col[e], c.cost[e]);
        offer(r, base, m, c.a_diag[r]);
      } else {
        offer(n, base, m, 0.0);
        d_base = base;
        d_next = 0;
        if (m > 0) heap.emplace(base + std::max(0.0, d_key[0] - u[n]), kCursor);
      }
    };
    // A row is reached through a column it sends to, at that column's
    // distance (the edge is tight); D sends to many, and counts once.
    auto reach = [&](std::size_t r, std::size_t through, double d) {
      if (reached[r]) return;
      reached[r] = 1;
      reached_rows.push_back(r);
      row_dist[r] = d;
      via[r] = through;
      relax(r, d);
    };
    reach(root, kNone, 0.0);
    std::size_t end = kNone;
    double total = 0;
    while (!heap.empty()) {
      const auto [d, j] = heap.top();
      heap.pop();
      if (j == kCursor) {
        // D's next edge in key order; then the cursor moves on, at a key
        // that is a lower bound of every edge after it.
        const std::size_t col = d_order[d_next];
        offer(n, d_base, col, c.b_diag[col]);
        if (++d_next < m) heap.emplace(d_base + std::max(0.0, d_key[d_next] - u[n]), kCursor);
        continue;
      }
      if (done[j] || d > dist[j]) continue;
      if (j < m ? row_of[j] == kNone : into_e < n) {
        end = j;
        total = d;
        break;
      }
      done[j] = 1;
      scanned.push_back(j);
      if (j < m) {
        reach(row_of[j], j, d);
      } else {
        for (std::size_t k = 0; k < e_rows.size(); ++k) reach(e_rows[k], m, d);
        if (to_e > 0) reach(n, m, d);
      }
    }
    if (end == kNone) throw Error("internal: no augmenting path in the diagram matching");
    // Potentials: scanned columns and reached rows move by (total - dist);
    // reduced costs stay >= 0 and the path becomes tight.
    for (std::size_t j : scanned) v[j] -= total - dist[j];
    for (std::size_t r : reached_rows) u[r] += total - row_dist[r];
    // Flip the path back from the column with room to the root: each row
    // sends to the column it reached onwards instead of the one it came by.
    for (std::size_t j = end;;) {
      const std::size_t r = pred[j];
      if (r < n) set_col(r, j);
      else if (j == m) ++to_e;
      if (j < m) row_of[j] = r;
      if (r == root) break;
      j = via[r];
      if (r == n && j == m) --to_e;  // D stops sending to E on this path
    }
    if (end == m) ++into_e;
    if (root == n) ++out_of_d;
    for (std::size_t j : touched) {
      dist[j] = kInf;
      done[j] = 0;
    }
    for (std::size_t r : reached_rows) reached[r] = 0;
    touched.clear();
    scanned.clear();
    reached_rows.clear();
    heap = {};
  }

  std::size_t to_e = 0, into_e = 0, out_of_d = 0;
  std::vector<std::size_t> e_rows, e_position;  // e_rows[e_position[i]] == i while col_of[i] == E
  // D's edges by key (see solve), and the search's lazy cursor over them.
  static constexpr std::size_t kCursor = kNone;
  std::vector<std::size_t> d_order;
  std::vector<double> d_key;
  std::size_t d_next = 0;
  double d_base = 0;
  // Search scratch, kept between searches.
  std::vector<double> dist, row_dist;
  std::vector<std::size_t> pred, via, touched, scanned, reached_rows;
  std::vector<char> done, reached;
  using Entry = std::pair<double, std::size_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap;
};
// Points indexed for the neighbour searches of both distances: sorted by
// their first coordinate (nearest neighbours walk outwards from q.x), and
// bucketed in a uniform grid of about two points a cell (the L-infinity ball
// of radius r around q is a square, which a few cells cover; a band
// |x - q.x| <= r would hold a fraction 2r of the points whatever r's
// height).
class SortedByX {
public:
  explicit SortedByX(std::span<const std::pair<double, double>> points) {
    order_.resize(points.size());
    for (std::size_t k = 0; k < points.size(); ++k) order_[k] = k;
    std::sort(order_.begin(), order_.end(), [&](std::size_t s, std::size_t t) {
      return points[s].first < points[t].first || (points[s].first == points[t].first && s < t);
    });
    x_.reserve(points.size());
    y_.reserve(points.size());
    for (std::size_t k : order_) {
      x_.push_back(points[k].first);
      y_.push_back(points[k].second);
    }
    build_grid(points);
  }
  std::size_t size() const noexcept { return order_.size(); }

  // Calls visit(index, x, y) for every point with |x - q.x| <= r and
  // |y - q.y| <= r at least (and a few more): the square is widened by a few
  // ulps so that rounding never drops a point whose computed distance is
  // <= r; callers test the distance.
  template <class Visit>
  void square(double qx, double qy, double r, const Visit& visit) const {
    if (x_.empty() || !(r >= 0)) return;
    const double sx = (std::abs(qx) + r) * 1e-15 + std::numeric_limits<double>::denorm_min();
    const double sy = (std::abs(qy) + r) * 1e-15 + std::numeric_limits<double>::denorm_min();
    const double xl = qx - r - sx, xh = qx + r + sx, yl = qy - r - sy, yh = qy + r + sy;
    if (xh < x0_ || xl > x1_ || yh < y0_ || yl > y1_) return;
    // (x - x0) / side is monotone in x under rounding, so the cells of the
    // clamped corners bound the cells of every point inside.
    const std::size_t cx0 = cell(std::max(xl, x0_), x0_, nx_), cx1 = cell(std::min(xh, x1_), x0_, nx_);
    const std::size_t cy0 = cell(std::max(yl, y0_), y0_, ny_), cy1 = cell(std::min(yh, y1_), y0_, ny_);
    for (std::size_t cy = cy0; cy <= cy1; ++cy)
      for (std::size_t k = cell_start_[cy * nx_ + cx0]; k < cell_start_[cy * nx_ + cx1 + 1]; ++k)
        visit(cell_index_[k], cell_x_[k], cell_y_[k]);
  }

  // The k points nearest to q in L-infinity (fewer if there are fewer), by
  // walking outwards from q.x until the band cannot hold a nearer one.
  void nearest(double qx, double qy, std::size_t k, std::vector<std::pair<double, std::size_t>>& out) const {
    out.clear();
    if (k == 0 || x_.empty()) return;
    // A max-heap on distance holds the best k so far.
    auto worse = [](const auto& s, const auto& t) { return s.first < t.first; };
    const auto mid = static_cast<std::size_t>(std::lower_bound(x_.begin(), x_.end(), qx) - x_.begin());
    std::size_t left = mid, right = mid;  // next candidates: left - 1 and right
    while (left > 0 || right < x_.size()) {
      const double dl = left > 0 ? qx - x_[left - 1] : kInf;
      const double dr = right < x_.size() ? x_[right] - qx : kInf;
      const bool go_left = dl <= dr;
      const double dx = go_left ? dl : dr;
      if (out.size() == k && dx > out.front().first) break;
      const std::size_t s = go_left ? --left : right++;
      const double d = std::max(std::abs(x_[s] - qx), std::abs(y_[s] - qy));
      if (out.size() < k) {
        out.emplace_back(d, order_[s]);
        std::push_heap(out.begin(), out.end(), worse);
      } else if (d < out.front().first) {
        std::pop_heap(out.begin(), out.end(), worse);
        out.back() = {d, order_[s]};
        std::push_heap(out.begin(), out.end(), worse);
      }
    }
  }

private:
  // Clamped before the conversion (which is undefined past the range).
  std::size_t cell(double t, double origin, std::size_t cells) const {
    const double q = (t - origin) / side_;
    if (!(q < static_cast<double>(cells - 1))) return cells - 1;
    return q > 0 ? static_cast<std::size_t>(q) : 0;
  }

  void build_grid(std::span<const std::pair<double, double>> points) {
    if (points.empty()) return;
    x0_ = x1_ = points[0].first;
    y0_ = y1_ = points[0].second;
    for (const auto& [x, y] : points) {
      x0_ = std::min(x0_, x), x1_ = std::max(x1_, x);
      y0_ = std::min(y0_, y), y1_ = std::max(y1_, y);
    }
    // About points / 2 cells; never thinner than the longer side / that
    // many, so that points on a line (a flat box) still get that many cells.
    const double target = std::max(1.0, static_cast<double>(points.size()) / 2);
    const double w = x1_ - x0_, h = y1_ - y0_;
    side_ = std::max(std::sqrt(w * h / target), std::max(w, h) / target);
    if (!(side_ > 0) || !std::isfinite(side_) || !std::isfinite(w) || !std::isfinite(h)) {
      side_ = 1;
      nx_ = ny_ = 1;
    } else {
      nx_ = std::min(static_cast<std::size_t>(w / side_) + 1, static_cast<std::size_t>(target) + 1);
      ny_ = std::min(static_cast<std::size_t>(h / side_) + 1, static_cast<std::size_t>(target) + 1);
    }
    // Row-major cells (y, then x): a row of cells of the square is one run.
    // Points in x order within a cell, so visits are in a fixed order.
    cell_start_.assign(nx_ * ny_ + 1, 0);
    std::vector<std::size_t> cell_of(x_.size());
    for (std::size_t k = 0; k < x_.size(); ++k) {
      cell_of[k] = nx_ == 1 && ny_ == 1 ? 0 : cell(y_[k], y0_, ny_) * nx_ + cell(x_[k], x0_, nx_);
      ++cell_start_[cell_of[k] + 1];
    }
    for (std::size_t c = 0; c + 1 < cell_start_.size(); ++c) cell_start_[c + 1] += cell_start_[c];
    cell_index_.resize(x_.size());
    cell_x_.resize(x_.size());
    cell_y_.resize(x_.size());
    std::vector<std::size_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t k = 0; k < x_.size(); ++k) {
      const std::size_t at = fill[cell_of[k]]++;
      cell_index_[at] = order_[k];
      cell_x_[at] = x_[k];
      cell_y_[at] = y_[k];
    }
  }

  std::vector<std::size_t> order_;
  std::vector<double> x_, y_;
  double x0_ = 0, x1_ = 0, y0_ = 0, y1_ = 0, side_ = 1;
  std::size_t nx_ = 0, ny_ = 0;
  std::vector<std::size_t> cell_start_, cell_index_;
  std::vector<double> cell_x_, cell_y_;
};

std::vector<std::pair<double, double>> coordinates(std::span<const PersistencePair> points) {
  std::vector<std::pair<double, double>> xy;
  xy.reserve(points.size());
  for (const auto& q : points) xy.emplace_back(q.birth, q.death);
  return xy;
}

// How many nearest neighbours of each point the first sparse problem offers.
// The optimal matching of contested diagrams pairs points with near
// neighbours; the certificate below adds whatever edge this guess missed.
constexpr std::size_t kInitialNeighbours = 12;
// How many violated pairs of a row join S per round of the certificate.
constexpr std::size_t kViolationsPerRow = 8;

}  // namespace

// W_p is the transportation problem of DiagonalFlow on every pair (a_i, b_j)
// costing less than both their diagonal costs together (a dearer pair is
// never needed: sending both to the diagonal instead is never worse). Call
// P this problem; it has up to n m pairs. It is solved on a sparse subset S
// of them, the pairs among near neighbours. The solver returns a flow of
// S's problem and duals u, v that are feasible on it and tight on the flow.
// If they are also feasible on every pair of P (u_i + v_j <= c_ij), the
// flow is optimal for P by linear-programming duality: that check is the
// certificate, and it costs a grid search per point, not n m. Pairs that
// fail it (the worst few of each row) join S, and S is solved again from the
// previous duals and flow (restore_feasibility). The diagonal's edges are
// all in every round, so only pairs ever need certifying.
namespace {

// wasserstein_finite, and when `partner` is given, the matching it sums:
// partner[i] is the point of b that a_i goes to, or kNoPartner (the diagonal).
constexpr std::size_t kNoPartner = std::numeric_limits<std::size_t>::max();

Distance wasserstein_oriented(std::span<const PersistencePair> a, std::span<const PersistencePair> b, double p,
                              std::vector<std::size_t>* partner) {
  if (partner) partner->assign(a.size(), kNoPartner);
  const std::size_t n = a.size(), m = b.size();
  if (n == 0 && m == 0) return 0;
  DiagonalProblem c;
  c.n = n;
  c.m = m;
  c.a_diag.resize(n);
  c.b_diag.resize(m);
  for (std::size_t i = 0; i < n; ++i) c.a_diag[i] = power(to_diagonal(a[i]), p);
  for (std::size_t j = 0; j < m; ++j) c.b_diag[j] = power(to_diagonal(b[j]), p);
  const double b_diag_max = m ? *std::max_element(c.b_diag.begin(), c.b_diag.end()) : 0;
  const auto a_xy = coordinates(a), b_xy = coordinates(b);
  const SortedByX a_index(a_xy), b_index(b_xy);
  auto pair_cost = [&](std::size_t i, std::size_t j) { return power(linf(a[i], b[j]), p); };

  // The sparse pairs (i, j), sorted and unique.
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  {
    std::vector<std::pair<double, std::size_t>> near;
    for (std::size_t i = 0; i < n; ++i) {
      b_index.nearest(a_xy[i].first, a_xy[i].second, kInitialNeighbours, near);
      for (const auto& [d, j] : near)
        if (power(d, p) < c.a_diag[i] + c.b_diag[j]) pairs.emplace_back(i, j);
    }
    for (std::size_t j = 0; j < m; ++j) {
      a_index.nearest(b_xy[j].first, b_xy[j].second, kInitialNeighbours, near);
      for (const auto& [d, i] : near)
        if (power(d, p) < c.a_diag[i] + c.b_diag[j]) pairs.emplace_back(i, j);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());

  DiagonalFlow flow;
  std::vector<std::size_t> in_row(m);  // in_row[j] == i: (i, j) is in S
  std::vector<std::pair<double, std::size_t>> worst;  // row i's violations: (reduced cost, j)
  std::vector<std::pair<std::size_t, std::size_t>> missing;
  for (bool first = true;; first = false) {
    c.start.assign(1, 0);
    c.col.clear();
    c.cost.clear();
    for (std::size_t e = 0, i = 0; i < n; ++i) {
      for (; e < pairs.size() && pairs[e].first == i; ++e) {
        c.col.push_back(pairs[e].second);
        c.cost.push_back(pair_cost(i, pairs[e].second));
      }
      c.start.push_back(c.col.size());
    }
    if (first) flow.start_cold(c);
    else flow.restore_feasibility(c);
    flow.solve(c);
    const auto& u = flow.u;
    const auto& v = flow.v;

    // The certificate: pairs (a_i, b_j) of P outside S. A violation needs
    // c_ij < u_i + v_j and c_ij < a_diag_i + b_diag_j, which bounds the square
    // to search. Rounding in the solver leaves reduced costs a few ulps
    // below zero; only a clear violation is one.
    auto violated = [](double reduced, double scale) { return reduced < -1e-13 * scale; };
    missing.clear();
    std::fill(in_row.begin(), in_row.end(), std::numeric_limits<std::size_t>::max());
    double v_max = -kInf;
    for (std::size_t j = 0; j < m; ++j) v_max = std::max(v_max, v[j]);
    for (std::size_t e = 0, i = 0; i < n; ++i) {
      for (; e < pairs.size() && pairs[e].first == i; ++e) in_row[pairs[e].second] = i;
      const double bound = std::min(u[i] + v_max, c.a_diag[i] + b_diag_max);
      if (!(bound > 0)) continue;
      const double radius = p == 1 ? bound : std::pow(bound, 1.0 / p) * (1 + 1e-12);
      worst.clear();
      b_index.square(a_xy[i].first, a_xy[i].second, radius, [&](std::size_t j, double bx, double by) {
        if (in_row[j] == i) return;
        const double d = std::max(std::abs(a_xy[i].first - bx), std::abs(a_xy[i].second - by));
        if (d > radius) return;
        const double cost = power(d, p);
        if (!(cost < c.a_diag[i] + c.b_diag[j])) return;
        const double reduced = cost - u[i] - v[j];
        if (violated(reduced, cost + std::abs(u[i]) + std::abs(v[j]))) worst.emplace_back(reduced, j);
      });
      // Only the worst few join S: the duals of the next, warm-started round
      // change, and most of the other violations go with them.
      const std::size_t keep = std::min(worst.size(), kViolationsPerRow);
      std::partial_sort(worst.begin(), worst.begin() + static_cast<std::ptrdiff_t>(keep), worst.end());
      for (std::size_t k = 0; k < keep; ++k) missing.emplace_back(i, worst[k].second);
    }
    if (missing.empty()) {
      // The value is summed from the flow itself, not from the duals, so it
      // is the cost of an actual matching.
      if (partner)
        for (std::size_t i = 0; i < n; ++i)
          if (flow.col_of[i] < m) (*partner)[i] = flow.col_of[i];
      const double total = flow.cost(c, pair_cost);
      return p == 1 ? total : std::pow(total, 1.0 / p);
    }
    // `missing` holds no pair of S: sorted, it merges in.
    std::vector<std::pair<std::size_t, std::size_t>> merged;
    merged.reserve(pairs.size() + missing.size());
    std::sort(missing.begin(), missing.end());
    std::merge(pairs.begin(), pairs.end(), missing.begin(), missing.end(), std::back_inserter(merged));
    pairs = std::move(merged);
  }
}

}  // namespace

namespace {

// The larger diagram takes the rows: D then supplies the fewer units, and the
// column reduction of the cold start has the fewer columns to serve (with
// the rows the other way, few points facing many leave D's many spare units
// to a search each, O(m) apiece). Either way the same problem; for diagrams
// of different sizes W(a, b) and W(b, a) are then one computation.
Distance wasserstein_solve(std::span<const PersistencePair> a, std::span<const PersistencePair> b, double p,
                           std::vector<std::size_t>* partner) {
  check_order(p);
  if (b.size() <= a.size()) return wasserstein_oriented(a, b, p, partner);
  std::vector<std::size_t> of_b;
  const Distance d = wasserstein_oriented(b, a, p, partner ? &of_b : nullptr);
  if (partner) {
    partner->assign(a.size(), kNoPartner);
    for (std::size_t j = 0; j < of_b.size(); ++j)
      if (of_b[j] != kNoPartner) (*partner)[of_b[j]] = j;
  }
  return d;
}

}  // namespace

Distance wasserstein_finite(std::span<const PersistencePair> a, std::span<const PersistencePair> b, double p) {
  return wasserstein_solve(a, b, p, nullptr);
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

// Maximum matching of a bipartite graph given by the rows of its left
// vertices (CSR), by Hopcroft and Karp: O(E sqrt(V)). Returns its size.
// `initial`, when given, is a matching to start from (initial[l] a right
// vertex adjacent to l, distinct, or kFree).
std::size_t maximum_matching(std::size_t left, std::size_t right, const std::vector<std::size_t>& start,
                             const std::vector<std::size_t>& adjacent, std::vector<std::size_t>* matching = nullptr,
                             const std::vector<std::size_t>* initial = nullptr) {
  constexpr std::size_t kFree = std::numeric_limits<std::size_t>::max();
  std::vector<std::size_t> match_left(left, kFree), match_right(right, kFree), layer(left), next(left);
  std::vector<std::size_t> queue, path;
  std::size_t matched = 0;
  if (initial)
    for (std::size_t l = 0; l < left; ++l)
      if ((*initial)[l] != kFree) {
        match_left[l] = (*initial)[l];
        match_right[(*initial)[l]] = l;
        ++matched;
      }
  // A greedy pass first: most vertices of a feasible radius match at once.
  for (std::size_t l = 0; l < left; ++l)
    if (match_left[l] == kFree)
      for (std::size_t e = start[l]; e < start[l + 1]; ++e)
        if (match_right[adjacent[e]] == kFree) {
          match_left[l] = adjacent[e];
          match_right[adjacent[e]] = l;
          ++matched;
          break;
        }
  while (matched < left) {
    // Breadth-first layers from the free left vertices.
    queue.clear();
    for (std::size_t l = 0; l < left; ++l) {
      layer[l] = match_left[l] == kFree ? 0 : kFree;
      if (layer[l] == 0) queue.push_back(l);
    }
    bool found = false;
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const std::size_t l = queue[q];
      for (std::size_t e = start[l]; e < start[l + 1]; ++e) {
        const std::size_t owner = match_right[adjacent[e]];
        if (owner == kFree) found = true;
        else if (layer[owner] == kFree) {
          layer[owner] = layer[l] + 1;
          queue.push_back(owner);
        }
      }
    }
    if (!found) break;
    // Depth-first augmentation along the layers, iterative; next[l] is
    // where l's scan resumes, so every edge is tried once per phase.
    for (std::size_t l = 0; l < left; ++l) next[l] = start[l];
    const std::size_t before = matched;
    for (std::size_t root = 0; root < left; ++root) {
      if (match_left[root] != kFree) continue;
      path.assign(1, root);
      while (!path.empty()) {
        const std::size_t l = path.back();
        bool advanced = false;
        for (; next[l] < start[l + 1]; ++next[l]) {
          const std::size_t r = adjacent[next[l]];
          const std::size_t owner = match_right[r];
          if (owner == kFree) {
            // Augment: every vertex on the path takes the right vertex it went down by.
            for (std::size_t k = path.size(); k-- > 0;) {
              const std::size_t pl = path[k];
              const std::size_t pr = k + 1 == path.size() ? r : adjacent[next[pl]];
              match_left[pl] = pr;
              match_right[pr] = pl;
            }
            ++matched;
            path.clear();
            advanced = true;
            break;
          }
          if (layer[owner] == layer[l] + 1) {
            path.push_back(owner);
            advanced = true;
            break;
          }
        }
        if (path.empty()) break;
        if (!advanced) {
          layer[l] = kFree;  // a dead end for this phase
          path.pop_back();
          if (!path.empty()) ++next[path.back()];
        }
      }
    }
    if (matched == before) break;
  }
  if (matching) *matching = std::move(match_left);
  return matched;
}

// The bottleneck problem on the finite points, in sublevel coordinates
// (x, y) = (-b, -d) with GUDHI's formulas for the two kinds of distance (the
// values are the same as in superlevel coordinates, bit for bit).
struct BottleneckGraph {
  std::vector<std::pair<double, double>> a, b;
  std::vector<double> da, db;  // distances to the diagonal

  static double between(const std::pair<double, double>& p, const std::pair<double, double>& q) {
    return std::max(std::abs(p.first - q.first), std::abs(p.second - q.second));
  }
  static double diagonal(const std::pair<double, double>& p) {
    const double mid = (p.first + p.second) / 2;  // the projection GUDHI uses
    return std::max(std::abs(p.first - mid), std::abs(p.second - mid));
  }

  // Is there a matching of cost <= r? A point farther than r from the
  // diagonal must be matched to a point of the other diagram within r; the
  // others may go to the diagonal (the spare diagonal slots pair among
  // themselves). So: does the graph of pairs within r have a matching that
  // covers the points of both sides that must be matched? By the
  // Mendelsohn-Dulmage theorem it does iff one matching covers those of a
  // and another those of b: two maximum matchings, with neighbours from a
  // grid search, never the (n + m)^2 pairs.
  bool feasible(double r, const SortedByX& a_index, const SortedByX& b_index) const {
    return covers(a, da, b, b_index, r, a_partner) && covers(b, db, a, a_index, r, b_partner);
  }

  // Each test starts from the matching of the test before, less its pairs
  // farther than r and its points that need no partner at r: the search
  // tests nearby values, whose matchings differ in few pairs. (Whether a
  // matching covers is the same whichever one is found.)
  static bool covers(const std::vector<std::pair<double, double>>& from, const std::vector<double>& diag,
                     const std::vector<std::pair<double, double>>& to, const SortedByX& to_index, double r,
                     std::vector<std::size_t>& partner) {
    constexpr std::size_t kFree = std::numeric_limits<std::size_t>::max();
    partner.resize(from.size(), kFree);
    std::vector<std::size_t> start{0}, adjacent, rows, initial;
    for (std::size_t i = 0; i < from.size(); ++i) {
      if (diag[i] <= r) {
        partner[i] = kFree;
        continue;
      }
      const auto& q = from[i];
      to_index.square(q.first, q.second, r, [&](std::size_t j, double, double) {
        if (between(q, to[j]) <= r) adjacent.push_back(j);
      });
      if (adjacent.size() == start.back()) return false;  // nothing within r
      start.push_back(adjacent.size());
      rows.push_back(i);
      initial.push_back(partner[i] != kFree && between(q, to[partner[i]]) <= r ? partner[i] : kFree);
    }
    const std::size_t must = rows.size();
    std::vector<std::size_t> match;
    const bool all = maximum_matching(must, to.size(), start, adjacent, &match, &initial) == must;
    for (std::size_t l = 0; l < must; ++l) partner[rows[l]] = match[l];
    return all;
  }

  // The matchings of the last tests, a_partner[i] in b and b_partner[j] in a.
  mutable std::vector<std::size_t> a_partner, b_partner;

  // Every candidate value (a pair distance or a distance to the diagonal) in
  // (lo, hi]; false (and a partial list) as soon as there are more than limit.
  bool candidates(double lo, double hi, std::size_t limit, const SortedByX& b_index,
                  std::vector<double>& out) const {
    out.clear();
    for (double d : da)
      if (d > lo && d <= hi) out.push_back(d);
    for (double d : db)
      if (d > lo && d <= hi) out.push_back(d);
    if (out.size() > limit) return false;
    for (const auto& q : a) {
      bool over = false;
      b_index.square(q.first, q.second, hi, [&](std::size_t j, double, double) {
        const double d = between(q, b[j]);
        if (d > lo && d <= hi) out.push_back(d);
      });
      if (out.size() > limit) over = true;
      if (over) return false;
    }
    return true;
  }
};

// The nearest point of `to` to q in L-infinity, infinite when `to` is empty.
double nearest_distance(const std::pair<double, double>& q, const SortedByX& to_index) {
  std::vector<std::pair<double, std::size_t>> near;
  to_index.nearest(q.first, q.second, 1, near);
  return near.empty() ? kInf : near.front().first;
}

}  // namespace

// The exact bottleneck distance is the smallest candidate value r (0, a pair
// distance or a distance to the diagonal) with a matching of cost <= r. The
// search keeps lo < d* <= hi with lo infeasible and hi feasible, bisects the
// value until (lo, hi] holds few candidates, lists those and bisects the
// list; the answer is a candidate with a matching whose next smaller
// candidate has none, which certifies it. It starts from bounds that are
// themselves candidates: every point must go to the diagonal or to a point
// of the other diagram, so d* >= max over points of min(diagonal, nearest
// neighbour); sending everything to the diagonal costs the largest diagonal
// distance.
Distance bottleneck_distance(const Diagram& a, const Diagram& b, EssentialPolicy essential) {
  double essential_gap = 0;
  if (essential == EssentialPolicy::Match) {
    essential_gap = essential_cost(a, b, 1).second;
    if (std::isinf(essential_gap)) return kInf;
  }
  // Sublevel points (x, y) = (-b, -d) as GUDHI takes them; the L-infinity
  // distance and the distance to the diagonal are unchanged by the sign flip.
  BottleneckGraph g;
  for (const auto& q : finite_points(a, essential)) g.a.emplace_back(-q.birth, -q.death);
  for (const auto& q : finite_points(b, essential)) g.b.emplace_back(-q.birth, -q.death);
  for (const auto& q : g.a) g.da.push_back(BottleneckGraph::diagonal(q));
  for (const auto& q : g.b) g.db.push_back(BottleneckGraph::diagonal(q));
  if (g.a.empty() && g.b.empty()) return essential_gap;
  const SortedByX a_index(g.a), b_index(g.b);

  double lower = 0, upper = 0;
  for (std::size_t i = 0; i < g.a.size(); ++i) {
    upper = std::max(upper, g.da[i]);
    if (g.da[i] > lower) lower = std::max(lower, std::min(g.da[i], nearest_distance(g.a[i], b_index)));
  }
  for (std::size_t j = 0; j < g.b.size(); ++j) {
    upper = std::max(upper, g.db[j]);
    if (g.db[j] > lower) lower = std::max(lower, std::min(g.db[j], nearest_distance(g.b[j], a_index)));
  }
  // The essential classes already cost essential_gap: if the finite points
  // can be matched within it, the answer is essential_gap.
  if (essential_gap >= upper || (essential_gap > lower && g.feasible(essential_gap, a_index, b_index)))
    return essential_gap;
  lower = std::max(lower, essential_gap);  // infeasible if above the bound
  double d = upper;
  if (lower >= upper || g.feasible(lower, a_index, b_index)) {
    d = std::min(lower, upper);
  } else {
    // Walk up from the lower bound in steps of 1.5 first: d* is usually a
    // small multiple of it, and a test at small r is cheap (few neighbours),
    // while one near the upper bound sees most pairs.
    double lo = lower, hi = upper;
    for (double r = lower * 1.5; lower > 0 && r < upper; r *= 1.5) {
      if (g.feasible(r, a_index, b_index)) {
        hi = r;
        break;
      }
      lo = r;
    }
    const std::size_t limit = 4 * (g.a.size() + g.b.size()) + 64;
    std::vector<double> list;
    bool listed = false;
    while (!(listed = g.candidates(lo, hi, limit, b_index, list))) {
      // Geometric steps while the bounds are far apart (distances span
      // decades), halving once they are close.
      const double mid = lo > 0 && hi > 4 * lo ? std::sqrt(lo) * std::sqrt(hi) : lo + (hi - lo) / 2;
      if (!(mid > lo && mid < hi)) break;  // no double between them
      if (g.feasible(mid, a_index, b_index)) hi = mid;
      else lo = mid;
    }
    if (!listed || list.empty()) {
      // (lo, hi] holds no double but hi (many tied candidates), and d* lies in it.
      d = hi;
    } else {
      std::sort(list.begin(), list.end());
      list.erase(std::unique(list.begin(), list.end()), list.end());
      // The largest listed candidate is >= d*, so feasible; find the smallest feasible one.
      std::size_t first = 0, last = list.size() - 1;
      while (first < last) {
        const std::size_t mid = first + (last - first) / 2;
        if (g.feasible(list[mid], a_index, b_index)) last = mid;
        else first = mid + 1;
      }
      d = list[first];
    }
  }
  return std::max(d, essential_gap);
}

namespace {

// A matching of the finite points of cost <= r (r = the bottleneck distance,
// so one exists): a perfect matching of points and diagonal slots as in
// W_p's problem, whose slot-to-slot edges are only those of pairs within r
// (a matched pair (a_i, b_j) frees exactly b_j's slot and a_i's slot).
std::vector<std::size_t> bottleneck_partners(const BottleneckGraph& g, double r, const SortedByX& b_index) {
  const std::size_t n = g.a.size(), m = g.b.size();
  std::vector<std::vector<std::size_t>> near(n);
  std::vector<std::vector<std::size_t>> slot_edges(m);
  for (std::size_t i = 0; i < n; ++i) {
    b_index.square(g.a[i].first, g.a[i].second, r, [&](std::size_t j, double, double) {
      if (BottleneckGraph::between(g.a[i], g.b[j]) <= r) near[i].push_back(j);
    });
    std::sort(near[i].begin(), near[i].end());
    for (auto j : near[i]) slot_edges[j].push_back(m + i);
  }
  // Left: a_0..a_{n-1}, then b's slots; right: b_0..b_{m-1}, then a's slots.
  std::vector<std::size_t> start{0}, adjacent;
  for (std::size_t i = 0; i < n; ++i) {
    adjacent.insert(adjacent.end(), near[i].begin(), near[i].end());
    if (g.da[i] <= r) adjacent.push_back(m + i);
    start.push_back(adjacent.size());
  }
  for (std::size_t j = 0; j < m; ++j) {
    if (g.db[j] <= r) adjacent.push_back(j);
    adjacent.insert(adjacent.end(), slot_edges[j].begin(), slot_edges[j].end());
    start.push_back(adjacent.size());
  }
  std::vector<std::size_t> match;
  if (maximum_matching(n + m, n + m, start, adjacent, &match) != n + m)
    throw Error("internal: no matching of the points within the bottleneck distance");
  std::vector<std::size_t> partner(n, kNoPartner);
  for (std::size_t i = 0; i < n; ++i)
    if (match[i] < m) partner[i] = match[i];
  return partner;
}

}  // namespace

DiagramMatching optimal_matching(const Diagram& a, const Diagram& b, const DistanceOptions& options) {
  DiagramMatching result;
  result.distance = diagram_distance(a, b, options);
  if (std::isinf(result.distance))
    throw InputError("the diagrams have " + std::to_string(a.essential.size()) + " and " +
                     std::to_string(b.essential.size()) +
                     " essential classes: no matching of finite cost keeps them apart from the others");
  const auto x = finite_points(a, options.essential), y = finite_points(b, options.essential);
  std::vector<std::size_t> partner;
  if (options.metric == Metric::Wasserstein) {
    wasserstein_solve(x, y, options.p, &partner);
  } else {
    BottleneckGraph g;
    for (const auto& q : x) g.a.emplace_back(-q.birth, -q.death);
    for (const auto& q : y) g.b.emplace_back(-q.birth, -q.death);
    for (const auto& q : g.a) g.da.push_back(BottleneckGraph::diagonal(q));
    for (const auto& q : g.b) g.db.push_back(BottleneckGraph::diagonal(q));
    const SortedByX b_index(g.b);
    partner = bottleneck_partners(g, result.distance, b_index);
  }
  // x and y are the pairs then (capped) the essential classes: the numbering of the diagrams.
  std::vector<char> b_used(b.size(), 0);
  for (std::size_t i = 0; i < partner.size(); ++i) {
    if (partner[i] == kNoPartner) continue;
    result.matched.emplace_back(i, partner[i]);
    b_used[partner[i]] = 1;
  }
  if (options.essential == EssentialPolicy::Match) {
    // Sorted births, as the distance matched them; ties by position, so reproducible.
    auto by_birth = [](const Diagram& d) {
      std::vector<std::size_t> order(d.essential.size());
      for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
      std::stable_sort(order.begin(), order.end(),
                       [&](std::size_t u, std::size_t v) { return d.essential[u] < d.essential[v]; });
      return order;
    };
    const auto oa = by_birth(a), ob = by_birth(b);
    for (std::size_t k = 0; k < oa.size(); ++k) {
      result.matched.emplace_back(a.pairs.size() + oa[k], b.pairs.size() + ob[k]);
      b_used[b.pairs.size() + ob[k]] = 1;
    }
  }
  std::sort(result.matched.begin(), result.matched.end());
  std::vector<char> a_used(a.size(), 0);
  for (const auto& [i, j] : result.matched) a_used[i] = 1;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!a_used[i]) result.a_to_diagonal.push_back(i);
  for (std::size_t j = 0; j < b.size(); ++j)
    if (!b_used[j]) result.b_to_diagonal.push_back(j);
  return result;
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
