// forcenet::ensemble: the aggregation rules on hand-made measures, and the
// per-snapshot measures against independent computations on real packings.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <tuple>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "forcenet/ensemble/ensemble.hpp"
#include "forcenet/ensemble/measures_file.hpp"
#include "forcenet/error.hpp"
#include "forcenet/io/contact_file.hpp"
#include "forcenet/io/csv_table.hpp"
#include "forcenet/topology/measures.hpp"
#include "forcenet/topology/network_stats.hpp"
#include "forcenet/topology/persistence.hpp"
#include "random_networks.hpp"
#include "run_command.hpp"

namespace ft = forcenet::topology;
namespace fe = forcenet::ensemble;
namespace fs = std::filesystem;

namespace {

// A hand-made measure of a 100-particle 2D snapshot with thresholds {0, 1}
// and a 2-bin PDF over [0, 2].
fe::SnapshotMeasures make(int realization, int stage, double rho) {
  fe::SnapshotMeasures m;
  m.realization = realization;
  m.stage = stage;
  m.rho = rho;
  m.target_rho = 0.5 + 0.02 * (stage - 1);
  m.dim = 2;
  m.particles = 100;
  m.z = 4;
  m.k2 = 20;
  m.phi_c = 0.25;
  m.pdf = {2, 2.0};
  m.pdf_density = {0.3, 0.2};
  m.pdf_above_share = 0;
  for (double t : {0.0, 1.0}) {
    fe::ThresholdMeasures x;
    x.threshold = t;
    m.thresholds.push_back(x);
  }
  m.h0.pairs = {{2.0, 0.5}, {0.5, 0.45}};
  m.h0.essential = {3.0};
  return m;
}

const fe::StageRow& stage_row(const fe::EnsembleResult& r, int stage) {
  for (const auto& s : r.stages)
    if (s.stage == stage) return s;
  throw std::runtime_error("no stage " + std::to_string(stage));
}

const fe::ThresholdRow& threshold_row(const fe::EnsembleResult& r, int stage, double t) {
  for (const auto& s : r.thresholds)
    if (s.stage == stage && s.threshold == t) return s;
  throw std::runtime_error("no row");
}

}  // namespace

TEST(MeanSe, SampleStandardErrorSkippingUndefinedValues) {
  const std::vector<double> v{1, 2, std::nan(""), 3, 4};
  const auto m = fe::mean_se(v);
  EXPECT_EQ(m.n, 4u);
  EXPECT_DOUBLE_EQ(*m.mean, 2.5);
  // sd (n - 1) = sqrt(5/3), se = sd / 2
  EXPECT_NEAR(*m.se, std::sqrt(5.0 / 3.0) / 2.0, 1e-15);
  const std::vector<double> one{7};
  EXPECT_DOUBLE_EQ(*fe::mean_se(one).mean, 7);
  EXPECT_FALSE(fe::mean_se(one).se);
  const std::vector<double> none{std::nan("")};
  EXPECT_FALSE(fe::mean_se(none).mean);
}

TEST(Aggregate, MeansAndStandardErrorsPerStage) {
  std::vector<fe::SnapshotMeasures> ms;
  const double z[] = {3.0, 4.0, 6.0};
  for (int r = 1; r <= 3; ++r) {
    auto m = make(r, 1, 0.80 + 0.001 * r);
    m.z = z[r - 1];
    m.betti0 = {static_cast<std::size_t>(10 * r), 5, 0};
    m.total_persistence = {50, 20, 0};
    ms.push_back(m);
  }
  const auto res = fe::aggregate_ensemble(ms);
  ASSERT_EQ(res.stages.size(), 1u);
  const auto& s = res.stages[0];
  EXPECT_EQ(s.realizations, 3u);
  EXPECT_NEAR(*s.rho.mean, 0.802, 1e-12);
  EXPECT_NEAR(*s.z.mean, 13.0 / 3.0, 1e-12);
  // sd = sqrt(((3-13/3)^2 + (4-13/3)^2 + (6-13/3)^2) / 2) = sqrt(7/3)
  EXPECT_NEAR(*s.z.se, std::sqrt(7.0 / 3.0) / std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(*s.betti_N[0].mean, 0.2, 1e-12);  // (10 + 20 + 30) / 3 / 100
  EXPECT_NEAR(*s.tp_N[0].mean, 0.5, 1e-12);
  EXPECT_FALSE(s.betti_N[2].mean);  // no B2 in 2D
  EXPECT_FALSE(s.tp_N[2].mean);
  EXPECT_FALSE(s.b2_skel_N.mean);
  EXPECT_TRUE(s.in_range);  // no cap
}

TEST(Aggregate, NperOnlyWhereAtLeastHalfPercolate) {
  std::vector<fe::SnapshotMeasures> ms;
  // stage 1: 1 of 3 percolates; stage 2: 2 of 4 do.
  for (int r = 1; r <= 4; ++r) {
    auto a = make(r, 1, 0.8);
    auto b = make(r, 2, 0.82);
    if (r == 1) {
      a.at_zero.percolating = true;
      a.at_zero.nper_N = 0.9;
      a.thresholds[0] = a.at_zero;
    }
    if (r <= 2) {
      b.at_zero.percolating = true;
      b.at_zero.nper_N = r == 1 ? 0.6 : 0.8;
      b.thresholds[0] = b.at_zero;
    }
    if (r < 4) ms.push_back(a);
    ms.push_back(b);
  }
  const auto res = fe::aggregate_ensemble(ms);
  const auto& s1 = stage_row(res, 1);
  EXPECT_NEAR(s1.percolating_share, 1.0 / 3.0, 1e-15);
  EXPECT_FALSE(s1.nper_N.mean);
  const auto& s2 = stage_row(res, 2);
  EXPECT_DOUBLE_EQ(s2.percolating_share, 0.5);
  EXPECT_NEAR(*s2.nper_N.mean, 0.7, 1e-15);  // over the two that percolate
  EXPECT_NEAR(*s2.nper_N.se, 0.1, 1e-15);
  const auto& t1 = threshold_row(res, 1, 0.0);
  EXPECT_FALSE(t1.nper_N.mean);
  EXPECT_NEAR(t1.nper_all_N, 0.3, 1e-15);  // 0.9 / 3
  EXPECT_NEAR(threshold_row(res, 2, 0.0).nper_all_N, 0.35, 1e-15);
  // rho_p: stage 2 is the first (and from then on) with >= half percolating.
  EXPECT_DOUBLE_EQ(*res.transitions.rho_p_first, 0.82);
  EXPECT_DOUBLE_EQ(*res.transitions.rho_p_stable, 0.82);
}

TEST(Aggregate, PercolationOnsetFirstAndStable) {
  std::vector<fe::SnapshotMeasures> ms;
  const bool perc[] = {false, true, false, true, true};
  for (int k = 0; k < 5; ++k) {
    auto m = make(1, k + 1, 0.80 + 0.02 * k);
    m.at_zero.percolating = perc[k];
    ms.push_back(m);
  }
  const auto res = fe::aggregate_ensemble(ms);
  EXPECT_DOUBLE_EQ(*res.transitions.rho_p_first, 0.82);
  EXPECT_DOUBLE_EQ(*res.transitions.rho_p_stable, 0.86);
}

TEST(Aggregate, ShapeParameterRule) {
  std::vector<fe::SnapshotMeasures> ms;
  const double half_zero[] = {0, 1.2, 0, 1.4};   // stage 1: 0
  const double one_zero[] = {0, 1.2, 1.4, -1};   // stage 2 (3 realizations): 1.3
  for (int r = 1; r <= 4; ++r) {
    auto a = make(r, 1, 0.8);
    a.thresholds[1].shape = half_zero[r - 1];
    ms.push_back(a);
    if (one_zero[r - 1] >= 0) {
      auto b = make(r, 2, 0.82);
      b.thresholds[1].shape = one_zero[r - 1];
      ms.push_back(b);
    }
  }
  const auto res = fe::aggregate_ensemble(ms);
  const auto& a = threshold_row(res, 1, 1.0);
  EXPECT_EQ(a.sp, 0.0);
  EXPECT_EQ(a.sp_nonzero, 2u);
  EXPECT_FALSE(a.sp_se);
  const auto& b = threshold_row(res, 2, 1.0);
  EXPECT_NEAR(b.sp, 1.3, 1e-15);
  EXPECT_EQ(b.sp_nonzero, 2u);
  EXPECT_NEAR(*b.sp_se, 0.1, 1e-15);  // sd of {1.2, 1.4} / sqrt 2
}

TEST(Aggregate, ShapeReadingsFollowTheSameRule) {
  // Each reading goes through the paper's rule on its own: 0 where at least
  // half the realizations have 0, else the mean of the non-zero values.
  std::vector<fe::SnapshotMeasures> ms;
  const double iterated[] = {0, 0, 0, 1.1};       // 0
  const double per_threshold[] = {0.5, 0, 0.7, 0};  // half zero: 0
  const double without_pairs[] = {1.0, 1.2, 0, 1.4};  // 1.2
  for (int r = 1; r <= 4; ++r) {
    auto a = make(r, 1, 0.8);
    a.thresholds[1].shape = 0.9;
    a.thresholds[1].shape_iterated = iterated[r - 1];
    a.thresholds[1].shape_per_threshold = per_threshold[r - 1];
    a.thresholds[1].shape_without_pairs = without_pairs[r - 1];
    ms.push_back(a);
  }
  const auto res = fe::aggregate_ensemble(ms);
  const auto& row = threshold_row(res, 1, 1.0);
  EXPECT_DOUBLE_EQ(row.sp, 0.9);
  EXPECT_EQ(row.sp_iterated, 0.0);
  EXPECT_EQ(row.sp_per_threshold, 0.0);
  EXPECT_NEAR(row.sp_without_pairs, 1.2, 1e-15);
  const auto t = fe::ensemble_tables(res);
  std::size_t at = t.thresholds.row_count();
  for (std::size_t k = 0; k < t.thresholds.row_count(); ++k)
    if (t.thresholds.text(k, "F_th") == "1") at = k;
  ASSERT_LT(at, t.thresholds.row_count());
  EXPECT_EQ(t.thresholds.text(at, "Sp_iterated"), "0");
  EXPECT_EQ(t.thresholds.text(at, "Sp_without_pairs"), "1.2");
}

TEST(Aggregate, MeanForceCapSetsInRange) {
  std::vector<fe::SnapshotMeasures> ms;
  for (int r = 1; r <= 2; ++r)
    for (int k = 1; k <= 3; ++k) {
      auto m = make(r, k, 0.8 + 0.02 * k);
      m.mean_force = static_cast<double>(k);  // simulation units
      m.force_unit_si = 2.0;                  // so 2, 4, 6 N
      ms.push_back(m);
    }
  fe::EnsembleOptions o;
  o.mean_force_cap_si = 4.0;
  const auto res = fe::aggregate_ensemble(ms, o);
  EXPECT_TRUE(stage_row(res, 1).in_range);
  EXPECT_TRUE(stage_row(res, 2).in_range);  // <= cap
  EXPECT_FALSE(stage_row(res, 3).in_range);
  EXPECT_FALSE(threshold_row(res, 3, 1.0).in_range);
  EXPECT_DOUBLE_EQ(*stage_row(res, 3).mean_force_si.mean, 6.0);
  EXPECT_DOUBLE_EQ(*res.transitions.mean_force_max_si, 6.0);
  EXPECT_DOUBLE_EQ(*res.transitions.rho_shown_max, 0.84);
  EXPECT_DOUBLE_EQ(*res.transitions.mean_force_cap_si, 4.0);
  for (const auto& p : res.pdf) EXPECT_EQ(p.in_range, p.stage != 3);
  // A cap in newtons needs the force unit.
  ms[0].force_unit_si = fe::kUndefined;
  EXPECT_THROW(fe::aggregate_ensemble(ms, o), forcenet::InputError);
}

TEST(Aggregate, RealizationsWithFewerStages) {
  std::vector<fe::SnapshotMeasures> ms;
  for (int k = 1; k <= 3; ++k) ms.push_back(make(1, k, 0.80 + 0.02 * k));
  for (int k = 1; k <= 2; ++k) {
    auto m = make(2, k, 0.80 + 0.02 * k + 0.002);
    m.z = 6;
    ms.push_back(m);
  }
  std::swap(ms[0], ms[4]);  // any order
  const auto res = fe::aggregate_ensemble(ms);
  ASSERT_EQ(res.stages.size(), 3u);
  EXPECT_EQ(stage_row(res, 1).realizations, 2u);
  EXPECT_DOUBLE_EQ(*stage_row(res, 1).z.mean, 5.0);
  EXPECT_EQ(stage_row(res, 3).realizations, 1u);
  EXPECT_DOUBLE_EQ(*stage_row(res, 3).z.mean, 4.0);
  EXPECT_FALSE(stage_row(res, 3).z.se);
  EXPECT_DOUBLE_EQ(*res.transitions.rho_max, 0.86);
  EXPECT_EQ(res.transitions.realizations, 2u);
  EXPECT_EQ(res.transitions.stages, 3u);
  // The example diagram: realization 1; no jamming fit on these few points -> its last stage.
  EXPECT_EQ(res.transitions.example_realization, 1);
  EXPECT_EQ(res.transitions.example_stage, 3);
  ASSERT_EQ(res.diagram_example.size(), 3u);
  EXPECT_EQ(res.diagram_example[0].bin, "medium");  // b = 2, life 1.5
  EXPECT_EQ(res.diagram_example[1].bin, "rough");   // life 0.05
  EXPECT_EQ(res.diagram_example[2].bin, "strong");  // essential, b = 3
  EXPECT_EQ(res.diagram_example[2].death, 0.0);
}

TEST(Aggregate, RejectsBadInput) {
  EXPECT_THROW(fe::aggregate_ensemble(std::vector<fe::SnapshotMeasures>{}), forcenet::InputError);
  std::vector<fe::SnapshotMeasures> twice{make(1, 1, 0.8), make(1, 1, 0.8)};
  EXPECT_THROW(fe::aggregate_ensemble(twice), forcenet::InputError);
  std::vector<fe::SnapshotMeasures> grids{make(1, 1, 0.8), make(2, 1, 0.8)};
  grids[1].thresholds.pop_back();
  EXPECT_THROW(fe::aggregate_ensemble(grids), forcenet::InputError);
}

TEST(Aggregate, JammingFitAndInterpolationAtRhoJ) {
  // The fit is to Z_all (2 contacts / N, every particle), here
  // 3 + 1.5 tanh((rho - 0.84) / 0.01) at 11 stages, two realizations; the
  // non-rattler Z is a noisy staircase below jamming, as in dilute packings,
  // and must not move rho_J.
  std::vector<fe::SnapshotMeasures> ms;
  for (int r = 1; r <= 2; ++r)
    for (int k = 0; k < 11; ++k) {
      const double rho = 0.74 + 0.02 * k;
      auto m = make(r, k + 1, rho);
      m.z_all = 3 + 1.5 * std::tanh((rho - 0.84) / 0.01);
      m.z = rho < 0.84 ? 1.0 + 0.5 * ((k + r) % 3) : m.z_all + 0.5;
      m.phi_c = 0.1 * k;
      ms.push_back(m);
    }
  const auto res = fe::aggregate_ensemble(ms);
  ASSERT_TRUE(res.transitions.jamming);
  EXPECT_NEAR(res.transitions.jamming->rho_j, 0.84, 1e-3);
  // stage means interpolated linearly at rho_J (stage 6 is at 0.84 exactly)
  EXPECT_NEAR(*res.transitions.z_all_at_rho_j, 3.0, 0.1);
  EXPECT_NEAR(*res.transitions.z_at_rho_j, 3.5, 0.1);
  EXPECT_NEAR(*res.transitions.phi_c_at_rho_j, 0.5, 0.01);
  // the first jammed stage: rho 0.84 (>= rho_J within the fit's 1e-3) or 0.86
  ASSERT_TRUE(res.transitions.rho_jammed);
  EXPECT_GE(*res.transitions.rho_jammed, res.transitions.jamming->rho_j);
  EXPECT_NEAR(*res.transitions.z_jammed, 3 + 1.5 * std::tanh((*res.transitions.rho_jammed - 0.84) / 0.01) + 0.5, 1e-9);
  EXPECT_EQ(res.transitions.example_realization, 1);
  EXPECT_GE(*res.transitions.example_rho, res.transitions.jamming->rho_j);
  EXPECT_LT(*res.transitions.example_rho, res.transitions.jamming->rho_j + 0.02 + 1e-9);
}

// Every column docs/ensembles.md names is in the tables, with no duplicate.
TEST(Tables, HaveEveryDocumentedColumn) {
  std::vector<fe::SnapshotMeasures> ms{make(1, 1, 0.8), make(2, 1, 0.8)};
  const auto t = fe::ensemble_tables(fe::aggregate_ensemble(ms));
  const std::vector<std::pair<const forcenet::io::CsvTable*, std::vector<std::string>>> want{
      {&t.stages,
       {"stage", "target_rho", "rho", "rho_se", "realizations", "Z", "Z_se", "Z_all", "Z_all_se", "k2", "k2_se", "phi_c", "phi_c_se",
        "mean_force", "mean_force_se", "mean_force_si", "pressure", "pressure_se", "rattler_fraction", "B0_N",
        "B0_N_se", "B1_N", "B1_N_se", "B2_N", "B2_N_se", "B2_skel_N", "B2_skel_N_se", "TP0_N", "TP0_N_se", "TP1_N",
        "TP1_N_se", "TP2_N", "TP2_N_se", "TP2_skel_N", "rough_N", "rough_N_se", "weak_N", "weak_N_se", "medium_N",
        "medium_N_se", "strong_N", "strong_N_se", "percolating_share", "Nper_N", "Nper_N_se", "pdf_above_share",
        "in_range"}},
      {&t.thresholds,
       {"stage", "rho", "F_th", "B0_N", "B0_N_se", "B1_N", "B1_N_se", "B2_N", "B2_N_se", "S_N", "S_N_se",
        "S_plain_N", "S_plain_N_se", "percolating_share", "Nper_N", "Nper_N_se", "Nper_all_N", "Sp", "Sp_se",
        "Sp_nonzero", "in_range", "Sp_iterated", "Sp_per_threshold", "Sp_without_pairs"}},
      {&t.pdf, {"stage", "rho", "f_lo", "f_hi", "f_mid", "density", "density_se", "in_range"}},
      {&t.transitions,
       {"preset", "dim", "law", "particles", "realizations", "stages", "rho_J", "rho_J_width", "rho_J_base",
        "Z_all_at_rho_J", "rho_jammed", "Z_jammed", "phi_c_jammed",
        "rho_J_amplitude", "rho_J_rms", "rho_J_bracketed", "rho_p_first", "rho_p_stable", "Z_at_rho_J",
        "phi_c_at_rho_J", "rho_max", "mean_force_max_si", "mean_force_cap_si", "rho_shown_max", "example_realization",
        "example_stage", "example_rho", "cpu_seconds", "wall_seconds"}},
      {&t.diagram_example, {"birth", "death", "lifespan", "bin"}}};
  for (const auto& [table, cols] : want) {
    for (const auto& c : cols) EXPECT_TRUE(table->has_column(c)) << c;
    const std::set<std::string> unique(table->columns().begin(), table->columns().end());
    EXPECT_EQ(unique.size(), table->columns().size());
  }
  EXPECT_EQ(t.stages.row_count(), 1u);
  EXPECT_EQ(t.thresholds.row_count(), 2u);
  EXPECT_EQ(t.pdf.row_count(), 2u);
  EXPECT_EQ(t.stages.text(0, "B2_N"), "");  // 2D
  EXPECT_EQ(t.stages.text(0, "Z"), "4");
  EXPECT_EQ(t.stages.text(0, "Z_se"), "0");
  EXPECT_EQ(t.pdf.text(1, "f_mid"), "1.5");
}

TEST(Tables, WrittenAtomicallyAndReadBack) {
  std::vector<fe::SnapshotMeasures> ms{make(1, 1, 0.8), make(2, 1, 0.81)};
  const auto t = fe::ensemble_tables(fe::aggregate_ensemble(ms));
  const auto dir = forcenet::testing::scratch_dir("ensemble-tables") / "tables";
  const auto files = fe::write_ensemble_tables(t, dir);
  ASSERT_EQ(files.size(), 5u);
  for (const auto& f : files) {
    const auto back = forcenet::io::read_csv_table(f);
    EXPECT_GT(back.columns().size(), 0u) << f;
  }
  const auto stages = forcenet::io::read_csv_table(dir / "stages.csv");
  EXPECT_DOUBLE_EQ(stages.required(0, "rho"), 0.805);
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 5u);  // no temporary file left
  fs::remove_all(dir.parent_path());
}

// --- per-snapshot measures against independent computations --------------------

namespace {

ft::ContactNetwork example_network(const std::string& name) {
  const fs::path base = fs::path(FORCENET_SOURCE_DIR) / "examples" / name;
  return forcenet::io::read_contact_file(base.string() + ".contacts", base.string() + ".positions");
}

void check_against_library(const ft::ContactNetwork& net) {
  fe::MeasureOptions mo;
  mo.thresholds = ft::threshold_grid(0, 3, 0.25);
  const auto m = fe::measure_snapshot(net, mo);
  EXPECT_EQ(m.particles, net.particle_count());

  // B0 at every F_th from the diagrams equals the number of clusters of the sweep.
  ASSERT_EQ(m.thresholds.size(), mo.thresholds.size());
  for (const auto& t : m.thresholds) EXPECT_EQ(t.betti[0], t.clusters) << "F_th " << t.threshold;

  // Betti numbers and total persistence from a separate persistence run (the gudhi reference backend).
  const auto gudhi = ft::make_backend("gudhi");
  const auto pr = ft::compute_persistence(net, ft::FiltrationOptions{}, *gudhi);
  for (std::size_t k = 0; k < pr.diagrams.size(); ++k) {
    EXPECT_EQ(m.betti0[k], ft::betti_number(pr.diagrams[k], 0.0));
    EXPECT_NEAR(m.total_persistence[k], ft::total_persistence(pr.diagrams[k]), 1e-9 * (1 + m.total_persistence[k]));
    for (const auto& t : m.thresholds) EXPECT_EQ(t.betti[k], ft::betti_number(pr.diagrams[k], t.threshold));
  }
  EXPECT_EQ(m.rattlers, pr.rattlers_removed);

  // Z by hand: twice the contacts among kept particles over the kept particles.
  EXPECT_NEAR(m.z, 2.0 * static_cast<double>(pr.contacts) / static_cast<double>(net.particle_count() - pr.rattlers_removed),
              1e-12);
  // <F> by hand: every particle-particle contact.
  double sum = 0;
  for (double f : net.forces()) sum += f;
  EXPECT_NEAR(m.mean_force, sum / static_cast<double>(net.contact_count()), 1e-12 * m.mean_force);

  // The PDF integrates to the share of forces in [0, 6].
  double integral = 0;
  for (double d : m.pdf_density) integral += d * 0.1;
  EXPECT_NEAR(integral + m.pdf_above_share, 1.0, 1e-12);

  // N_per / N at 0 is the percolating share of the cluster summary.
  const auto g = ft::build_stats_graph(net);
  const std::vector<double> zero{0.0};
  const auto s = ft::cluster_summaries(g, zero);
  EXPECT_EQ(m.at_zero.percolating, s[0].percolating_clusters > 0);
  EXPECT_DOUBLE_EQ(m.at_zero.nper_N, s[0].percolating_fraction());
  EXPECT_EQ(m.bins.total(), m.h0.size());

  // S_p at every F_th under each reading of the rattler rule, as
  // shape_conventions gives it on the same statistics graph.
  const auto readings = ft::shape_conventions(net, g, mo.thresholds);
  ASSERT_EQ(readings.size(), m.thresholds.size());
  for (std::size_t k = 0; k < readings.size(); ++k) {
    EXPECT_EQ(m.thresholds[k].shape, readings[k].single);
    EXPECT_EQ(m.thresholds[k].shape_iterated, readings[k].iterated);
    EXPECT_EQ(m.thresholds[k].shape_per_threshold, readings[k].per_threshold);
    EXPECT_EQ(m.thresholds[k].shape_without_pairs, readings[k].without_pairs);
  }
}

}  // namespace

TEST(MeasureSnapshot, AgreesWithIndependentComputations2D) {
  const auto net = example_network("packing2d-rho085");
  check_against_library(net);
  const auto m = fe::measure_snapshot(net);
  EXPECT_TRUE(m.at_zero.percolating);  // a jammed LAMMPS packing between walls
  EXPECT_FALSE(m.b2_skeleton);
}

TEST(MeasureSnapshot, AgreesWithIndependentComputations3DWithSkeleton) {
  const auto net = example_network("packing3d-rho064");
  check_against_library(net);
  const auto m = fe::measure_snapshot(net);
  ASSERT_TRUE(m.b2_skeleton);
  // The 2-skeleton leaves every 4-clique hollow: at least as many voids as the flag complex.
  EXPECT_GE(*m.b2_skeleton, m.betti0[2]);
  ft::FiltrationOptions sk;
  sk.max_hom = 2;
  sk.max_simplex_dim = 2;
  const auto ps = ft::compute_persistence(net, sk, *ft::make_backend("gudhi"));
  EXPECT_EQ(*m.b2_skeleton, ft::betti_number(ps.diagram(2), 0.0));
}

TEST(MeasureSnapshot, RandomNetworksB0MatchesClusters) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    forcenet::testing::RandomNetworkSpec spec;
    spec.dim = seed % 2 ? 2 : 3;
    spec.particles = 80;
    spec.pieces = 1 + seed % 3;
    spec.isolated = seed % 4;
    const auto net = forcenet::testing::random_contact_network(spec, seed);
    fe::MeasureOptions mo;
    mo.thresholds = ft::threshold_grid(0, 2, 0.1);
    const auto m = fe::measure_snapshot(net, mo);
    for (const auto& t : m.thresholds) ASSERT_EQ(t.betti[0], t.clusters) << "seed " << seed << " F_th " << t.threshold;
  }
}

TEST(MeasureSnapshot, NetworkWithoutContacts) {
  ft::ContactNetwork net(2);
  for (int k = 0; k < 5; ++k) net.add_particle(k);
  const auto m = fe::measure_snapshot(net);
  EXPECT_EQ(m.z, 0.0);
  EXPECT_EQ(m.betti0[0], 0u);
  EXPECT_TRUE(std::isnan(m.pdf_above_share));
  EXPECT_TRUE(std::isnan(m.pdf_density[0]));
  EXPECT_THROW(fe::measure_snapshot(ft::ContactNetwork(2)), forcenet::InputError);
}

TEST(MeasureSource, StagesInOrderWithTheSnapshotsRho) {
  std::vector<ft::Snapshot> snaps;
  for (int k = 0; k < 3; ++k) {
    forcenet::testing::RandomNetworkSpec spec;
    spec.particles = 40;
    ft::Snapshot s;
    s.network = forcenet::testing::random_contact_network(spec, 100 + static_cast<std::uint64_t>(k));
    s.packing_fraction = 0.8 + 0.01 * k;
    if (k == 2) s.realization = 9;
    snaps.push_back(std::move(s));
  }
  ft::VectorSnapshotSource source(snaps);
  const auto ms = fe::measure_source(source, 4);
  ASSERT_EQ(ms.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(ms[k].stage, k + 1);
    EXPECT_DOUBLE_EQ(ms[k].rho, 0.8 + 0.01 * k);
    EXPECT_EQ(ms[k].realization, k == 2 ? 9 : 4);
    EXPECT_EQ(ms[k].z, fe::measure_snapshot(snaps[k].network).z);
  }
}

// steepest_rise: the model-free inflection point rho_J is read from.
TEST(SteepestRise, FindsTheInflectionOfSampledCurves) {
  // A tanh centred between samples: the refined vertex lands near the centre.
  std::vector<double> rho, z;
  for (int k = 0; k <= 20; ++k) {
    rho.push_back(0.70 + 0.01 * k);
    z.push_back(2 + 2 * std::tanh((rho.back() - 0.803) / 0.02));
  }
  EXPECT_NEAR(ft::steepest_rise(rho, z), 0.803, 0.002);
  // A jump with a square-root rise after it (Z - Z_c ~ sqrt(rho - rho_J)):
  // the inflection is at the jump, where a symmetric tanh fit would be pulled above it.
  std::vector<double> r2, z2;
  for (int k = 0; k <= 20; ++k) {
    const double x = 0.50 + 0.01 * k;
    r2.push_back(x);
    z2.push_back(x < 0.555 ? 0.05 : 3 + 10 * std::sqrt(x - 0.555));
  }
  const double at = ft::steepest_rise(r2, z2);
  EXPECT_GT(at, 0.55 - 1e-12);
  EXPECT_LT(at, 0.56 + 1e-12);
  const auto fit = ft::fit_jamming(r2, z2);
  EXPECT_GT(fit.rho_j, at);  // the bias the model-free estimate avoids
}

TEST(SteepestRise, RejectsWhatHasNoInflection) {
  const std::vector<double> rho{0.5, 0.6, 0.7}, flat{1, 1, 1}, two{0.5, 0.6};
  EXPECT_THROW(ft::steepest_rise(rho, flat), forcenet::InputError);
  EXPECT_THROW(ft::steepest_rise(two, two), forcenet::InputError);
  const std::vector<double> unsorted{0.5, 0.7, 0.6}, up{0, 1, 2};
  EXPECT_THROW(ft::steepest_rise(unsorted, up), forcenet::InputError);
  // At the ends there is no parabola: the midpoint of the steepest secant.
  const std::vector<double> edge{0, 0.1, 0.2, 0.3}, first_steep{0, 5, 6, 7};
  EXPECT_DOUBLE_EQ(ft::steepest_rise(edge, first_steep), 0.05);
}

// --- rho_J refined: run-rr/refine.csv, its summary and table ------------------------

namespace {

const char* kRefineHeader =
    "sub_stage,kind,target_rho,rho,Z,jammed,mean_force,pressure,kinetic_energy,contacts,wall_contacts,"
    "compression_steps,relaxation_steps,total_steps,relax_windows,relaxed,wall_seconds,refine_step,lo_stage,"
    "hi_stage,lo_rho,hi_rho,lo_Z,hi_Z,Z_half,refined_lo,refined_hi,rho_J,fine_jammed,fine_lo,fine_hi,fine_rho_J\n";

struct Row {
  std::string kind;
  int j;
  double rho;
  int jammed;
};

// A refine.csv of the stage bracket [0.800001, 0.820001] (stages 14, 15), Z 0.6 -> 3.2.
std::string refine_rows(const std::vector<Row>& rows, double lo, double hi, int fine_jammed, double fine_lo,
                        double fine_hi) {
  std::string s = kRefineHeader;
  for (const auto& r : rows) {
    char fine[64] = ",";
    if (fine_jammed) std::snprintf(fine, sizeof fine, "%.8f,%.8f", fine_hi, 0.5 * (fine_lo + fine_hi));
    char buf[640];
    std::snprintf(buf, sizeof buf,
                  "%d,%s,%.6f,%.8f,%.6f,%d,1,1,1e-9,100,10,50,20000,400000,1,1,0.5,0.0025,14,15,0.80000100,"
                  "0.82000100,0.600000,3.200000,1.900000,%.8f,%.8f,%.8f,%d,%.8f,%s\n",
                  r.j, r.kind.c_str(), 0.80 + 0.0025 * r.j, r.rho, r.jammed ? 3.0 : 0.7, r.jammed, lo, hi,
                  0.5 * (lo + hi), fine_jammed, fine_lo, fine);
    s += buf;
  }
  return s;
}

fs::path write_file(const fs::path& dir, const std::string& name, const std::string& text) {
  fs::create_directories(dir);
  std::ofstream(dir / name) << text;
  return dir / name;
}

// The bisection of realization 1: probes at j = 4 (unjammed), 6 (jammed), 5 (jammed): [rho(4), rho(5)].
std::vector<Row> probes_4_6_5() {
  return {{"probe", 4, 0.810001, 0}, {"probe", 6, 0.815001, 1}, {"probe", 5, 0.812501, 1}};
}

}  // namespace

TEST(EnsembleRefinement, ReadsABracketAndSummarizes) {
  const fs::path dir = fs::temp_directory_path() / ("forcenet-refine-read-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  // 1: probes [0.810001, 0.812501]; steps jam at the third (0.8075).
  auto rows_a = probes_4_6_5();
  for (const Row& r : std::vector<Row>{{"step", 1, 0.8025, 0}, {"step", 2, 0.8050, 0}, {"step", 3, 0.8075, 1}})
    rows_a.push_back(r);
  const auto a = fe::read_realization_refinement(
      write_file(dir, "a.csv", refine_rows(rows_a, 0.810001, 0.812501, 1, 0.8050, 0.8075)), 1);
  // 2: probes at 4 (jammed), 2 (unjammed), 3 (jammed): [rho(2), rho(3)]; steps never jam up to 0.84.
  std::vector<Row> rows_b = {{"probe", 4, 0.810001, 1}, {"probe", 2, 0.805001, 0}, {"probe", 3, 0.807501, 1}};
  for (int j = 1; j <= 16; ++j) rows_b.push_back({"step", j, 0.80 + 0.0025 * j + 1e-6, 0});
  const auto b = fe::read_realization_refinement(
      write_file(dir, "b.csv", refine_rows(rows_b, 0.805001, 0.807501, 0, 0.84 + 1e-6, 0)), 2);
  const auto none = fe::read_realization_refinement(write_file(dir, "d.csv", kRefineHeader), 4);
  EXPECT_TRUE(a.refined);
  EXPECT_EQ(a.probes, 3u);
  EXPECT_EQ(a.steps, 3u);
  EXPECT_TRUE(a.resolved);
  EXPECT_TRUE(a.fine_jammed);
  EXPECT_EQ(a.lo_stage, 14);
  EXPECT_EQ(a.hi_stage, 15);
  EXPECT_DOUBLE_EQ(a.rho_j(), 0.811251);
  EXPECT_DOUBLE_EQ(a.fine_rho_j(), 0.80625);
  EXPECT_FALSE(b.fine_jammed);
  EXPECT_TRUE(std::isnan(b.fine_rho_j()));
  EXPECT_FALSE(none.refined);
  const std::vector<fe::RealizationRefinement> all{a, b, none};
  const auto s = fe::summarize_refinement(all);
  EXPECT_EQ(s.realizations, 3u);
  EXPECT_EQ(s.refined, 2u);
  EXPECT_EQ(s.unresolved, 0u);
  ASSERT_TRUE(s.step);
  EXPECT_DOUBLE_EQ(*s.step, 0.0025);
  EXPECT_DOUBLE_EQ(*s.bracket_lo, 0.800001);
  EXPECT_DOUBLE_EQ(*s.bracket_hi, 0.820001);
  const double m = (a.rho_j() + b.rho_j()) / 2;
  ASSERT_TRUE(s.rho_j.mean);
  EXPECT_NEAR(*s.rho_j.mean, m, 1e-15);
  const double sd = std::abs(a.rho_j() - b.rho_j()) / std::sqrt(2.0);
  EXPECT_NEAR(*s.rho_j_sd, sd, 1e-15);
  EXPECT_NEAR(*s.rho_j.se, sd / std::sqrt(2.0), 1e-15);
  EXPECT_DOUBLE_EQ(*s.rho_j_min, b.rho_j());
  EXPECT_DOUBLE_EQ(*s.rho_j_max, a.rho_j());
  EXPECT_EQ(s.fine_jammed, 1u);
  EXPECT_DOUBLE_EQ(*s.fine_rho_j.mean, 0.80625);
  EXPECT_DOUBLE_EQ(*s.fine_unjammed_max, 0.84 + 1e-6);
  const auto t = fe::refinement_table(all);
  ASSERT_EQ(t.row_count(), 3u);
  EXPECT_EQ(t.text(2, "refined"), "0");
  EXPECT_EQ(t.text(2, "rho_J"), "");
  EXPECT_EQ(t.text(0, "probes"), "3");
  EXPECT_EQ(t.text(1, "fine_rho_J"), "");
  EXPECT_NEAR(std::stod(t.text(0, "rho_J")), 0.811251, 1e-12);
  fs::remove_all(dir);
}

TEST(EnsembleRefinement, InconsistentFilesAreRefused) {
  const fs::path dir = fs::temp_directory_path() / ("forcenet-refine-bad-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  auto refused = [&](const std::string& name, const std::string& text, const std::string& what) {
    const auto file = write_file(dir, name, text);
    try {
      fe::read_realization_refinement(file, 1);
      ADD_FAILURE() << name << " was accepted";
    } catch (const forcenet::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  const auto p = probes_4_6_5();
  refused("not-probes.csv", refine_rows(p, 0.810001, 0.815001, 0, 0.80, 0), "is not the one its probes give");
  std::vector<Row> outside = p;
  outside[0].rho = 0.83;
  refused("outside.csv", refine_rows(outside, 0.800001, 0.812501, 0, 0.80, 0), "inside");
  std::vector<Row> steps = p;
  steps.push_back({"step", 1, 0.8025, 1});
  steps.push_back({"step", 2, 0.8050, 1});
  refused("jammed-early.csv", refine_rows(steps, 0.810001, 0.812501, 1, 0.800001, 0.8025), "must be the last");
  std::vector<Row> order = p;
  order.push_back({"step", 2, 0.8025, 0});
  refused("order.csv", refine_rows(order, 0.810001, 0.812501, 0, 0.8025, 0), "in order");
  std::vector<Row> kind = p;
  kind[1].kind = "jump";
  refused("kind.csv", refine_rows(kind, 0.810001, 0.812501, 0, 0.80, 0), "kind must be");
  std::vector<Row> fine = p;
  fine.push_back({"step", 1, 0.8025, 0});
  refused("fine.csv", refine_rows(fine, 0.810001, 0.812501, 1, 0.8025, 0.805), "fine_jammed");
  refused("no-column.csv", "sub_stage,rho\n", "no column");
  std::string other = refine_rows(p, 0.810001, 0.812501, 0, 0.800001, 0);
  const auto at = other.rfind(",14,15,");
  other.replace(at, 7, ",13,15,");
  refused("bracket.csv", other, "differs");
  EXPECT_THROW(fe::read_realization_refinement(dir / "missing.csv", 1), forcenet::InputError);
  fs::remove_all(dir);
}

// run-rr/cpu.txt, as the ensemble driver writes it (one line per worker
// process after a comment), read by compress-demo's progress line and by
// repro-report's cost section.
TEST(EnsembleCpuRecord, SumsTheProcessesAndRefusesABadLine) {
  const fs::path dir = fs::temp_directory_path() / ("forcenet-cpu-record-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  EXPECT_FALSE(fe::read_realization_cpu(dir / "missing.txt"));
  EXPECT_FALSE(fe::read_realization_cpu(write_file(dir, "comments.txt", "# only a comment\n\n")));
  const auto two = fe::read_realization_cpu(
      write_file(dir, "two.txt", "# one line per worker process\n12.50 13.00 stopped\n20.25 21.00 complete\n"));
  ASSERT_TRUE(two);
  EXPECT_DOUBLE_EQ(two->cpu_seconds, 32.75);
  EXPECT_EQ(two->processes, 2u);
  EXPECT_TRUE(two->whole());
  // A process killed before it was measured counts as a process with no CPU time.
  const auto killed = fe::read_realization_cpu(
      write_file(dir, "killed.txt", "# header\n12.50 13.00 stopped\n- 700.5 unmeasured\n- - unmeasured\n20.25 21.00 complete\n"));
  ASSERT_TRUE(killed);
  EXPECT_DOUBLE_EQ(killed->cpu_seconds, 32.75);
  EXPECT_EQ(killed->processes, 4u);
  EXPECT_EQ(killed->unmeasured, 2u);
  EXPECT_FALSE(killed->whole());
  for (const std::string bad : {"lots 1 complete", "-1 2 complete", "nan 2 complete", "inf 1 complete"}) {
    const auto file = write_file(dir, "bad.txt", "# header\n1.0 1.0 complete\n" + bad + "\n");
    try {
      fe::read_realization_cpu(file);
      ADD_FAILURE() << "'" << bad << "' was accepted";
    } catch (const forcenet::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(file.string() + ":3: not a CPU time in seconds: '" + bad + "'"),
                std::string::npos)
          << e.what();
    }
  }
  fs::remove_all(dir);
}

// --- the measures file (run-rr/measures.json) ---------------------------------

namespace {

// Every field of two measures, NaN equal to NaN, doubles bit for bit.
void expect_same_bits(double a, double b, const char* what) {
  if (std::isnan(a) || std::isnan(b))
    EXPECT_TRUE(std::isnan(a) && std::isnan(b)) << what << ": " << a << " vs " << b;
  else
    EXPECT_EQ(a, b) << what;
}

void expect_same_threshold(const fe::ThresholdMeasures& a, const fe::ThresholdMeasures& b) {
  expect_same_bits(a.threshold, b.threshold, "threshold");
  EXPECT_EQ(a.betti, b.betti);
  EXPECT_EQ(a.clusters, b.clusters);
  expect_same_bits(a.mean_size_N, b.mean_size_N, "mean_size_N");
  expect_same_bits(a.plain_mean_size_N, b.plain_mean_size_N, "plain_mean_size_N");
  EXPECT_EQ(a.percolating, b.percolating);
  expect_same_bits(a.nper_N, b.nper_N, "nper_N");
  expect_same_bits(a.shape, b.shape, "shape");
  expect_same_bits(a.shape_iterated, b.shape_iterated, "shape_iterated");
  expect_same_bits(a.shape_per_threshold, b.shape_per_threshold, "shape_per_threshold");
  expect_same_bits(a.shape_without_pairs, b.shape_without_pairs, "shape_without_pairs");
}

void expect_same_measures(const fe::SnapshotMeasures& a, const fe::SnapshotMeasures& b, bool with_h0) {
  EXPECT_EQ(a.realization, b.realization);
  EXPECT_EQ(a.stage, b.stage);
  for (auto [x, y, what] : {std::tuple{a.rho, b.rho, "rho"}, {a.target_rho, b.target_rho, "target_rho"},
                            {a.pressure, b.pressure, "pressure"}, {a.force_unit_si, b.force_unit_si, "force_unit_si"},
                            {a.seconds, b.seconds, "seconds"}, {a.mean_force, b.mean_force, "mean_force"},
                            {a.z, b.z, "z"}, {a.k2, b.k2, "k2"}, {a.z_all, b.z_all, "z_all"},
                            {a.phi_c, b.phi_c, "phi_c"}, {a.pdf_above_share, b.pdf_above_share, "pdf_above_share"},
                            {a.pdf.max, b.pdf.max, "pdf.max"}})
    expect_same_bits(x, y, what);
  EXPECT_EQ(a.dim, b.dim);
  EXPECT_EQ(a.particles, b.particles);
  EXPECT_EQ(a.rattlers, b.rattlers);
  EXPECT_EQ(a.contacts, b.contacts);
  EXPECT_EQ(a.betti0, b.betti0);
  for (int d = 0; d < 3; ++d) expect_same_bits(a.total_persistence[d], b.total_persistence[d], "total_persistence");
  EXPECT_EQ(a.b2_skeleton, b.b2_skeleton);
  ASSERT_EQ(a.tp2_skeleton.has_value(), b.tp2_skeleton.has_value());
  if (a.tp2_skeleton) expect_same_bits(*a.tp2_skeleton, *b.tp2_skeleton, "tp2_skeleton");
  EXPECT_EQ(a.bins.rough, b.bins.rough);
  EXPECT_EQ(a.bins.weak, b.bins.weak);
  EXPECT_EQ(a.bins.medium, b.bins.medium);
  EXPECT_EQ(a.bins.strong, b.bins.strong);
  expect_same_threshold(a.at_zero, b.at_zero);
  ASSERT_EQ(a.thresholds.size(), b.thresholds.size());
  for (std::size_t k = 0; k < a.thresholds.size(); ++k) expect_same_threshold(a.thresholds[k], b.thresholds[k]);
  ASSERT_EQ(a.pdf_density.size(), b.pdf_density.size());
  for (std::size_t k = 0; k < a.pdf_density.size(); ++k) expect_same_bits(a.pdf_density[k], b.pdf_density[k], "pdf");
  EXPECT_EQ(a.pdf.bins, b.pdf.bins);
  if (with_h0) {
    EXPECT_EQ(a.h0.dim, b.h0.dim);
    EXPECT_EQ(a.h0.pairs, b.h0.pairs);
    EXPECT_EQ(a.h0.essential, b.h0.essential);
  } else {
    EXPECT_TRUE(b.h0.pairs.empty() && b.h0.essential.empty());
  }
}

}  // namespace

// The measures of real 2D and 3D packings and of a network without contacts
// (NaN phi_c and PDF) read back bit for bit; H0 only where asked.
TEST(MeasuresFile, ReadsBackEveryMeasureBitForBit) {
  const auto dir = forcenet::testing::scratch_dir("measures-file");
  for (int dim : {2, 3}) {
    fe::MeasureOptions mo;
    mo.filtration.dim = dim;
    std::vector<fe::SnapshotMeasures> ms;
    ft::ContactNetwork empty(dim);
    for (int k = 0; k < 5; ++k) empty.add_particle(k);
    ms.push_back(fe::measure_snapshot(empty, mo));
    ms.push_back(fe::measure_snapshot(example_network(dim == 2 ? "packing2d-rho085" : "packing3d-rho064"), mo));
    for (std::size_t k = 0; k < ms.size(); ++k) {
      ms[k].realization = 3;
      ms[k].stage = static_cast<int>(k) + 1;
      ms[k].rho = 0.1 * (1.0 / 3.0 + static_cast<double>(k));
      ms[k].pressure = k == 0 ? std::numeric_limits<double>::infinity() : 1e-300 / 3;
      ms[k].seconds = 1.0 / 7.0;
    }
    const auto text = fe::measures_json(ms, mo, [](const fe::SnapshotMeasures& m) { return m.stage == 2; });
    const fs::path file = dir / ("m" + std::to_string(dim) + ".json");
    std::ofstream(file) << text;
    const auto back = fe::read_measures_json(file, mo);
    ASSERT_EQ(back.snapshots.size(), ms.size());
    EXPECT_EQ(back.has_h0, (std::vector<bool>{false, true}));
    for (std::size_t k = 0; k < ms.size(); ++k) expect_same_measures(ms[k], back.snapshots[k], back.has_h0[k]);
    EXPECT_FALSE(ms[1].h0.pairs.empty());
    EXPECT_TRUE(std::isnan(back.snapshots[0].phi_c));
    EXPECT_TRUE(std::isinf(back.snapshots[0].pressure));

    // Other options are refused, naming the file and both option lines.
    fe::MeasureOptions other = mo;
    other.thresholds = ft::threshold_grid(0, 2, 0.5);
    try {
      (void)fe::read_measures_json(file, other);
      ADD_FAILURE() << "other thresholds were accepted";
    } catch (const forcenet::InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(file.string() + ": made under other measure options"), std::string::npos) << what;
    }
  }
  // Damaged files: one line each, naming the file.
  const fe::MeasureOptions mo;
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"{\"format\": \"forcenet measures 1\", \"opt", "not JSON"},
      {"{\"format\": \"forcenet measures 9\"}", "made by another version"},
      {"{\"format\": \"forcenet measures 1\", \"options\": \"" + fe::measure_options_key(mo) + "\"}", "no \"snapshots\""},
      {"{\"format\": \"forcenet measures 1\", \"options\": \"" + fe::measure_options_key(mo) +
           "\", \"snapshots\": [{\"realization\": 1, \"stage\": 1, \"rho\": \"x\"}]}",
       "\"rho\" is not a number"}};
  for (const auto& [text, want] : bad) {
    const fs::path file = dir / "bad.json";
    std::ofstream(file) << text;
    try {
      (void)fe::read_measures_json(file, mo);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const forcenet::InputError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind(file.string() + ": ", 0), 0u) << what;
      EXPECT_NE(what.find(want), std::string::npos) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
  }
  fs::remove_all(dir);
}
