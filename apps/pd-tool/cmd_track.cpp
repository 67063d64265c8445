// pd-tool track: vineyards over a run. Each snapshot's diagram is matched to
// the next one's by the optimal matching of the chosen metric (W_2 by
// default); a point matched to a point continues its vine, a point matched to
// the diagonal ends it (or, in the later diagram, starts a new one). The
// vines go out as CSV, one row per vine and snapshot (docs/visualization.md
// "Vineyards"; scripts/plot-vineyard.sh draws them).
#include "common.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "forcenet/error.hpp"
#include "forcenet/topology/distance.hpp"
#include "forcenet/topology/persistence.hpp"

namespace pdtool {

namespace {

namespace ft = forcenet::topology;

struct Options {
  NetworkOptions network;
  int hom_dim = 1;
  std::string metric = "wasserstein";
  double p = forcenet::frontend::defaults::wasserstein_p;
  bool p_given = false;  // --p on the command line (the bottleneck matching has no order)
  double min_persistence = 0;
  std::string output;
};

struct Point {
  double birth, death;
  bool essential;
};

// The points of one diagram in its numbering (pairs, then essential classes),
// those shorter than min_persistence left out.
std::vector<Point> points_of(const ft::Diagram& d, double min_persistence) {
  std::vector<Point> points;
  for (const auto& q : d.pairs)
    if (q.birth - q.death >= min_persistence) points.push_back({q.birth, q.death, false});
  for (double b : d.essential)
    if (b >= min_persistence) points.push_back({b, 0, true});
  return points;
}

ft::Diagram diagram_of(const std::vector<Point>& points, int dim) {
  ft::Diagram d;
  d.dim = dim;
  for (const auto& q : points) {
    if (q.essential) d.essential.push_back(q.birth);
    else d.pairs.push_back({q.birth, q.death});
  }
  return d;
}

std::string number(double v) { return format_number(v); }

void run(const Options& o) {
  if (!(o.p >= 1 && std::isfinite(o.p))) throw forcenet::InputError("--p must be a finite number >= 1, got " + number(o.p));
  if (!(o.min_persistence >= 0)) throw forcenet::InputError("--min-persistence must be >= 0");
  if (o.metric == "bottleneck" && o.p_given) reject_bottleneck_p("matching");
  ft::DistanceOptions d;
  d.metric = o.metric == "bottleneck" ? ft::Metric::Bottleneck : ft::Metric::Wasserstein;
  d.p = o.p;
  // A class that never dies is the point (b, 0) here, so it can be followed
  // like any other and a change in their number ends or starts a vine.
  d.essential = ft::EssentialPolicy::Cap;

  auto source = open_source(o.network);
  const auto backend = ft::make_backend(o.network.backend);
  auto filtration = filtration_options(o.network);
  filtration.max_hom = o.hom_dim;
  StageTimer timer(o.network.timing);

  struct Row {
    std::size_t vine, snapshot;
    std::string label;
    Point point;
  };
  std::vector<Row> rows;
  std::vector<Point> previous;
  std::vector<std::size_t> vine_of;  // vine of each point of the previous diagram
  std::size_t vines = 0, snapshot = 0;
  while (auto s = source->next()) {
    settle_dimension(s->network, o.network, s->label);
    if (o.hom_dim > 0 && o.hom_dim > ft::resolve_dimensions(s->network, filtration).first - 1)
      throw forcenet::InputError(s->label + ": --hom-dim " + std::to_string(o.hom_dim) + " but the network is " +
                                 std::to_string(ft::resolve_dimensions(s->network, filtration).first) + "D");
    const auto result = ft::compute_persistence(s->network, filtration, *backend);
    auto current = points_of(result.diagram(o.hom_dim), o.min_persistence);
    std::vector<std::size_t> current_vine(current.size());
    if (snapshot == 0) {
      for (std::size_t j = 0; j < current.size(); ++j) current_vine[j] = vines++;
    } else {
      const auto m = ft::optimal_matching(diagram_of(previous, o.hom_dim), diagram_of(current, o.hom_dim), d);
      for (const auto& [i, j] : m.matched) current_vine[j] = vine_of[i];
      for (auto j : m.b_to_diagonal) current_vine[j] = vines++;  // in the diagram's order: reproducible ids
    }
    for (std::size_t j = 0; j < current.size(); ++j) rows.push_back({current_vine[j], snapshot, s->label, current[j]});
    previous = std::move(current);
    vine_of = std::move(current_vine);
    ++snapshot;
  }
  if (snapshot == 0) throw forcenet::ParseError(o.network.file, 0, "holds no snapshot");
  timer.lap("track");
  // By vine, then snapshot: each vine's rows are one polyline for a plot.
  std::stable_sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.vine < b.vine; });
  write_output(o.output, [&](std::ostream& out) {
    out << "vine,snapshot,birth,death,essential\n";
    for (const auto& r : rows)
      out << r.vine << ',' << r.snapshot << ',' << number(r.point.birth) << ',' << number(r.point.death) << ','
          << (r.point.essential ? 1 : 0) << '\n';
  });
}

}  // namespace

void add_track_command(CLI::App& app) {
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand(
      "track",
      "Vineyards over a run: match each snapshot's diagram to the next (optimal matching of the metric) and "
      "write the vines as CSV vine,snapshot,birth,death,essential");
  auto& n = o->network;
  add_input_options(*cmd, n);
  add_three_cycles_option(*cmd, n);
  add_backend_options(*cmd, n);
  add_timing_option(*cmd, n);
  cmd->add_option("--hom-dim", o->hom_dim, "Homology dimension to follow")->check(CLI::Range(0, 2))->capture_default_str();
  cmd->add_option("--metric", o->metric, "Whose optimal matching links consecutive diagrams")
      ->check(CLI::IsMember(forcenet::frontend::choices::metric))
      ->capture_default_str();
  add_wasserstein_p_option(*cmd, o->p, o->p_given);
  cmd->add_option("--min-persistence", o->min_persistence,
                  "Leave out points shorter than this (in the filtration's force units) before matching")
      ->capture_default_str();
  add_output_option(*cmd, o->output);
  cmd->callback([o] { run(*o); });
}

}  // namespace pdtool
