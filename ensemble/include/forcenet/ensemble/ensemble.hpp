// Ensembles of force networks: the measures of one snapshot at a threshold
// grid, and their averages over realizations grouped by protocol stage, as
// the tables of docs/ensembles.md.
//
// Two steps, both pure and deterministic:
//   1. measure_snapshot(network, options) -> SnapshotMeasures: everything the
//      tables need from one network (Z, k2, phi_c, Betti numbers from the
//      diagrams at every F_th, the 2-skeleton's B2 in 3D, total persistence,
//      bins, cluster statistics and percolation, the force PDF on fixed bins).
//      The caller tags it with (realization, stage) and what the network file
//      does not know (rho, target rho, wall pressure, force unit, seconds).
//   2. aggregate_ensemble(measures, options) -> EnsembleResult: means and
//      standard errors over realizations per stage, with the paper's rules
//      (N_per/N only where >= half percolate, the S_p rule, the <F> cap), the
//      jamming fit and the percolation onset. ensemble_tables() turns it into
//      the CSV tables, write_ensemble_tables() writes them (atomically).
//
// Nothing here knows about the DEM: measures of R realizations of LAMMPS
// snapshots aggregate the same way as compress-demo's.
//
// Link target: forcenet::ensemble, a library above forcenet::topology (the
// measures) and forcenet::io (the tables are io::CsvTable, written through
// io's atomic writer), so that topology itself knows no file format.
#pragma once

#include <array>
#include <cstddef>
#include <filesystem>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "forcenet/io/csv_table.hpp"
#include "forcenet/topology/contact_network.hpp"
#include "forcenet/topology/diagram.hpp"
#include "forcenet/topology/filtration.hpp"
#include "forcenet/topology/measures.hpp"
#include "forcenet/topology/network_stats.hpp"
#include "forcenet/topology/snapshot.hpp"

namespace forcenet::ensemble {

inline constexpr double kUndefined = std::numeric_limits<double>::quiet_NaN();

struct PdfBins {
  std::size_t bins = 60;  // equal bins over [0, max] of F / <F>
  double max = 6.0;
  friend bool operator==(const PdfBins&, const PdfBins&) = default;
};

struct MeasureOptions {
  // The paper's choices by default: forces / mean, rattlers removed, cliques
  // filled, homology up to dim - 1.
  topology::FiltrationOptions filtration;
  topology::WallRule walls = topology::WallRule::Threshold;
  // The F_th grid of thresholds.csv (default 0:3:0.1).
  std::vector<Force> thresholds = topology::threshold_grid(0, 3, 0.1);
  topology::BinEdges bins;
  PdfBins pdf;
  // 3D: also the persistence of the 2-skeleton (tetrahedra hollow) for B2_skel, TP2_skel.
  bool skeleton = true;
  std::string backend;  // empty: default_backend_name()
};

// One threshold of one snapshot.
struct ThresholdMeasures {
  Force threshold = 0;
  std::array<std::size_t, 3> betti{0, 0, 0};  // of K(F_th), from the diagrams (B2 = 0 in 2D)
  std::size_t clusters = 0;                   // from the cluster sweep (equals betti[0])
  double mean_size_N = 0;                     // <S>/N, sum s^2 / sum s over non-percolating clusters
  double plain_mean_size_N = 0;               // plain mean size of non-percolating clusters / N
  bool percolating = false;
  double nper_N = 0;                          // N_per / N (0 if none percolates)
  double shape = 0;                           // the snapshot's S_p bar: sum e / sum s over every cluster
  // The same under the other readings of the rattler rule
  // (topology::ShapeConventions): iterated removal, removal at F_th, and
  // without two-particle clusters.
  double shape_iterated = 0, shape_per_threshold = 0, shape_without_pairs = 0;
};

struct SnapshotMeasures {
  // --- tags the caller sets (measure_snapshot leaves them as they are) ---
  int realization = 0;
  int stage = 0;                     // rows of the tables are grouped by it
  double rho = kUndefined;           // measured packing fraction
  double target_rho = kUndefined;
  double pressure = kUndefined;      // wall pressure, simulation units
  double force_unit_si = kUndefined; // newtons per force unit of the network (mean_force_si = mean_force * this)
  double seconds = 0;                // compute time that went into this snapshot (simulation + analysis)

  // --- what measure_snapshot computes ---
  int dim = 2;
  std::size_t particles = 0;   // N, rattlers included
  std::size_t rattlers = 0;    // removed as rattlers
  std::size_t contacts = 0;    // particle-particle contacts of the input network
  double mean_force = 0;       // <F>: mean raw particle-particle force, every contact (0 if none)
  double z = 0, k2 = 0;        // moments of the degree of non-rattlers
  // 2 contacts / N over every particle (rattlers included, zero-force contacts
  // counted): defined at every stage, so rho_J is fitted to it (docs/ensembles.md).
  double z_all = 0;
  double phi_c = kUndefined;   // NaN where <k2> = <k>
  std::array<std::size_t, 3> betti0{0, 0, 0};  // Betti numbers at F_th = 0
  std::array<double, 3> total_persistence{0, 0, 0};
  std::optional<std::size_t> b2_skeleton;      // 3D with options.skeleton
  std::optional<double> tp2_skeleton;
  topology::PersistenceBins bins;              // H0 bins
  ThresholdMeasures at_zero;                   // clusters and percolation at F_th = 0
  std::vector<ThresholdMeasures> thresholds;   // one per options.thresholds, same order
  // density of F/<F> on options.pdf (NaN everywhere when there is no contact)
  std::vector<double> pdf_density;
  double pdf_above_share = kUndefined;         // share of contact forces above pdf.max
  PdfBins pdf;
  topology::Diagram h0;                        // the H0 diagram (for diagram_example.csv)
};

// Throws InputError for a network without particles, or what the filtration rejects.
SnapshotMeasures measure_snapshot(const topology::ContactNetwork& network, const MeasureOptions& options = {});

// One realization from a source (a LAMMPS dump, a directory of contact
// files, ...): the k-th snapshot it yields becomes stage k (1-based), its
// packing fraction rho; realization is the snapshot's own if it has one, else
// the argument. The other tags stay to be set by the caller.
std::vector<SnapshotMeasures> measure_source(topology::SnapshotSource& source, int realization,
                                             const MeasureOptions& options = {});

// --- aggregation -------------------------------------------------------------

// Mean and standard error (sample sd / sqrt(n)) over the defined (non-NaN)
// values; mean empty when there is none, se empty when fewer than two.
struct MeanSe {
  std::optional<double> mean, se;
  std::size_t n = 0;
};
MeanSe mean_se(std::span<const double> values);

struct EnsembleOptions {
  // Stages whose mean <F> in newtons exceeds this get in_range = 0
  // (every measure needs force_unit_si then). Empty: no cap.
  std::optional<double> mean_force_cap_si;
  // Describes the system in transitions.csv.
  std::string preset, law;
  // Wall time of the whole command, for transitions.csv (empty: not known).
  std::optional<double> wall_seconds;
};

struct StageRow {
  int stage = 0;
  std::size_t realizations = 0;
  std::optional<double> target_rho;
  MeanSe rho, z, z_all, k2, phi_c, mean_force, mean_force_si, pressure, rattler_fraction;
  std::array<MeanSe, 3> betti_N, tp_N;  // at F_th = 0; [2] undefined in 2D
  MeanSe b2_skel_N, tp2_skel_N;
  std::array<MeanSe, 4> bins_N;         // rough, weak, medium, strong
  double percolating_share = 0;
  MeanSe nper_N;                        // over percolating realizations; empty when share < 0.5
  MeanSe pdf_above_share;
  bool in_range = true;
};

struct ThresholdRow {
  int stage = 0;
  std::optional<double> rho;
  Force threshold = 0;
  std::array<MeanSe, 3> betti_N;
  MeanSe mean_size_N, plain_mean_size_N;
  double percolating_share = 0;
  MeanSe nper_N;              // over percolating realizations; empty when share < 0.5
  double nper_all_N = 0;      // over every realization
  double sp = 0;              // the paper's S_p rule
  std::optional<double> sp_se;
  std::size_t sp_nonzero = 0;
  // The paper's rule over realizations applied to the other readings
  // (ThresholdMeasures::shape_iterated and so on).
  double sp_iterated = 0, sp_per_threshold = 0, sp_without_pairs = 0;
  bool in_range = true;
};

struct PdfRow {
  int stage = 0;
  std::optional<double> rho;
  double f_lo = 0, f_hi = 0;
  MeanSe density;
  bool in_range = true;
};

struct DiagramPoint {
  Force birth = 0, death = 0;
  std::string bin;  // rough, weak, medium, strong
};

struct Transitions {
  std::string preset, law;
  int dim = 2;
  std::size_t particles = 0, realizations = 0, stages = 0;
  // rho_J: the inflection point of the stage-mean Z_all(rho), by
  // steepest_rise() (network_stats.hpp); the tanh fit when that is impossible.
  std::optional<double> rho_j;
  std::optional<topology::JammingFit> jamming;  // the tanh fit of Z_all over every point; empty when impossible (jamming_note says why)
  std::string jamming_note;
  std::optional<double> rho_p_first, rho_p_stable;
  std::optional<double> z_at_rho_j, phi_c_at_rho_j;
  std::optional<double> z_all_at_rho_j;  // the fitted curve's own quantity at rho_J
  // The first stage with rho >= rho_J (the first jammed one): its rho, Z and phi_c.
  std::optional<double> rho_jammed, z_jammed, phi_c_jammed;
  std::optional<double> rho_max;
  std::optional<double> mean_force_max_si, mean_force_cap_si;
  std::optional<double> rho_shown_max;
  int example_realization = 0, example_stage = 0;
  std::optional<double> example_rho;
  double cpu_seconds = 0;
  std::optional<double> wall_seconds;
};

struct EnsembleResult {
  std::vector<StageRow> stages;          // by stage
  std::vector<ThresholdRow> thresholds;  // by stage, then threshold
  std::vector<PdfRow> pdf;               // by stage, then bin
  Transitions transitions;
  std::vector<DiagramPoint> diagram_example;
};

// measures in any order; every (realization, stage) at most once; all
// measured with the same thresholds and PDF bins. A stage's rows average over
// the realizations that reached it. Throws InputError otherwise or for an
// empty list.
EnsembleResult aggregate_ensemble(std::span<const SnapshotMeasures> measures, const EnsembleOptions& options = {});

// --- rho_J refined (docs/data/README.md, "Refined rho_J") ---------------------------

// One realization's refinement of its jump, as compress-demo writes it to
// run-rr/refine.csv: the bracket (the consecutive stages with the steepest
// rise of Z_all = 2C/N); the probes, the stage compressed from its lower end
// straight to a packing fraction inside the bracket, which locate the main
// protocol's jump (refined_lo, refined_hi); and the steps, sub-stages of the
// step one after the other (a finer protocol), to its own first jammed one
// (fine_lo, fine_hi).
struct RealizationRefinement {
  int realization = 0;
  bool refined = false;           // the file has sub-stages (else every value below is NaN / 0)
  double step = kUndefined;       // the sub-stage step
  int lo_stage = -1, hi_stage = -1;  // the bracket's stages, numbered as run-rr/stages.csv (from 0)
  double lo_rho = kUndefined, hi_rho = kUndefined, lo_z = kUndefined, hi_z = kUndefined, z_half = kUndefined;
  std::size_t probes = 0, steps = 0;
  double refined_lo = kUndefined, refined_hi = kUndefined;
  bool resolved = false;          // refined_hi - refined_lo is one step (the bisection finished)
  bool fine_jammed = false;       // a step jammed (else fine_lo is the last step's rho)
  double fine_lo = kUndefined, fine_hi = kUndefined;
  double rho_j() const { return 0.5 * (refined_lo + refined_hi); }
  double fine_rho_j() const { return fine_jammed ? 0.5 * (fine_lo + fine_hi) : kUndefined; }
};

// Reads a run-rr/refine.csv. Throws InputError naming the file (and the row)
// for a missing column, a non-number, rows that disagree on the bracket, a
// probe outside it, or a refined bracket other than its sub-stages give.
RealizationRefinement read_realization_refinement(const std::filesystem::path& file, int realization);

// --- the workers' CPU (docs/ensembles.md) -------------------------------------

// What a realization's worker processes cost, as compress-demo's ensemble
// driver records it in run-rr/cpu.txt: one line per worker process,
// "CPU_SECONDS WALL_SECONDS HOW" (user + system time from wait4), after a
// '#' comment line. A process that ran but was never measured (killed with
// its parent by SIGKILL, e.g. at a session's end, before the parent could wait
// for it) gets "- WALL unmeasured" from the next command on that realization,
// WALL its wall seconds where its last progress report gave them, else "-".
struct RealizationCpu {
  double cpu_seconds = 0;      // summed over the measured lines
  std::size_t processes = 0;   // the lines
  std::size_t unmeasured = 0;  // of them, the lines without a CPU time ("-")
  // Every process measured: cpu_seconds is the realization's whole CPU.
  bool whole() const { return unmeasured == 0; }
};

// Reads a run-rr/cpu.txt: std::nullopt when there is no such file or it has no
// line but comments. Throws InputError "FILE:LINE: not a CPU time in seconds:
// 'TEXT'" for a line that does not start with a finite non-negative number or
// "-".
std::optional<RealizationCpu> read_realization_cpu(const std::filesystem::path& file);

struct RefinedJamming {
  std::size_t realizations = 0, refined = 0;  // given, and with sub-stages
  std::size_t unresolved = 0;                 // of those, the probes did not narrow the bracket to a step: left out below
  std::optional<double> step;                 // the common step (empty if they differ or none is refined)
  // Over the resolved realizations: the widest stage bracket and the main
  // protocol's refined rho_J (per-realization midpoints).
  std::optional<double> bracket_lo, bracket_hi;
  MeanSe rho_j;
  std::optional<double> rho_j_sd, rho_j_min, rho_j_max;
  MeanSe width;                               // refined_hi - refined_lo
  MeanSe z_lo, z_hi;                          // Z_all at the stage bracket's ends
  // The finer protocol (steps): how many jammed within a stage spacing past
  // the upper stage, and their rho_J.
  std::size_t fine_jammed = 0;
  MeanSe fine_rho_j;
  std::optional<double> fine_rho_j_sd, fine_unjammed_max;  // the largest rho a step reached unjammed
};
RefinedJamming summarize_refinement(std::span<const RealizationRefinement> runs);

// tables/refine.csv: one row per realization (realization, refined, step,
// lo_stage, hi_stage, lo_rho, hi_rho, lo_Z, hi_Z, Z_half, probes, steps,
// refined_lo, refined_hi, rho_J, fine_jammed, fine_lo, fine_hi, fine_rho_J).
io::CsvTable refinement_table(std::span<const RealizationRefinement> runs);

// --- tables --------------------------------------------------------------------

struct EnsembleTables {
  io::CsvTable stages, thresholds, pdf, transitions, diagram_example;
};

// The tables of docs/ensembles.md (numbers as io::csv_number, undefined as empty).
EnsembleTables ensemble_tables(const EnsembleResult& result);

// Writes dir/stages.csv, thresholds.csv, pdf.csv, transitions.csv and
// diagram_example.csv (creating dir), each atomically. Returns the paths.
std::vector<std::filesystem::path> write_ensemble_tables(const EnsembleTables& tables,
                                                         const std::filesystem::path& dir);

}  // namespace forcenet::ensemble
