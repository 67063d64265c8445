#include "forcenet/topology/network_stats.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "forcenet/error.hpp"
#include "rattler_rule.hpp"
#include "union_find.hpp"

namespace forcenet::topology {

namespace {

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

void check_threshold(Force t) {
  if (std::isnan(t) || t < 0)
    throw InputError("force thresholds must be non-negative numbers, got " + std::to_string(t));
}

std::uint8_t wall_bit(Wall w) { return static_cast<std::uint8_t>(1u << static_cast<unsigned>(w)); }

// Union-find over the filtration's vertices with the per-cluster totals
// (particles, contacts, walls) kept at each root. A plain union-find rather
// than Boost.Graph's connected_components: lowering the threshold only adds
// edges, so one incremental pass serves a whole grid of thresholds, and the
// totals merge at each union instead of being recounted per threshold.
class ClusterSweep {
public:
  explicit ClusterSweep(const StatsGraph& g)
      : g_(g), forest_(g.graph.vertex_count()), size_(g.graph.vertex_count(), 1),
        contacts_(g.graph.vertex_count(), 0), walls_(g.graph.vertex_count(), 0),
        active_(g.graph.vertex_count(), 0) {
    if (g.walls == WallRule::Any)
      for (const auto& w : g.wall_contacts) walls_[w.vertex] |= wall_bit(w.wall);
  }

  // Adds every edge (and, under WallRule::Threshold, every wall contact) with
  // value > t. Thresholds must come in non-increasing order.
  void lower_to(Force t) {
    const auto& edges = g_.graph.edges;  // sorted by decreasing value
    for (; next_edge_ < edges.size() && edges[next_edge_].value > t; ++next_edge_) {
      const auto& e = edges[next_edge_];
      active_[e.u] = active_[e.v] = 1;
      unite(e.u, e.v);
    }
    if (g_.walls == WallRule::Threshold)
      for (; next_wall_ < g_.wall_contacts.size() && g_.wall_contacts[next_wall_].value > t; ++next_wall_) {
        const auto& w = g_.wall_contacts[next_wall_];
        walls_[find(w.vertex)] |= wall_bit(w.wall);
      }
  }

  // The clusters now, ordered by their smallest particle (vertices are
  // numbered in particle order).
  std::vector<Cluster> collect() {
    std::vector<Cluster> out;
    std::vector<std::uint32_t> slot(forest_.size(), kNone);
    for (std::uint32_t v = 0; v < forest_.size(); ++v) {
      if (!active_[v]) continue;
      const auto r = find(v);
      if (slot[r] != kNone) continue;
      slot[r] = static_cast<std::uint32_t>(out.size());
      Cluster c;
      c.first_particle = g_.graph.vertex_particle[v];
      c.particles = size_[r];
      c.contacts = contacts_[r];
      c.walls = walls_[r];
      out.push_back(c);
    }
    return out;
  }

private:
  std::uint32_t find(std::uint32_t v) { return forest_.find(v); }

  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a == b) {
      ++contacts_[a];
      return;
    }
    if (size_[a] < size_[b]) std::swap(a, b);
    forest_.merge_into(a, b);
    size_[a] += size_[b];
    contacts_[a] += contacts_[b] + 1;
    walls_[a] |= walls_[b];
  }

  const StatsGraph& g_;
  detail::UnionFind forest_;
  std::vector<std::size_t> size_, contacts_;
  std::vector<std::uint8_t> walls_;
  std::vector<unsigned char> active_;
  std::size_t next_edge_ = 0, next_wall_ = 0;
};

void check_finite(std::span<const double> values, const char* what) {
  for (double x : values)
    if (!std::isfinite(x)) throw InputError(std::string(what) + " must be finite numbers");
}

}  // namespace

StatsGraph build_stats_graph(const ContactNetwork& network, const StatsOptions& options) {
  FiltrationOptions f = options.filtration;
  f.max_hom = 0;  // only the 1-skeleton matters; no clique option can make this fail
  StatsGraph s;
  s.graph = build_filtration(network, f);
  s.walls = options.walls;

  // The rattler rule again, because the degrees below need the kept set that
  // build_filtration does not return.
  const auto keep = detail::rattler_keep(network, f.rattlers, s.graph.rattlers_removed, "statistics");

  std::vector<std::uint32_t> kept_index(network.particle_count(), kNone);
  std::uint32_t kept = 0;
  for (std::size_t p = 0; p < keep.size(); ++p)
    if (keep[p]) kept_index[p] = kept++;
  s.kept_degrees.assign(kept, 0);
  s.contact_values.reserve(s.graph.contacts);
  for (std::size_t c = 0; c < network.contact_count(); ++c) {
    const auto i = network.contact_i(c), j = network.contact_j(c);
    if (!keep[i] || !keep[j]) continue;
    ++s.kept_degrees[kept_index[i]];
    ++s.kept_degrees[kept_index[j]];
    s.contact_values.push_back(network.force(c) / s.graph.scale);
  }

  std::vector<std::uint32_t> vertex_of(network.particle_count(), kNone);
  for (std::uint32_t v = 0; v < s.graph.vertex_count(); ++v) vertex_of[s.graph.vertex_particle[v]] = v;
  for (std::size_t c = 0; c < network.wall_contact_count(); ++c) {
    const auto v = vertex_of[network.wall_contact_particle(c)];
    if (v == kNone) continue;  // a rattler, or a particle with no positive-force contact: in no cluster
    s.wall_contacts.push_back({v, network.wall_contact_wall(c), network.wall_contact_force(c) / s.graph.scale});
  }
  std::sort(s.wall_contacts.begin(), s.wall_contacts.end(), [](const StatsWallContact& a, const StatsWallContact& b) {
    if (a.value != b.value) return a.value > b.value;
    if (a.vertex != b.vertex) return a.vertex < b.vertex;
    return a.wall < b.wall;
  });
  return s;
}

ContactNumber contact_number(const StatsGraph& g, std::optional<Force> threshold) {
  ContactNumber z;
  z.particles = g.kept_degrees.size();
  double sum = 0, sum2 = 0;
  if (!threshold) {
    for (auto k : g.kept_degrees) {
      sum += k;
      sum2 += static_cast<double>(k) * k;
    }
  } else {
    check_threshold(*threshold);
    std::vector<std::uint32_t> degree(g.graph.vertex_count(), 0);
    for (const auto& e : g.graph.edges) {
      if (!(e.value > *threshold)) break;  // sorted by decreasing value
      ++degree[e.u];
      ++degree[e.v];
    }
    for (auto k : degree) {
      sum += k;
      sum2 += static_cast<double>(k) * k;
    }
  }
  z.contacts = static_cast<std::size_t>(sum / 2);
  if (z.particles == 0) return z;
  const auto n = static_cast<double>(z.particles);
  z.z = sum / n;
  z.k2 = sum2 / n;
  if (z.k2 > z.z) z.phi_c = z.z / (z.k2 - z.z);
  return z;
}

std::uint8_t Cluster::spanning_axes() const noexcept {
  std::uint8_t axes = 0;
  for (unsigned a = 0; a < 3; ++a)
    if (((walls >> (2 * a)) & 3u) == 3u) axes = static_cast<std::uint8_t>(axes | (1u << a));
  return axes;
}

std::vector<Cluster> clusters(const StatsGraph& g, Force threshold) {
  check_threshold(threshold);
  ClusterSweep sweep(g);
  sweep.lower_to(threshold);
  return sweep.collect();
}

ClusterSummary summarize_clusters(std::span<const Cluster> clusters, std::size_t particles, Force threshold) {
  ClusterSummary s;
  s.threshold = threshold;
  s.particles = particles;
  s.clusters = clusters.size();
  double finite_sum = 0, finite_sum2 = 0, shape_sum = 0;
  for (const auto& c : clusters) {
    s.particles_in_clusters += c.particles;
    s.contacts_in_clusters += c.contacts;
    s.largest_cluster = std::max(s.largest_cluster, c.particles);
    shape_sum += c.shape();
    if (const auto axes = c.spanning_axes()) {
      ++s.percolating_clusters;
      s.percolating_axes = static_cast<std::uint8_t>(s.percolating_axes | axes);
      s.percolating_particles += c.particles;
    } else {
      ++s.finite_clusters;
      const auto size = static_cast<double>(c.particles);
      finite_sum += size;
      finite_sum2 += size * size;
    }
  }
  if (s.finite_clusters) {
    s.mean_size = finite_sum2 / finite_sum;
    s.plain_mean_size = finite_sum / static_cast<double>(s.finite_clusters);
  }
  if (s.clusters) {
    s.shape = static_cast<double>(s.contacts_in_clusters) / static_cast<double>(s.particles_in_clusters);
    s.shape_cluster_mean = shape_sum / static_cast<double>(s.clusters);
  }
  return s;
}

std::vector<ClusterSummary> cluster_summaries(const StatsGraph& g, std::span<const Force> thresholds) {
  for (Force t : thresholds) check_threshold(t);
  std::vector<std::size_t> order(thresholds.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return thresholds[a] > thresholds[b]; });
  std::vector<ClusterSummary> out(thresholds.size());
  ClusterSweep sweep(g);
  for (std::size_t k : order) {
    sweep.lower_to(thresholds[k]);
    const auto list = sweep.collect();
    out[k] = summarize_clusters(list, g.graph.particles, thresholds[k]);
  }
  return out;
}

std::string axes_name(std::uint8_t axes) {
  std::string name;
  for (unsigned a = 0; a < 3; ++a)
    if (axes & (1u << a)) name += static_cast<char>('x' + a);
  return name.empty() ? "none" : name;
}

double ensemble_shape_parameter(std::span<const double> per_realization) {
  if (per_realization.empty()) throw InputError("S_p over realizations needs at least one value");
  check_finite(per_realization, "shape parameters");
  std::size_t zeros = 0;
  double sum = 0;
  for (double x : per_realization) {
    if (x == 0) ++zeros;
    sum += x;
  }
  if (2 * zeros >= per_realization.size()) return 0;
  return sum / static_cast<double>(per_realization.size() - zeros);
}

Histogram histogram(std::span<const double> values, const HistogramOptions& options) {
  if (options.bins == 0) throw InputError("a histogram needs at least one bin");
  if (options.bins > 10'000'000) throw InputError("a histogram of more than 10^7 bins");
  check_finite(values, "histogram values");
  const double lo = options.lo.value_or(0.0);
  double hi = 0;
  if (options.hi) {
    hi = *options.hi;
  } else {
    hi = values.empty() ? 0.0 : *std::max_element(values.begin(), values.end());
    if (hi == 0 && lo == 0) hi = 1;  // every value 0, or none: one unit wide
  }
  if (!std::isfinite(lo) || !std::isfinite(hi)) throw InputError("histogram range must be finite");
  if (!(lo < hi))
    throw InputError("histogram range [" + std::to_string(lo) + ", " + std::to_string(hi) + "] is empty");

  Histogram h;
  const std::size_t n = options.bins;
  const double width = (hi - lo) / static_cast<double>(n);
  h.edges.resize(n + 1);
  for (std::size_t k = 0; k < n; ++k) h.edges[k] = lo + static_cast<double>(k) * width;
  h.edges[n] = hi;
  h.counts.assign(n, 0);
  h.total = values.size();
  for (double x : values) {
    if (x < lo) {
      ++h.below;
      continue;
    }
    if (x > hi) {
      ++h.above;
      continue;
    }
    auto k = std::min(static_cast<std::size_t>((x - lo) / width), n - 1);
    // The division may round across an edge; the printed edges decide.
    while (k > 0 && x < h.edges[k]) --k;
    while (k + 1 < n && x >= h.edges[k + 1]) ++k;
    ++h.counts[k];
  }
  h.density.assign(n, 0.0);
  if (h.total)
    for (std::size_t k = 0; k < n; ++k)
      h.density[k] = static_cast<double>(h.counts[k]) /
                     (static_cast<double>(h.total) * (h.edges[k + 1] - h.edges[k]));
  return h;
}

Histogram force_pdf(const StatsGraph& g, const HistogramOptions& options) {
  return histogram(g.contact_values, options);
}

namespace {

struct LinearFit {
  double sse, base, amplitude;
};

// For a fixed centre and width the model is linear in (base, amplitude):
// solve that exactly, with amplitude >= 0 (a rising Z).
LinearFit fit_linear(std::span<const double> rho, std::span<const double> z, double centre, double width) {
  const auto n = static_cast<double>(rho.size());
  double st = 0, stt = 0, sz = 0, stz = 0;
  for (std::size_t k = 0; k < rho.size(); ++k) {
    const double t = std::tanh((rho[k] - centre) / width);
    st += t;
    stt += t * t;
    sz += z[k];
    stz += t * z[k];
  }
  const double det = n * stt - st * st;
  double amplitude = det > 1e-12 * n * n ? (n * stz - st * sz) / det : 0.0;
  double base = 0;
  if (amplitude > 0) {
    base = (sz - amplitude * st) / n;
  } else {
    amplitude = 0;
    base = sz / n;
  }
  double sse = 0;
  for (std::size_t k = 0; k < rho.size(); ++k) {
    const double r = z[k] - base - amplitude * std::tanh((rho[k] - centre) / width);
    sse += r * r;
  }
  return {sse, base, amplitude};
}

}  // namespace

JammingFit fit_jamming(std::span<const double> rho, std::span<const double> z) {
  if (rho.size() != z.size()) throw InputError("rho and Z series have different lengths");
  if (rho.size() < 5) throw InputError("the jamming fit needs at least 5 (rho, Z) points");
  check_finite(rho, "packing fractions");
  check_finite(z, "contact numbers");
  std::vector<double> distinct(rho.begin(), rho.end());
  std::sort(distinct.begin(), distinct.end());
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  if (distinct.size() < 4) throw InputError("the jamming fit needs at least 4 distinct packing fractions");
  std::vector<double> gaps;
  for (std::size_t k = 1; k < distinct.size(); ++k) gaps.push_back(distinct[k] - distinct[k - 1]);
  std::nth_element(gaps.begin(), gaps.begin() + static_cast<std::ptrdiff_t>(gaps.size() / 2), gaps.end());
  const double lo = distinct.front(), hi = distinct.back();
  // The width may not shrink below half the typical spacing: a narrower tanh
  // is a step, which puts the centre anywhere between two points.
  const double log_w_min = std::log(gaps[gaps.size() / 2] / 2), log_w_max = std::log(hi - lo);

  double best_centre = lo, best_log_w = log_w_max;
  double best_sse = std::numeric_limits<double>::infinity();
  auto search = [&](double c_lo, double c_hi, double w_lo, double w_hi, int steps) {
    for (int i = 0; i <= steps; ++i)
      for (int j = 0; j <= steps; ++j) {
        const double c = c_lo + (c_hi - c_lo) * i / steps;
        const double lw = w_lo + (w_hi - w_lo) * j / steps;
        const double sse = fit_linear(rho, z, c, std::exp(lw)).sse;
        if (sse < best_sse) {
          best_sse = sse;
          best_centre = c;
          best_log_w = lw;
        }
      }
  };
  // A coarse grid over the whole box, then grids shrinking around the best point.
  search(lo, hi, log_w_min, log_w_max, 120);
  double c_span = (hi - lo) / 60, w_span = (log_w_max - log_w_min) / 60;
  for (int round = 0; round < 12; ++round) {
    const double c = best_centre, w = best_log_w;
    search(std::max(lo, c - c_span), std::min(hi, c + c_span), std::max(log_w_min, w - w_span),
           std::min(log_w_max, w + w_span), 10);
    c_span *= 0.4;
    w_span *= 0.4;
  }

  JammingFit fit;
  fit.rho_j = best_centre;
  fit.width = std::exp(best_log_w);
  const auto lin = fit_linear(rho, z, fit.rho_j, fit.width);
  if (!(lin.amplitude > 0)) throw InputError("Z(rho) does not rise: no jamming inflection to fit");
  fit.base = lin.base;
  fit.amplitude = lin.amplitude;
  fit.rms_residual = std::sqrt(lin.sse / static_cast<double>(rho.size()));
  std::size_t below = 0, above = 0;
  for (double r : rho) {
    if (r < fit.rho_j) ++below;
    if (r > fit.rho_j) ++above;
  }
  fit.bracketed = below >= 2 && above >= 2;
  return fit;
}

double steepest_rise(std::span<const double> rho, std::span<const double> value) {
  if (rho.size() != value.size()) throw InputError("rho and value series have different lengths");
  if (rho.size() < 3) throw InputError("the steepest rise needs at least 3 points");
  check_finite(rho, "packing fractions");
  check_finite(value, "values");
  std::vector<double> mid, slope;
  for (std::size_t k = 0; k + 1 < rho.size(); ++k) {
    if (!(rho[k + 1] > rho[k])) throw InputError("the steepest rise needs strictly increasing packing fractions");
    mid.push_back(0.5 * (rho[k] + rho[k + 1]));
    slope.push_back((value[k + 1] - value[k]) / (rho[k + 1] - rho[k]));
  }
  const std::size_t k = static_cast<std::size_t>(std::max_element(slope.begin(), slope.end()) - slope.begin());
  if (!(slope[k] > 0)) throw InputError("the series does not rise: no inflection point");
  if (k == 0 || k + 1 == slope.size()) return mid[k];
  // Vertex of the parabola through (mid[k-1], slope[k-1]), (mid[k], slope[k]), (mid[k+1], slope[k+1]).
  const double x0 = mid[k - 1], x1 = mid[k], x2 = mid[k + 1];
  const double y0 = slope[k - 1], y1 = slope[k], y2 = slope[k + 1];
  const double d01 = (y1 - y0) / (x1 - x0), d12 = (y2 - y1) / (x2 - x1);
  const double curvature = (d12 - d01) / (x2 - x0);
  if (!(curvature < 0)) return x1;
  const double vertex = 0.5 * (x0 + x1) - d01 / (2 * curvature);
  return std::clamp(vertex, x0, x2);
}

PercolationOnset percolation_onset(std::span<const double> rho, std::span<const double> percolating_fraction) {
  if (rho.size() != percolating_fraction.size())
    throw InputError("rho and N_per/N series have different lengths");
  check_finite(rho, "packing fractions");
  check_finite(percolating_fraction, "percolating fractions");
  std::vector<std::size_t> order(rho.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return rho[a] < rho[b]; });
  PercolationOnset onset;
  for (std::size_t k : order)
    if (percolating_fraction[k] > 0) {
      onset.first = rho[k];
      break;
    }
  // The last point that does not percolate; stable is the next larger rho.
  std::optional<double> last_failure;
  for (std::size_t k : order)
    if (!(percolating_fraction[k] > 0)) last_failure = rho[k];
  for (std::size_t k : order)
    if (!last_failure || rho[k] > *last_failure) {
      onset.stable = rho[k];
      break;
    }
  return onset;
}

NetworkStatistics network_statistics(const ContactNetwork& network, const StatsOptions& options,
                                     std::span<const Force> thresholds) {
  const auto g = build_stats_graph(network, options);
  return {contact_number(g), cluster_summaries(g, thresholds)};
}

SnapshotStatistics snapshot_statistics(const Snapshot& snapshot, const StatsOptions& options,
                                       std::span<const Force> thresholds) {
  return {snapshot.label, snapshot.step, snapshot.time, snapshot.packing_fraction, snapshot.realization,
          network_statistics(snapshot.network, options, thresholds)};
}

std::vector<SnapshotStatistics> run_statistics(SnapshotSource& source, const StatsOptions& options,
                                               std::span<const Force> thresholds) {
  std::vector<SnapshotStatistics> out;
  while (auto snapshot = source.next()) out.push_back(snapshot_statistics(*snapshot, options, thresholds));
  return out;
}

}  // namespace forcenet::topology
