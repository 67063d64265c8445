#include "forcenet/ensemble/ensemble.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <numeric>
#include <set>
#include <sstream>
#include <system_error>
#include <utility>

#include "forcenet/error.hpp"
#include "forcenet/io/atomic_file.hpp"
#include "forcenet/topology/persistence.hpp"

namespace forcenet::ensemble {

// The measures are topology's; this file only combines them.
using namespace forcenet::topology;

namespace {

double per(std::size_t x, std::size_t n) { return static_cast<double>(x) / static_cast<double>(n); }

ThresholdMeasures threshold_measures(const ClusterSummary& s, std::size_t particles) {
  ThresholdMeasures t;
  t.threshold = s.threshold;
  t.clusters = s.clusters;
  t.mean_size_N = s.mean_size_fraction();
  t.plain_mean_size_N = s.plain_mean_size_fraction();
  t.percolating = s.percolating_clusters > 0;
  t.nper_N = t.percolating ? per(s.percolating_particles, particles) : 0.0;
  t.shape = s.shape;
  return t;
}

std::string bin_name(Force birth, Force death, const BinEdges& e) {
  if (birth - death <= e.rough_max_lifespan) return "rough";
  if (birth < e.medium_min_birth) return "weak";
  if (birth < e.strong_min_birth) return "medium";
  return "strong";
}

}  // namespace

SnapshotMeasures measure_snapshot(const ContactNetwork& network, const MeasureOptions& options) {
  if (network.particle_count() == 0) throw InputError("a network without particles has no ensemble measures");
  if (options.pdf.bins == 0 || !(options.pdf.max > 0) || !std::isfinite(options.pdf.max))
    throw InputError("the PDF needs at least one bin and a positive finite range");
  SnapshotMeasures m;
  const auto [dim, max_hom] = resolve_dimensions(network, options.filtration);
  m.dim = dim;
  m.particles = network.particle_count();
  m.contacts = network.contact_count();
  m.z_all = 2.0 * static_cast<double>(m.contacts) / static_cast<double>(m.particles);
  m.pdf = options.pdf;
  if (m.contacts > 0) {
    const auto f = network.forces();
    m.mean_force = std::accumulate(f.begin(), f.end(), 0.0) / static_cast<double>(f.size());
  }

  // Clusters, percolation, contact number and the PDF from the statistics graph.
  StatsOptions so;
  so.filtration = options.filtration;
  so.walls = options.walls;
  const StatsGraph g = build_stats_graph(network, so);
  m.rattlers = g.graph.rattlers_removed;
  const ContactNumber cn = contact_number(g);
  m.z = cn.z;
  m.k2 = cn.k2;
  m.phi_c = cn.phi_c;

  std::vector<Force> grid;
  grid.reserve(options.thresholds.size() + 1);
  grid.push_back(0);
  grid.insert(grid.end(), options.thresholds.begin(), options.thresholds.end());
  const auto summaries = cluster_summaries(g, grid);  // checks the thresholds
  m.at_zero = threshold_measures(summaries[0], m.particles);
  for (std::size_t k = 1; k < summaries.size(); ++k) m.thresholds.push_back(threshold_measures(summaries[k], m.particles));
  const auto readings = shape_conventions(network, g, options.thresholds);
  for (std::size_t k = 0; k < readings.size(); ++k) {
    m.thresholds[k].shape_iterated = readings[k].iterated;
    m.thresholds[k].shape_per_threshold = readings[k].per_threshold;
    m.thresholds[k].shape_without_pairs = readings[k].without_pairs;
  }

  m.pdf_density.assign(options.pdf.bins, kUndefined);
  if (!g.contact_values.empty()) {
    HistogramOptions ho;
    ho.bins = options.pdf.bins;
    ho.lo = 0.0;
    ho.hi = options.pdf.max;
    const Histogram h = histogram(g.contact_values, ho);
    m.pdf_density = h.density;
    m.pdf_above_share = per(h.above, h.total);
  }

  // Persistence: Betti numbers at every threshold, total persistence, bins.
  const auto backend = make_backend(options.backend.empty() ? default_backend_name() : options.backend);
  FiltrationOptions fo = options.filtration;
  fo.max_hom = max_hom;
  const PersistenceResult pr = compute_persistence(network, fo, *backend);
  for (std::size_t k = 0; k < pr.diagrams.size() && k < 3; ++k) {
    const Diagram& d = pr.diagrams[k];
    m.betti0[k] = betti_number(d, 0.0);
    m.total_persistence[k] = total_persistence(d);
    const auto b = betti_numbers(d, options.thresholds);
    for (std::size_t t = 0; t < b.size(); ++t) m.thresholds[t].betti[k] = b[t];
  }
  m.h0 = pr.diagram(0);
  m.bins = persistence_bins(m.h0, options.bins);

  if (dim == 3 && options.skeleton) {
    FiltrationOptions sk = options.filtration;
    sk.max_hom = 2;
    sk.max_simplex_dim = 2;
    const PersistenceResult ps = compute_persistence(network, sk, *backend);
    m.b2_skeleton = betti_number(ps.diagram(2), 0.0);
    m.tp2_skeleton = total_persistence(ps.diagram(2));
  }
  return m;
}

std::vector<SnapshotMeasures> measure_source(SnapshotSource& source, int realization, const MeasureOptions& options) {
  std::vector<SnapshotMeasures> out;
  while (auto snapshot = source.next()) {
    SnapshotMeasures m = measure_snapshot(snapshot->network, options);
    m.realization = snapshot->realization.value_or(realization);
    m.stage = static_cast<int>(out.size()) + 1;
    m.rho = snapshot->packing_fraction.value_or(kUndefined);
    out.push_back(std::move(m));
  }
  return out;
}

MeanSe mean_se(std::span<const double> values) {
  MeanSe r;
  double sum = 0;
  for (double v : values)
    if (!std::isnan(v)) {
      sum += v;
      ++r.n;
    }
  if (r.n == 0) return r;
  const double mean = sum / static_cast<double>(r.n);
  r.mean = mean;
  if (r.n >= 2) {
    double ss = 0;
    for (double v : values)
      if (!std::isnan(v)) ss += (v - mean) * (v - mean);
    const double sd = std::sqrt(ss / static_cast<double>(r.n - 1));
    r.se = sd / std::sqrt(static_cast<double>(r.n));
  }
  return r;
}

namespace {

// A stage's snapshots, in realization order.
using Group = std::vector<const SnapshotMeasures*>;

template <class F>
MeanSe over(const Group& g, F&& value) {
  std::vector<double> v;
  v.reserve(g.size());
  for (const auto* m : g) v.push_back(value(*m));
  return mean_se(v);
}

// N_per/N over the percolating realizations, defined when at least half percolate.
void percolation(const std::vector<const ThresholdMeasures*>& t, double& share, MeanSe& nper, double* nper_all) {
  std::vector<double> perc;
  double all = 0;
  for (const auto* x : t) {
    all += x->nper_N;
    if (x->percolating) perc.push_back(x->nper_N);
  }
  share = t.empty() ? 0.0 : static_cast<double>(perc.size()) / static_cast<double>(t.size());
  nper = share >= 0.5 ? mean_se(perc) : MeanSe{};
  if (nper_all) *nper_all = t.empty() ? 0.0 : all / static_cast<double>(t.size());
}

std::optional<double> interpolate(const std::vector<double>& x, const std::vector<std::optional<double>>& y, double at) {
  for (std::size_t k = 0; k + 1 < x.size(); ++k) {
    const double a = x[k], b = x[k + 1];
    if (std::isnan(a) || std::isnan(b)) continue;
    if ((a <= at && at <= b) || (b <= at && at <= a)) {
      if (!y[k] || !y[k + 1]) return std::nullopt;
      if (a == b) return *y[k];
      return *y[k] + (*y[k + 1] - *y[k]) * (at - a) / (b - a);
    }
  }
  return std::nullopt;
}

}  // namespace

EnsembleResult aggregate_ensemble(std::span<const SnapshotMeasures> measures, const EnsembleOptions& options) {
  if (measures.empty()) throw InputError("an ensemble needs at least one snapshot");
  if (options.mean_force_cap_si && !(*options.mean_force_cap_si > 0))
    throw InputError("the mean force cap must be a positive number of newtons");
  const SnapshotMeasures& first = measures.front();
  std::map<int, Group> stages;
  std::set<std::pair<int, int>> seen;
  std::set<int> realizations;
  for (const auto& m : measures) {
    if (!seen.insert({m.realization, m.stage}).second)
      throw InputError("realization " + std::to_string(m.realization) + " has stage " + std::to_string(m.stage) +
                       " twice");
    if (m.thresholds.size() != first.thresholds.size() || !(m.pdf == first.pdf) ||
        m.pdf_density.size() != first.pdf_density.size())
      throw InputError("the snapshots of an ensemble must be measured with the same thresholds and PDF bins");
    for (std::size_t t = 0; t < m.thresholds.size(); ++t)
      if (m.thresholds[t].threshold != first.thresholds[t].threshold)
        throw InputError("the snapshots of an ensemble must be measured with the same thresholds and PDF bins");
    if (m.dim != first.dim) throw InputError("the snapshots of an ensemble must have one dimension");
    if (options.mean_force_cap_si && std::isnan(m.force_unit_si))
      throw InputError("a mean force cap in newtons needs the force unit of every snapshot");
    stages[m.stage].push_back(&m);
    realizations.insert(m.realization);
  }
  for (auto& [s, g] : stages)
    std::sort(g.begin(), g.end(), [](const auto* a, const auto* b) { return a->realization < b->realization; });

  const bool three = first.dim == 3;
  EnsembleResult out;
  for (const auto& [stage, g] : stages) {
    StageRow r;
    r.stage = stage;
    r.realizations = g.size();
    const MeanSe target = over(g, [](const auto& m) { return m.target_rho; });
    r.target_rho = target.mean;
    r.rho = over(g, [](const auto& m) { return m.rho; });
    r.z = over(g, [](const auto& m) { return m.z; });
    r.z_all = over(g, [](const auto& m) { return m.z_all; });
    r.k2 = over(g, [](const auto& m) { return m.k2; });
    r.phi_c = over(g, [](const auto& m) { return m.phi_c; });
    r.mean_force = over(g, [](const auto& m) { return m.mean_force; });
    r.mean_force_si = over(g, [](const auto& m) { return m.mean_force * m.force_unit_si; });
    r.pressure = over(g, [](const auto& m) { return m.pressure; });
    r.rattler_fraction = over(g, [](const auto& m) { return per(m.rattlers, m.particles); });
    for (std::size_t k = 0; k < 3; ++k) {
      if (k == 2 && !three) continue;
      r.betti_N[k] = over(g, [k](const auto& m) { return per(m.betti0[k], m.particles); });
      r.tp_N[k] = over(g, [k](const auto& m) { return m.total_persistence[k] / static_cast<double>(m.particles); });
    }
    if (three) {
      r.b2_skel_N = over(g, [](const auto& m) {
        return m.b2_skeleton ? per(*m.b2_skeleton, m.particles) : kUndefined;
      });
      r.tp2_skel_N = over(g, [](const auto& m) {
        return m.tp2_skeleton ? *m.tp2_skeleton / static_cast<double>(m.particles) : kUndefined;
      });
    }
    r.bins_N[0] = over(g, [](const auto& m) { return per(m.bins.rough, m.particles); });
    r.bins_N[1] = over(g, [](const auto& m) { return per(m.bins.weak, m.particles); });
    r.bins_N[2] = over(g, [](const auto& m) { return per(m.bins.medium, m.particles); });
    r.bins_N[3] = over(g, [](const auto& m) { return per(m.bins.strong, m.particles); });
    std::vector<const ThresholdMeasures*> zero;
    for (const auto* m : g) zero.push_back(&m->at_zero);
    percolation(zero, r.percolating_share, r.nper_N, nullptr);
    r.pdf_above_share = over(g, [](const auto& m) { return m.pdf_above_share; });
    if (options.mean_force_cap_si) r.in_range = r.mean_force_si.mean && *r.mean_force_si.mean <= *options.mean_force_cap_si;
    out.stages.push_back(r);

    for (std::size_t t = 0; t < first.thresholds.size(); ++t) {
      ThresholdRow tr;
      tr.stage = stage;
      tr.rho = r.rho.mean;
      tr.threshold = first.thresholds[t].threshold;
      for (std::size_t k = 0; k < 3; ++k) {
        if (k == 2 && !three) continue;
        tr.betti_N[k] = over(g, [k, t](const auto& m) { return per(m.thresholds[t].betti[k], m.particles); });
      }
      tr.mean_size_N = over(g, [t](const auto& m) { return m.thresholds[t].mean_size_N; });
      tr.plain_mean_size_N = over(g, [t](const auto& m) { return m.thresholds[t].plain_mean_size_N; });
      std::vector<const ThresholdMeasures*> at;
      std::vector<double> shape, nonzero;
      for (const auto* m : g) {
        at.push_back(&m->thresholds[t]);
        shape.push_back(m->thresholds[t].shape);
        if (m->thresholds[t].shape != 0) nonzero.push_back(m->thresholds[t].shape);
      }
      percolation(at, tr.percolating_share, tr.nper_N, &tr.nper_all_N);
      tr.sp = ensemble_shape_parameter(shape);
      tr.sp_nonzero = nonzero.size();
      if (tr.sp != 0) tr.sp_se = mean_se(nonzero).se;
      // The other readings of the rattler rule through the same rule. (A named
      // reference: clang 14 cannot capture a structured binding.)
      const Group& members = g;
      auto reading = [&members, t](double ThresholdMeasures::*field) {
        std::vector<double> v;
        for (const auto* m : members) v.push_back(m->thresholds[t].*field);
        return ensemble_shape_parameter(v);
      };
      tr.sp_iterated = reading(&ThresholdMeasures::shape_iterated);
      tr.sp_per_threshold = reading(&ThresholdMeasures::shape_per_threshold);
      tr.sp_without_pairs = reading(&ThresholdMeasures::shape_without_pairs);
      tr.in_range = r.in_range;
      out.thresholds.push_back(tr);
    }

    const double width = first.pdf.max / static_cast<double>(first.pdf.bins);
    for (std::size_t b = 0; b < first.pdf.bins; ++b) {
      PdfRow pr;
      pr.stage = stage;
      pr.rho = r.rho.mean;
      pr.f_lo = static_cast<double>(b) * width;
      pr.f_hi = b + 1 == first.pdf.bins ? first.pdf.max : static_cast<double>(b + 1) * width;
      pr.density = over(g, [b](const auto& m) { return m.pdf_density[b]; });
      pr.in_range = r.in_range;
      out.pdf.push_back(pr);
    }
  }

  // --- transitions ---
  Transitions& tr = out.transitions;
  tr.preset = options.preset;
  tr.law = options.law;
  tr.dim = first.dim;
  tr.particles = first.particles;
  tr.realizations = realizations.size();
  tr.stages = out.stages.size();
  {
    std::vector<double> rho, z;
    for (const auto& m : measures)
      if (!std::isnan(m.rho)) {
        rho.push_back(m.rho);
        z.push_back(m.z_all);
      }
    try {
      tr.jamming = fit_jamming(rho, z);
    } catch (const InputError& e) {
      tr.jamming_note = e.what();
    }
  }
  std::vector<double> stage_rho;
  std::vector<std::optional<double>> stage_z, stage_z_all, stage_phi;
  for (const auto& r : out.stages) {
    stage_rho.push_back(r.rho.mean.value_or(kUndefined));
    stage_z.push_back(r.z.mean);
    stage_z_all.push_back(r.z_all.mean);
    stage_phi.push_back(r.phi_c.mean);
  }
  for (std::size_t k = 0; k < out.stages.size(); ++k) {
    if (out.stages[k].percolating_share >= 0.5 && !tr.rho_p_first) tr.rho_p_first = out.stages[k].rho.mean;
  }
  for (std::size_t k = out.stages.size(); k-- > 0;) {
    if (out.stages[k].percolating_share < 0.5) break;
    tr.rho_p_stable = out.stages[k].rho.mean;
  }
  {
    // rho_J from the stage means (stages are in increasing rho).
    std::vector<double> x, y;
    for (std::size_t k = 0; k < out.stages.size(); ++k)
      if (!std::isnan(stage_rho[k]) && stage_z_all[k] && (x.empty() || stage_rho[k] > x.back())) {
        x.push_back(stage_rho[k]);
        y.push_back(*stage_z_all[k]);
      }
    try {
      tr.rho_j = steepest_rise(x, y);
    } catch (const InputError& e) {
      if (tr.jamming) tr.rho_j = tr.jamming->rho_j;
      if (tr.jamming_note.empty()) tr.jamming_note = e.what();
    }
  }
  if (tr.rho_j) {
    const double rho_j = *tr.rho_j;
    tr.z_at_rho_j = interpolate(stage_rho, stage_z, rho_j);
    tr.phi_c_at_rho_j = interpolate(stage_rho, stage_phi, rho_j);
    tr.z_all_at_rho_j = interpolate(stage_rho, stage_z_all, rho_j);
    for (const auto& r : out.stages)
      if (r.rho.mean && *r.rho.mean >= rho_j) {
        tr.rho_jammed = r.rho.mean;
        tr.z_jammed = r.z.mean;
        tr.phi_c_jammed = r.phi_c.mean;
        break;
      }
  }
  tr.rho_max = out.stages.back().rho.mean;
  for (const auto& r : out.stages) {
    if (r.mean_force_si.mean && (!tr.mean_force_max_si || *r.mean_force_si.mean > *tr.mean_force_max_si))
      tr.mean_force_max_si = r.mean_force_si.mean;
    if (r.in_range && r.rho.mean && (!tr.rho_shown_max || *r.rho.mean > *tr.rho_shown_max))
      tr.rho_shown_max = r.rho.mean;
  }
  tr.mean_force_cap_si = options.mean_force_cap_si;
  for (const auto& m : measures) tr.cpu_seconds += m.seconds;
  tr.wall_seconds = options.wall_seconds;

  // The example diagram: the smallest realization, its first stage at or
  // beyond rho_J (its last stage without a fit or when none reaches rho_J).
  tr.example_realization = *realizations.begin();
  std::vector<const SnapshotMeasures*> own;  // in stage order
  for (const auto& [stage, g] : stages)
    for (const auto* m : g)
      if (m->realization == tr.example_realization) own.push_back(m);
  const SnapshotMeasures* example = own.back();
  if (tr.rho_j) {
    const auto it = std::find_if(own.begin(), own.end(), [&](const auto* m) { return m->rho >= *tr.rho_j; });
    if (it != own.end()) example = *it;
  }
  tr.example_stage = example->stage;
  if (!std::isnan(example->rho)) tr.example_rho = example->rho;
  const BinEdges edges;
  for (const auto& p : example->h0.pairs) out.diagram_example.push_back({p.birth, p.death, bin_name(p.birth, p.death, edges)});
  for (Force b : example->h0.essential) out.diagram_example.push_back({b, 0.0, bin_name(b, 0.0, edges)});
  return out;
}

// --- tables ------------------------------------------------------------------

namespace {

using io::csv_number;

std::string integer(long long v) { return std::to_string(v); }

void add(std::vector<std::string>& cols, const std::string& name, bool with_se = true) {
  cols.push_back(name);
  if (with_se) cols.push_back(name + "_se");
}
void put(std::vector<std::string>& row, const MeanSe& m, bool with_se = true) {
  row.push_back(csv_number(m.mean));
  if (with_se) row.push_back(csv_number(m.se));
}

}  // namespace

EnsembleTables ensemble_tables(const EnsembleResult& result) {
  EnsembleTables t;
  {
    std::vector<std::string> c{"stage", "target_rho"};
    add(c, "rho");
    c.push_back("realizations");
    add(c, "Z");
    add(c, "Z_all");
    add(c, "k2");
    add(c, "phi_c");
    add(c, "mean_force");
    add(c, "mean_force_si");
    add(c, "pressure");
    add(c, "rattler_fraction");
    for (const char* n : {"B0_N", "B1_N", "B2_N", "B2_skel_N", "TP0_N", "TP1_N", "TP2_N", "TP2_skel_N", "rough_N",
                          "weak_N", "medium_N", "strong_N"})
      add(c, n);
    c.push_back("percolating_share");
    add(c, "Nper_N");
    add(c, "pdf_above_share");
    c.push_back("in_range");
    t.stages = io::CsvTable(c);
    for (const auto& r : result.stages) {
      std::vector<std::string> row{integer(r.stage), csv_number(r.target_rho)};
      put(row, r.rho);
      row.push_back(integer(static_cast<long long>(r.realizations)));
      for (const MeanSe* m : {&r.z, &r.z_all, &r.k2, &r.phi_c, &r.mean_force, &r.mean_force_si, &r.pressure, &r.rattler_fraction,
                              &r.betti_N[0], &r.betti_N[1], &r.betti_N[2], &r.b2_skel_N, &r.tp_N[0], &r.tp_N[1],
                              &r.tp_N[2], &r.tp2_skel_N, &r.bins_N[0], &r.bins_N[1], &r.bins_N[2], &r.bins_N[3]})
        put(row, *m);
      row.push_back(csv_number(r.percolating_share));
      put(row, r.nper_N);
      put(row, r.pdf_above_share);
      row.push_back(r.in_range ? "1" : "0");
      t.stages.add_row(std::move(row));
    }
  }
  {
    std::vector<std::string> c{"stage", "rho", "F_th"};
    for (const char* n : {"B0_N", "B1_N", "B2_N", "S_N", "S_plain_N"}) add(c, n);
    c.push_back("percolating_share");
    add(c, "Nper_N");
    c.push_back("Nper_all_N");
    add(c, "Sp");
    c.push_back("Sp_nonzero");
    c.push_back("in_range");
    for (const char* n : {"Sp_iterated", "Sp_per_threshold", "Sp_without_pairs"}) c.push_back(n);
    t.thresholds = io::CsvTable(c);
    for (const auto& r : result.thresholds) {
      std::vector<std::string> row{integer(r.stage), csv_number(r.rho), csv_number(r.threshold)};
      for (const MeanSe* m : {&r.betti_N[0], &r.betti_N[1], &r.betti_N[2], &r.mean_size_N, &r.plain_mean_size_N})
        put(row, *m);
      row.push_back(csv_number(r.percolating_share));
      put(row, r.nper_N);
      row.push_back(csv_number(r.nper_all_N));
      row.push_back(csv_number(r.sp));
      row.push_back(csv_number(r.sp_se));
      row.push_back(integer(static_cast<long long>(r.sp_nonzero)));
      row.push_back(r.in_range ? "1" : "0");
      for (double v : {r.sp_iterated, r.sp_per_threshold, r.sp_without_pairs}) row.push_back(csv_number(v));
      t.thresholds.add_row(std::move(row));
    }
  }
  {
    t.pdf = io::CsvTable({"stage", "rho", "f_lo", "f_hi", "f_mid", "density", "density_se", "in_range"});
    for (const auto& r : result.pdf) {
      std::vector<std::string> row{integer(r.stage), csv_number(r.rho), csv_number(r.f_lo), csv_number(r.f_hi),
                                   csv_number(0.5 * (r.f_lo + r.f_hi))};
      put(row, r.density);
      row.push_back(r.in_range ? "1" : "0");
      t.pdf.add_row(std::move(row));
    }
  }
  {
    const Transitions& x = result.transitions;
    t.transitions = io::CsvTable({"preset", "dim", "law", "particles", "realizations", "stages", "rho_J",
                                  "rho_J_tanh", "rho_J_width", "rho_J_base", "rho_J_amplitude", "rho_J_rms", "rho_J_bracketed",
                                  "rho_p_first", "rho_p_stable", "Z_at_rho_J", "phi_c_at_rho_J", "Z_all_at_rho_J",
                                  "rho_jammed", "Z_jammed", "phi_c_jammed", "rho_max",
                                  "mean_force_max_si", "mean_force_cap_si", "rho_shown_max", "example_realization",
                                  "example_stage", "example_rho", "cpu_seconds", "wall_seconds"});
    const auto& j = x.jamming;
    auto fit = [&](double JammingFit::*field) { return j ? csv_number((*j).*field) : std::string(); };
    t.transitions.add_row({x.preset, integer(x.dim), x.law, integer(static_cast<long long>(x.particles)),
                           integer(static_cast<long long>(x.realizations)), integer(static_cast<long long>(x.stages)),
                           csv_number(x.rho_j), fit(&JammingFit::rho_j), fit(&JammingFit::width), fit(&JammingFit::base),
                           fit(&JammingFit::amplitude), fit(&JammingFit::rms_residual),
                           j ? (j->bracketed ? "1" : "0") : "", csv_number(x.rho_p_first),
                           csv_number(x.rho_p_stable), csv_number(x.z_at_rho_j), csv_number(x.phi_c_at_rho_j),
                           csv_number(x.z_all_at_rho_j), csv_number(x.rho_jammed), csv_number(x.z_jammed),
                           csv_number(x.phi_c_jammed),
                           csv_number(x.rho_max), csv_number(x.mean_force_max_si), csv_number(x.mean_force_cap_si),
                           csv_number(x.rho_shown_max), integer(x.example_realization), integer(x.example_stage),
                           csv_number(x.example_rho), csv_number(x.cpu_seconds), csv_number(x.wall_seconds)});
  }
  {
    t.diagram_example = io::CsvTable({"birth", "death", "lifespan", "bin"});
    for (const auto& p : result.diagram_example)
      t.diagram_example.add_row({csv_number(p.birth), csv_number(p.death), csv_number(p.birth - p.death), p.bin});
  }
  return t;
}

// --- rho_J refined ---------------------------------------------------------------

RealizationRefinement read_realization_refinement(const std::filesystem::path& file, int realization) {
  const io::CsvTable t = io::read_csv_table(file);
  RealizationRefinement out;
  out.realization = realization;
  for (const char* c : {"sub_stage", "kind", "rho", "Z", "jammed", "refine_step", "lo_stage", "hi_stage", "lo_rho",
                        "hi_rho", "lo_Z", "hi_Z", "Z_half", "refined_lo", "refined_hi", "fine_jammed", "fine_lo",
                        "fine_hi"})
    t.column(c);  // every column, even without rows
  if (t.row_count() == 0) return out;
  out.refined = true;
  auto bad = [&](std::size_t row, const std::string& what) {
    return InputError(file.string() + ": row " + std::to_string(row + 1) + ": " + what);
  };
  out.step = t.required(0, "refine_step");
  out.lo_stage = static_cast<int>(t.required(0, "lo_stage"));
  out.hi_stage = static_cast<int>(t.required(0, "hi_stage"));
  out.lo_rho = t.required(0, "lo_rho");
  out.hi_rho = t.required(0, "hi_rho");
  out.lo_z = t.required(0, "lo_Z");
  out.hi_z = t.required(0, "hi_Z");
  out.z_half = t.required(0, "Z_half");
  out.refined_lo = t.required(0, "refined_lo");
  out.refined_hi = t.required(0, "refined_hi");
  out.fine_lo = t.required(0, "fine_lo");
  const double fj = t.required(0, "fine_jammed");
  if (fj != 0 && fj != 1) throw bad(0, "fine_jammed must be 0 or 1");
  out.fine_jammed = fj == 1;
  if (out.fine_jammed) out.fine_hi = t.required(0, "fine_hi");
  if (!(out.hi_stage == out.lo_stage + 1) || out.lo_stage < 0) throw bad(0, "the bracket's stages must be consecutive");
  if (!(out.lo_rho < out.hi_rho)) throw bad(0, "lo_rho must be below hi_rho");
  double want_lo = out.lo_rho, want_hi = out.hi_rho, last_step_rho = out.lo_rho;
  bool steps_jammed = false;
  for (std::size_t r = 0; r < t.row_count(); ++r) {
    for (const char* c : {"refine_step", "lo_stage", "hi_stage", "lo_rho", "hi_rho", "refined_lo", "refined_hi",
                          "fine_jammed", "fine_lo"}) {
      if (t.required(r, c) != t.required(0, c)) throw bad(r, std::string("its ") + c + " differs from the first row's");
    }
    const double j = t.required(r, "jammed");
    if (j != 0 && j != 1) throw bad(r, "jammed must be 0 or 1");
    const std::string& kind = t.text(r, t.column("kind"));
    const double x = t.required(r, "rho");
    if (kind == "probe") {
      if (out.steps > 0) throw bad(r, "the probes must come before the steps");
      ++out.probes;
      if (!(x > out.lo_rho && x < out.hi_rho)) throw bad(r, "a probe's rho must lie inside [lo_rho, hi_rho]");
      if (j == 1) want_hi = std::min(want_hi, x);
      else want_lo = std::max(want_lo, x);
    } else if (kind == "step") {
      ++out.steps;
      if (t.required(r, "sub_stage") != static_cast<double>(out.steps)) throw bad(r, "steps must be 1, 2, ... in order");
      if (steps_jammed) throw bad(r, "a jammed step must be the last");
      if (!(x > last_step_rho)) throw bad(r, "a step's rho must exceed the one before");
      steps_jammed = j == 1;
      if (!steps_jammed) last_step_rho = x;
      else if (x != out.fine_hi) throw bad(r, "fine_hi is not the jammed step's rho");
    } else {
      throw bad(r, "kind must be probe or step, not '" + kind + "'");
    }
  }
  if (out.refined_lo != want_lo || out.refined_hi != want_hi)
    throw bad(0, "the refined bracket [refined_lo, refined_hi] is not the one its probes give");
  if (steps_jammed != out.fine_jammed || out.fine_lo != last_step_rho)
    throw bad(0, "fine_jammed / fine_lo are not what its steps give");
  out.resolved = out.refined_hi - out.refined_lo < 1.5 * out.step;
  return out;
}

RefinedJamming summarize_refinement(std::span<const RealizationRefinement> runs) {
  RefinedJamming s;
  s.realizations = runs.size();
  std::vector<double> rj, width, zl, zh, fine;
  bool same_step = true;
  for (const auto& r : runs) {
    if (!r.refined) continue;
    ++s.refined;
    if (s.step && *s.step != r.step) same_step = false;
    if (!s.step) s.step = r.step;
    if (r.fine_jammed) {
      ++s.fine_jammed;
      fine.push_back(r.fine_rho_j());
    } else {
      s.fine_unjammed_max = s.fine_unjammed_max ? std::max(*s.fine_unjammed_max, r.fine_lo) : r.fine_lo;
    }
    if (!r.resolved) {
      ++s.unresolved;
      continue;
    }
    s.bracket_lo = s.bracket_lo ? std::min(*s.bracket_lo, r.lo_rho) : r.lo_rho;
    s.bracket_hi = s.bracket_hi ? std::max(*s.bracket_hi, r.hi_rho) : r.hi_rho;
    rj.push_back(r.rho_j());
    width.push_back(r.refined_hi - r.refined_lo);
    zl.push_back(r.lo_z);
    zh.push_back(r.hi_z);
  }
  if (!same_step) s.step.reset();
  auto sd = [](const std::vector<double>& v, const MeanSe& m) -> std::optional<double> {
    if (v.size() < 2) return std::nullopt;
    double ss = 0;
    for (double x : v) ss += (x - *m.mean) * (x - *m.mean);
    return std::sqrt(ss / static_cast<double>(v.size() - 1));
  };
  s.rho_j = mean_se(rj);
  s.rho_j_sd = sd(rj, s.rho_j);
  if (!rj.empty()) {
    s.rho_j_min = *std::min_element(rj.begin(), rj.end());
    s.rho_j_max = *std::max_element(rj.begin(), rj.end());
  }
  s.width = mean_se(width);
  s.z_lo = mean_se(zl);
  s.z_hi = mean_se(zh);
  s.fine_rho_j = mean_se(fine);
  s.fine_rho_j_sd = sd(fine, s.fine_rho_j);
  return s;
}

io::CsvTable refinement_table(std::span<const RealizationRefinement> runs) {
  io::CsvTable t({"realization", "refined", "refine_step", "lo_stage", "hi_stage", "lo_rho", "hi_rho", "lo_Z", "hi_Z",
                  "Z_half", "probes", "steps", "refined_lo", "refined_hi", "resolved", "rho_J", "fine_jammed",
                  "fine_lo", "fine_hi", "fine_rho_J"});
  auto num = [](double v) { return std::isnan(v) ? std::string() : csv_number(v); };
  for (const auto& r : runs) {
    if (!r.refined) {
      t.add_row({integer(r.realization), "0", "", "", "", "", "", "", "", "", "0", "0", "", "", "", "", "", "", "", ""});
      continue;
    }
    t.add_row({integer(r.realization), "1", num(r.step), integer(r.lo_stage), integer(r.hi_stage), num(r.lo_rho),
               num(r.hi_rho), num(r.lo_z), num(r.hi_z), num(r.z_half), integer(static_cast<long long>(r.probes)),
               integer(static_cast<long long>(r.steps)), num(r.refined_lo), num(r.refined_hi),
               r.resolved ? "1" : "0", num(r.rho_j()), r.fine_jammed ? "1" : "0", num(r.fine_lo), num(r.fine_hi),
               num(r.fine_rho_j())});
  }
  return t;
}

std::vector<std::filesystem::path> write_ensemble_tables(const EnsembleTables& tables,
                                                         const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error(dir.string() + ": cannot create the directory: " + ec.message());
  std::vector<std::filesystem::path> written;
  const std::pair<const char*, const io::CsvTable*> files[] = {{"stages.csv", &tables.stages},
                                                               {"thresholds.csv", &tables.thresholds},
                                                               {"pdf.csv", &tables.pdf},
                                                               {"transitions.csv", &tables.transitions},
                                                               {"diagram_example.csv", &tables.diagram_example}};
  for (const auto& entry : files) {
    // not a structured binding: clang 14 refuses to capture one in a lambda
    const io::CsvTable* table = entry.second;
    const auto path = dir / entry.first;
    io::write_file_atomically(path, [table](std::ostream& o) { table->write(o); });
    written.push_back(path);
  }
  return written;
}

std::optional<RealizationCpu> read_realization_cpu(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) return std::nullopt;
  RealizationCpu out;
  std::size_t number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    if (line.empty() || line[0] == '#') continue;
    ++out.processes;
    if (line.rfind("- ", 0) == 0 || line == "-") {
      ++out.unmeasured;
      continue;
    }
    std::istringstream is(line);
    double cpu = 0;
    if (!(is >> cpu) || !std::isfinite(cpu) || cpu < 0)
      throw InputError(file.string() + ":" + std::to_string(number) + ": not a CPU time in seconds: '" + line + "'");
    out.cpu_seconds += cpu;
  }
  if (out.processes == 0) return std::nullopt;
  return out;
}

}  // namespace forcenet::ensemble
