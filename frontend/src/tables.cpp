#include "forcenet/frontend/tables.hpp"

#include <charconv>

#include "forcenet/frontend/thresholds.hpp"
#include "forcenet/topology/measures.hpp"

namespace forcenet::frontend {

namespace ft = forcenet::topology;

std::string csv_quoted(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string csv_field(const Cell& cell) {
  if (const auto* n = std::get_if<std::size_t>(&cell)) return std::to_string(*n);
  if (const auto* x = std::get_if<std::optional<double>>(&cell)) return *x ? format_number(**x) : std::string();
  return std::get<std::string>(cell);
}

const std::vector<Column<StatsRow>>& stats_columns() {
  using K = CellKind;
  using R = StatsRow;
  auto number = [](std::optional<double> v) { return Cell(v); };
  static const std::vector<Column<StatsRow>> columns{
      {"threshold", K::Number, [=](const R& r) { return number(r.clusters.threshold); }},
      {"N", K::Count, [](const R& r) { return Cell(r.clusters.particles); }},
      {"clusters", K::Count, [](const R& r) { return Cell(r.clusters.clusters); }},
      {"particles_in_clusters", K::Count, [](const R& r) { return Cell(r.clusters.particles_in_clusters); }},
      {"contacts_in_clusters", K::Count, [](const R& r) { return Cell(r.clusters.contacts_in_clusters); }},
      {"largest_cluster", K::Count, [](const R& r) { return Cell(r.clusters.largest_cluster); }},
      {"percolating_clusters", K::Count, [](const R& r) { return Cell(r.clusters.percolating_clusters); }},
      {"percolating_axes", K::Text, [](const R& r) { return Cell(ft::axes_name(r.clusters.percolating_axes)); }},
      {"N_per", K::Count, [](const R& r) { return Cell(r.clusters.percolating_particles); }},
      {"N_per_over_N", K::Number, [=](const R& r) { return number(r.clusters.percolating_fraction_if_defined()); }},
      {"finite_clusters", K::Count, [](const R& r) { return Cell(r.clusters.finite_clusters); }},
      {"S_over_N", K::Number, [=](const R& r) { return number(r.clusters.mean_size_fraction_if_defined()); }},
      {"S_plain_over_N", K::Number,
       [=](const R& r) { return number(r.clusters.plain_mean_size_fraction_if_defined()); }},
      {"Sp", K::Number, [=](const R& r) { return number(r.clusters.shape_if_defined()); }},
      {"Sp_cluster_mean", K::Number, [=](const R& r) { return number(r.clusters.shape_cluster_mean_if_defined()); }},
      {"Z", K::Number, [=](const R& r) { return number(r.z.z_if_defined()); }},
      {"k2", K::Number, [=](const R& r) { return number(r.z.k2_if_defined()); }},
      {"phi_c", K::Number, [=](const R& r) { return number(r.z.phi_c_if_defined()); }},
  };
  return columns;
}

std::vector<StatsRow> stats_rows(const std::vector<ft::ClusterSummary>& clusters, const ft::ContactNumber& z) {
  std::vector<StatsRow> rows;
  rows.reserve(clusters.size());
  for (const auto& c : clusters) rows.push_back({c, z});
  return rows;
}

const std::vector<Column<PdfRow>>& pdf_columns() {
  using K = CellKind;
  using R = PdfRow;
  static const std::vector<Column<PdfRow>> columns{
      {"bin_lo", K::Number, [](const R& r) { return Cell(std::optional(r.histogram.edges[r.bin])); }},
      {"bin_hi", K::Number, [](const R& r) { return Cell(std::optional(r.histogram.edges[r.bin + 1])); }},
      {"count", K::Count, [](const R& r) { return Cell(r.histogram.counts[r.bin]); }},
      // Without any force the density has no denominator: empty, never 0.
      {"density", K::Number, [](const R& r) { return Cell(r.histogram.density_if_defined(r.bin)); }},
  };
  return columns;
}

std::vector<PdfRow> pdf_rows(const ft::Histogram& h) {
  std::vector<PdfRow> rows;
  rows.reserve(h.counts.size());
  for (std::size_t k = 0; k < h.counts.size(); ++k) rows.push_back({h, k});
  return rows;
}

namespace {

std::string number(double v) {
  char buf[32];
  const auto end = std::to_chars(buf, buf + sizeof buf, v).ptr;
  return std::string(buf, end);
}

}  // namespace

std::string series_header(int top, const std::vector<double>& thresholds) {
  std::string h = "snapshot,label,step,time,rho,particles,rattlers_removed,contacts,wall_contacts,mean_force,Z";
  for (int k = 0; k <= top; ++k) h += ",B" + std::to_string(k) + "_at_0";
  for (double t : thresholds)
    for (int k = 0; k <= top; ++k) h += ",B" + std::to_string(k) + "_at_" + number(t);
  for (int k = 0; k <= top; ++k) h += ",TP" + std::to_string(k);
  h += ",rough,weak,medium,strong\n";
  return h;
}

std::string series_row(std::size_t index, const ft::Snapshot& s, const ft::PersistenceResult& r,
                       const std::vector<double>& thresholds) {
  // Appended piece by piece (GCC 12 warns falsely about chains of + on strings).
  std::string line;
  auto field = [&line](const std::string& text) {
    if (!line.empty()) line += ',';
    line += text;
  };
  field(std::to_string(index));
  field(csv_quoted(s.label));
  field(s.step ? std::to_string(*s.step) : std::string());
  field(s.time ? number(*s.time) : std::string());
  field(s.packing_fraction ? number(*s.packing_fraction) : std::string());
  const auto kept = r.particles - r.rattlers_removed;
  field(std::to_string(r.particles));
  field(std::to_string(r.rattlers_removed));
  field(std::to_string(r.contacts));
  field(std::to_string(s.network.wall_contact_count()));
  // Not computed is empty, never a number (docs/formats.md): a stage without a
  // contact has no mean force, and without a particle left no Z.
  field(r.contacts ? number(r.mean_force) : std::string());
  field(kept ? number(2.0 * static_cast<double>(r.contacts) / static_cast<double>(kept)) : std::string());
  for (const auto& d : r.diagrams) field(std::to_string(ft::betti_number(d, 0.0)));
  for (double t : thresholds)
    for (const auto& d : r.diagrams) field(std::to_string(ft::betti_number(d, t)));
  for (const auto& d : r.diagrams) field(number(ft::total_persistence(d)));
  const auto bins = ft::persistence_bins(r.diagram(0));
  for (auto n : {bins.rough, bins.weak, bins.medium, bins.strong}) field(std::to_string(n));
  line += '\n';
  return line;
}

}  // namespace forcenet::frontend
