// Network statistics of the paper (Kovalcinova, Taranto, Kondic, Secs. III-V):
// contact number and its second moment, phi_c, force clusters above a
// threshold, the percolating cluster, the mean size of the other clusters, the
// shape parameter S_p, the force PDF, and the two transitions read off a
// series of snapshots (rho_J from Z(rho), rho_p from percolation).
//
// A contact, a rattler, a normalised force and a threshold mean exactly what
// they mean for the filtration (docs/conventions.md): the statistics are built
// on build_filtration(), so the clusters at F_th are the components of K(F_th)
// and their number is B0(F_th). Definitions and formulas: docs/statistics.md.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "forcenet/topology/contact_network.hpp"
#include "forcenet/topology/filtration.hpp"
#include "forcenet/topology/snapshot.hpp"
#include "forcenet/topology/types.hpp"

namespace forcenet::topology {

// Which wall contacts connect a cluster to a wall at threshold t.
enum class WallRule {
  Threshold,  // a wall contact counts when its normalised force is > t, like a contact
  Any         // every wall contact of a kept particle counts, whatever its force
};

struct StatsOptions {
  // normalize, rattlers and dim are used as the filtration uses them; the
  // clique and homology options do not matter here and are ignored.
  FiltrationOptions filtration;
  WallRule walls = WallRule::Threshold;
};

struct StatsWallContact {
  std::uint32_t vertex;  // vertex of the filtration graph
  Wall wall;
  Force value;  // normalised force (by the same scale as the contacts)
};

// A network prepared once for statistics at many thresholds.
struct StatsGraph {
  FilteredGraph graph;  // the filtration's weighted graph: vertices, edges > 0, scale
  WallRule walls = WallRule::Threshold;
  // Wall contacts of the particles that are vertices, by decreasing value.
  std::vector<StatsWallContact> wall_contacts;
  // Normalised force of every particle-particle contact among kept
  // particles, zero-force contacts included (the sample of the force PDF).
  std::vector<Force> contact_values;
  // Number of particle-particle contacts among kept particles, per kept particle.
  std::vector<std::uint32_t> kept_degrees;
};

// Throws InputError for what build_filtration rejects (duplicate contacts, bad dim).
StatsGraph build_stats_graph(const ContactNetwork& network, const StatsOptions& options = {});

// --- contact number ------------------------------------------------------

// Moments of the degree k of the kept (non-rattler) particles. Only
// particle-particle contacts count in k; wall contacts count only for the
// rattler rule.
struct ContactNumber {
  std::size_t particles = 0;  // kept particles the moments average over
  std::size_t contacts = 0;   // contacts counted
  double z = 0;               // <k> = 2 contacts / particles
  double k2 = 0;              // <k^2>
  // <k> / (<k^2> - <k>); NaN when <k^2> = <k> (every k is 0 or 1) or no particle.
  double phi_c = std::numeric_limits<double>::quiet_NaN();

  // z and k2 are means over the kept particles: without one they stay 0 but
  // are undefined, and a table leaves them empty.
  bool has_particles() const noexcept { return particles != 0; }
  std::optional<double> z_if_defined() const { return has_particles() ? std::optional(z) : std::nullopt; }
  std::optional<double> k2_if_defined() const { return has_particles() ? std::optional(k2) : std::nullopt; }
  std::optional<double> phi_c_if_defined() const { return phi_c == phi_c ? std::optional(phi_c) : std::nullopt; }
};

// threshold empty: every contact (zero-force ones too): the contact number Z.
// threshold t: only contacts with normalised force > t; the average is still
// over every kept particle (those left with no contact have k = 0).
// Throws InputError for a negative or NaN threshold.
ContactNumber contact_number(const StatsGraph& g, std::optional<Force> threshold = std::nullopt);

// --- clusters --------------------------------------------------------------

// A connected component of the contacts with normalised force > t.
struct Cluster {
  ParticleIndex first_particle = 0;  // its smallest particle index in the network
  std::size_t particles = 0;         // s: particles in it
  std::size_t contacts = 0;          // e: its contacts with force > t
  std::uint8_t walls = 0;            // bit w set: touches Wall(w) (see WallRule)

  // Bit a set: touches both walls of axis a (0 = x, 1 = y, 2 = z).
  std::uint8_t spanning_axes() const noexcept;
  bool percolating() const noexcept { return spanning_axes() != 0; }
  // The cluster's shape parameter e / s.
  double shape() const noexcept { return static_cast<double>(contacts) / static_cast<double>(particles); }
};

// Clusters at one threshold, ordered by first_particle.
std::vector<Cluster> clusters(const StatsGraph& g, Force threshold);

struct ClusterSummary {
  Force threshold = 0;
  std::size_t particles = 0;              // N, the particles of the input network
  std::size_t clusters = 0;               // every cluster, percolating or not (= B0)
  std::size_t particles_in_clusters = 0;  // sum of s
  std::size_t contacts_in_clusters = 0;   // sum of e = contacts with force > t
  std::size_t largest_cluster = 0;        // max s (0 if no cluster)

  std::size_t percolating_clusters = 0;
  std::uint8_t percolating_axes = 0;      // union of their spanning axes
  std::size_t percolating_particles = 0;  // N_per: particles in percolating clusters

  // Non-percolating clusters only; sizes in particles (divide by N for <S>/N).
  std::size_t finite_clusters = 0;
  double mean_size = 0;        // sum s^2 / sum s (percolation theory), 0 if none
  double plain_mean_size = 0;  // sum s / count, 0 if none

  // Every cluster, percolating ones included; 0 if there is no cluster.
  double shape = 0;             // sum e / sum s: the snapshot's S_p bar
  double shape_cluster_mean = 0;  // mean over clusters of e / s

  // Whether a field is defined, for tables that leave an undefined one empty
  // rather than write the 0 stored above (docs/statistics.md):
  // N_per/N needs N > 0 (with N > 0 and no percolating cluster it is a real 0);
  // mean_size and plain_mean_size are means over the non-percolating clusters;
  // shape and shape_cluster_mean are ratios over every cluster. The paper's
  // S_p over realizations (ensemble_shape_parameter) still reads the stored 0
  // of a realization without clusters as S_p = 0.
  bool has_particles() const noexcept { return particles != 0; }
  bool has_finite_clusters() const noexcept { return finite_clusters != 0; }
  bool has_clusters() const noexcept { return clusters != 0; }
  std::optional<double> percolating_fraction_if_defined() const {
    return has_particles() ? std::optional(percolating_fraction()) : std::nullopt;
  }
  std::optional<double> mean_size_fraction_if_defined() const {
    return has_finite_clusters() ? std::optional(mean_size_fraction()) : std::nullopt;
  }
  std::optional<double> plain_mean_size_fraction_if_defined() const {
    return has_finite_clusters() ? std::optional(plain_mean_size_fraction()) : std::nullopt;
  }
  std::optional<double> shape_if_defined() const { return has_clusters() ? std::optional(shape) : std::nullopt; }
  std::optional<double> shape_cluster_mean_if_defined() const {
    return has_clusters() ? std::optional(shape_cluster_mean) : std::nullopt;
  }

  double percolating_fraction() const noexcept { return per_particle(percolating_particles); }
  double mean_size_fraction() const noexcept { return per_particle(mean_size); }
  double plain_mean_size_fraction() const noexcept { return per_particle(plain_mean_size); }

private:
  double per_particle(double x) const noexcept { return particles ? x / static_cast<double>(particles) : 0.0; }
  double per_particle(std::size_t x) const noexcept { return per_particle(static_cast<double>(x)); }
};

// The summary of a list of clusters (N = particles of the input network).
ClusterSummary summarize_clusters(std::span<const Cluster> clusters, std::size_t particles, Force threshold);

// One summary per threshold, in the order given. One sweep from the largest
// threshold down, so a whole grid costs about one pass over the edges plus
// one pass over the vertices per threshold. Throws InputError for a negative
// or NaN threshold.
std::vector<ClusterSummary> cluster_summaries(const StatsGraph& g, std::span<const Force> thresholds);

// "x", "xy", "xyz", ... or "none".
std::string axes_name(std::uint8_t axes);

// The paper's S_p over realizations (Sec. V C): 0 when at least half of the
// per-realization values are 0, else the mean of the non-zero ones.
// Throws InputError for an empty list.
double ensemble_shape_parameter(std::span<const double> per_realization);

// --- S_p by convention ----------------------------------------------------

// The snapshot's S_p bar (sum e / sum s over its clusters) under the readings
// of "clusters without rattlers" that a reader of the paper could mean
// (docs/statistics.md, "S_p by convention"). Every reading uses the scale of
// the statistics graph (forces / <F> of the contacts the single-pass rule
// keeps), so a threshold means the same force in all of them; a value is 0
// when the reading leaves no cluster, as ClusterSummary::shape stores it.
struct ShapeConventions {
  Force threshold = 0;
  // The clusters of the statistics graph: its rattler rule (by default
  // particles with fewer than 2 contacts, wall contacts counting, dropped
  // once on the input network). Equals ClusterSummary::shape at F_th.
  double single = 0;
  // The rule repeated until every kept particle has at least 2 contacts
  // with kept particles or walls, so dangling chains peel off whole. This
  // and the next reading apply whatever the graph's RattlerPolicy.
  double iterated = 0;
  // The rule at the threshold itself: a particle is dropped when fewer than
  // 2 of its contacts exceed F_th (its wall contacts counting as the
  // graph's WallRule counts them), once, whatever it has below F_th.
  double per_threshold = 0;
  // single, leaving out the clusters of two particles.
  double without_pairs = 0;
};

// One entry per threshold, in the order given. The network must be the one g
// was built from. Throws InputError for a negative or NaN threshold, or a
// network of another size than g's.
std::vector<ShapeConventions> shape_conventions(const ContactNetwork& network, const StatsGraph& g,
                                                std::span<const Force> thresholds);

// --- force PDF ---------------------------------------------------------------

struct HistogramOptions {
  std::size_t bins = 50;
  // The range [lo, hi] cut into equal bins; default lo = 0, hi = the largest
  // value (1 if that is 0).
  std::optional<double> lo, hi;
};

struct Histogram {
  std::vector<double> edges;        // bins + 1 increasing edges; bin k is [edges[k], edges[k+1])
  std::vector<std::size_t> counts;  // the last bin also holds the values equal to hi
  std::vector<double> density;      // counts / (total * width): integrates to in-range / total
  std::size_t total = 0;            // every value, in range or not
  std::size_t below = 0, above = 0; // values outside [lo, hi]

  // Without any value the density has no denominator: it is stored as 0 but
  // undefined (a table leaves it empty). With values, a bin that holds none of
  // them has a real density 0, even when every value is out of range.
  bool has_values() const noexcept { return total != 0; }
  std::optional<double> density_if_defined(std::size_t bin) const {
    return has_values() ? std::optional(density[bin]) : std::nullopt;
  }
};

// Throws InputError for bins == 0, lo >= hi or a non-finite edge or value; no
// value at all gives zero counts and an undefined density (has_values()).
Histogram histogram(std::span<const double> values, const HistogramOptions& options = {});
// The PDF of the normalised contact forces (StatsGraph::contact_values).
Histogram force_pdf(const StatsGraph& g, const HistogramOptions& options = {});

// --- transitions over a series of snapshots -------------------------------------

// Least-squares fit of Z(rho) = base + amplitude * tanh((rho - rho_j) / width),
// whose inflection point is rho_j. See docs/statistics.md for the search.
struct JammingFit {
  double rho_j = 0;
  double width = 0;
  double base = 0;
  double amplitude = 0;    // > 0: Z rises through rho_j
  double rms_residual = 0;
  bool bracketed = false;  // at least two points on each side of rho_j
};

// rho and z are the same length (>= 5, at least 4 distinct rho; repeated rho
// from several realizations are fine, in any order). Throws InputError for
// too few points, non-finite values, or a Z(rho) that does not rise.
JammingFit fit_jamming(std::span<const double> rho, std::span<const double> z);

// The inflection point of a rising curve sampled at increasing rho (e.g. the
// stage means of a contact number): the midpoint of the steepest secant
// between consecutive samples, refined by the vertex of the parabola through
// that secant slope and its two neighbours (when both exist and the parabola
// has a maximum), kept within the neighbours' midpoints. Model-free, so it is
// not pulled by a curve that keeps rising after the jump (as Z does, roughly
// as a square root of rho - rho_J), which biases a symmetric tanh fit upward.
// rho must increase strictly; throws InputError for fewer than 3 points,
// different lengths, non-finite values or no rise at all.
double steepest_rise(std::span<const double> rho, std::span<const double> value);

struct PercolationOnset {
  std::optional<double> first;   // rho_p: the smallest rho with a percolating cluster
  std::optional<double> stable;  // the smallest rho from which every larger rho percolates
};

// percolating_fraction[k] is N_per/N at rho[k] (at F_th = 0 for the paper's
// rho_p); > 0 means a percolating cluster. Any order; throws InputError for
// different lengths or non-finite values.
PercolationOnset percolation_onset(std::span<const double> rho, std::span<const double> percolating_fraction);

// --- everything for one network ----------------------------------------------

struct NetworkStatistics {
  ContactNumber contact_number;          // Z over every contact
  std::vector<ClusterSummary> clusters;  // one per threshold
};

NetworkStatistics network_statistics(const ContactNetwork& network, const StatsOptions& options,
                                     std::span<const Force> thresholds);

// --- a run: one entry per snapshot -----------------------------------------------

// A snapshot's statistics with what is known about when and where it was
// taken: the rows of a per-snapshot table are its (snapshot, threshold) pairs.
struct SnapshotStatistics {
  std::string label;
  std::optional<std::int64_t> step;
  std::optional<double> time;
  std::optional<double> packing_fraction;
  std::optional<int> realization;
  NetworkStatistics stats;
};

SnapshotStatistics snapshot_statistics(const Snapshot& snapshot, const StatsOptions& options,
                                       std::span<const Force> thresholds);
// Every snapshot of a source, in the order it yields them.
std::vector<SnapshotStatistics> run_statistics(SnapshotSource& source, const StatsOptions& options,
                                               std::span<const Force> thresholds);

}  // namespace forcenet::topology
