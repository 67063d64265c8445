// pd-tool distance: bottleneck or Wasserstein distances between persistence
// diagrams. Inputs are contact files (diagrams computed on the fly) or diagram
// JSON files (`pd-tool diagrams` output), told apart by their content. Two
// inputs give one distance per dimension; more (or --matrix) give the
// pairwise matrix of one dimension, computed in parallel; --series DIR gives
// the distances along a run, to the previous snapshot and to the first.
#include "common.hpp"

#include "forcenet/frontend/tables.hpp"

#include <oneapi/tbb/task_arena.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "forcenet/error.hpp"
#include "forcenet/io/diagram_json.hpp"
#include "forcenet/io/input_file.hpp"
#include "forcenet/topology/distance.hpp"
#include "forcenet/topology/persistence.hpp"

namespace pdtool {

namespace {

namespace fs = std::filesystem;
namespace ft = forcenet::topology;

struct Options {
  std::vector<std::string> inputs;
  std::string series;
  bool matrix = false;
  int hom_dim = -1;  // -1: every dimension (pairs, series); 0 for a matrix
  std::string metric = forcenet::frontend::defaults::metric;
  double p = forcenet::frontend::defaults::wasserstein_p;
  bool p_given = false;  // --p on the command line (the bottleneck distance has no order)
  std::string essential = forcenet::frontend::defaults::essential;
  int jobs = 0;
  std::string output;
  // Network options for contact-file inputs, as in the other subcommands.
  NetworkOptions network;
  StageTotals totals;
};

std::string number(double value) {
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[32];
  auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  (void)ec;
  return std::string(buffer, end);
}

using forcenet::frontend::csv_quoted;

struct Loaded {
  std::string name;
  ft::PersistenceResult result;
};

// A contact file has diagrams up to H_{dim-1}: --hom-dim beyond that is
// named as the user typed it (not as the --max-hom it becomes).
void check_hom_dim(int hom_dim, int dim, const std::string& name) {
  if (hom_dim > dim - 1)
    throw forcenet::InputError("--hom-dim " + std::to_string(hom_dim) + ": " + name + " is " + std::to_string(dim) +
                               "D, so its diagrams go up to H" + std::to_string(dim - 1));
}

Loaded load(const std::string& file, Options& o) {
  Loaded l;
  l.name = file;
  if (forcenet::io::is_json_file(file)) {
    l.result = forcenet::io::read_diagram_json(fs::path(file));
  } else {
    NetworkOptions n = o.network;
    n.file = file;
    StageTimer timer(n.timing, &o.totals);
    const auto backend = ft::make_backend(n.backend);
    const auto network = load_network(n);
    timer.lap("read");
    auto options = filtration_options(n);
    if (o.hom_dim >= 0) {
      check_hom_dim(o.hom_dim, ft::resolve_dimensions(network, options).first, forcenet::io::input_name(file));
      options.max_hom = o.hom_dim;  // build only what is compared
    }
    const auto graph = ft::build_filtration(network, options);
    timer.lap("filtration");
    l.result = ft::compute_persistence(graph, *backend);
    l.result.wall_contacts = network.wall_contact_count();
    timer.lap("persistence");
    o.totals.count_input();
  }
  return l;
}

ft::DistanceOptions distance_options(const Options& o) {
  ft::DistanceOptions d;
  d.metric = o.metric == "wasserstein" ? ft::Metric::Wasserstein : ft::Metric::Bottleneck;
  d.p = o.p;
  d.essential = o.essential == "cap" ? ft::EssentialPolicy::Cap : ft::EssentialPolicy::Match;
  if (d.metric == ft::Metric::Wasserstein && !(o.p >= 1 && std::isfinite(o.p)))
    throw forcenet::InputError("--p must be a finite number >= 1, got " + number(o.p));
  if (d.metric == ft::Metric::Bottleneck && o.p_given) reject_bottleneck_p("distance");
  return d;
}

// Distances between diagrams of differently normalised forces mean nothing.
void check_comparable(const std::vector<Loaded>& all) {
  for (const auto& l : all)
    if (l.result.normalization != all.front().result.normalization)
      throw forcenet::InputError(l.name + " has " +
                                 (l.result.normalization == ft::Normalization::Mean ? "mean-normalised" : "raw") +
                                 " forces but " + all.front().name + " does not: compare like with like (--normalize)");
}

const ft::Diagram& diagram_of(const Loaded& l, int k) {
  if (k >= static_cast<int>(l.result.diagrams.size()))
    throw forcenet::InputError(l.name + ": has no H" + std::to_string(k) + " diagram (it goes up to H" +
                               std::to_string(static_cast<int>(l.result.diagrams.size()) - 1) + ")");
  return l.result.diagram(k);
}

void run_pair(Options& o) {
  const std::vector<Loaded> all{load(o.inputs[0], o), load(o.inputs[1], o)};
  check_comparable(all);
  const auto options = distance_options(o);
  std::vector<int> dims;
  if (o.hom_dim >= 0) {
    dims.push_back(o.hom_dim);
  } else {
    const auto n = std::min(all[0].result.diagrams.size(), all[1].result.diagrams.size());
    for (std::size_t k = 0; k < n; ++k) dims.push_back(static_cast<int>(k));
  }
  std::vector<double> values;
  for (int k : dims) {
    const auto& a = diagram_of(all[0], k);
    const auto& b = diagram_of(all[1], k);
    values.push_back(ft::diagram_distance(a, b, options));
    // The first `inf` a newcomer meets: say why, and what else there is.
    if (std::isinf(values.back()) && options.essential == ft::EssentialPolicy::Match &&
        a.essential.size() != b.essential.size())
      std::fprintf(stderr,
                   "pd-tool distance: note: H%d is inf: %zu essential classes against %zu cannot be matched "
                   "(--essential match, the default); --essential cap compares each as the point (birth, 0)\n",
                   k, a.essential.size(), b.essential.size());
  }
  write_output(o.output, [&](std::ostream& out) {
    out << "dim,distance\n";
    for (std::size_t i = 0; i < dims.size(); ++i) out << dims[i] << ',' << number(values[i]) << '\n';
  });
}

void run_matrix(Options& o) {
  std::vector<Loaded> all;
  for (const auto& f : o.inputs) all.push_back(load(f, o));
  check_comparable(all);
  const int k = o.hom_dim >= 0 ? o.hom_dim : 0;
  std::vector<ft::Diagram> diagrams;
  for (const auto& l : all) diagrams.push_back(diagram_of(l, k));
  std::vector<ft::Distance> matrix;
  tbb::task_arena arena(thread_count(o.jobs));
  arena.execute([&] { matrix = ft::distance_matrix(diagrams, distance_options(o), o.jobs != 1); });
  const std::size_t n = all.size();
  if (o.essential != "cap" && std::any_of(matrix.begin(), matrix.end(), [](double d) { return std::isinf(d); }))
    std::fprintf(stderr,
                 "pd-tool distance: note: an inf is a pair whose numbers of essential H%d classes differ "
                 "(--essential match, the default); --essential cap compares each as the point (birth, 0)\n",
                 k);
  write_output(o.output, [&](std::ostream& out) {
    out << "file";
    for (const auto& l : all) out << ',' << csv_quoted(l.name);
    out << '\n';
    for (std::size_t i = 0; i < n; ++i) {
      out << csv_quoted(all[i].name);
      for (std::size_t j = 0; j < n; ++j) out << ',' << number(matrix[i * n + j]);
      out << '\n';
    }
  });
}

// Any snapshot source pd-tool reads (docs/lammps.md): a directory of contact
// files in natural order of their names, a directory of LAMMPS dump local
// files, one multi-timestep dump, a MercuryDPM .fstat file.
void run_series(Options& o) {
  NetworkOptions run = o.network;
  run.file = o.series;
  const auto source = open_source(run);
  const auto backend = ft::make_backend(o.network.backend);
  auto filtration = filtration_options(o.network);
  if (o.hom_dim >= 0) filtration.max_hom = o.hom_dim;
  const auto rows = ft::distance_series(*source, filtration, *backend, distance_options(o));
  std::vector<int> dims;
  const std::size_t n = rows.front().to_first.size();
  for (std::size_t k = 0; k < n; ++k)
    if (o.hom_dim < 0 || static_cast<int>(k) == o.hom_dim) dims.push_back(static_cast<int>(k));
  write_output(o.output, [&](std::ostream& out) {
    out << "index,file";
    for (int k : dims) out << ",H" << k << "_previous,H" << k << "_first";
    out << '\n';
    for (const auto& r : rows) {
      out << r.index << ',' << csv_quoted(r.label);
      for (int k : dims) {
        const auto kk = static_cast<std::size_t>(k);
        out << ',' << (r.to_previous.empty() ? std::string() : number(r.to_previous[kk])) << ','
            << number(r.to_first[kk]);
      }
      out << '\n';
    }
  });
}

}  // namespace

void add_distance_command(CLI::App& app) {
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand(
      "distance",
      "Bottleneck or Wasserstein distance between diagrams (contact files or diagram JSON): "
      "two inputs give CSV dim,distance; more inputs (or --matrix) the pairwise matrix; --series DIR "
      "the distances along a run");
  cmd->add_option("INPUTS", o->inputs, "Contact files or diagram JSON files (pd-tool diagrams output)");
  cmd->add_option("--series", o->series,
                  "A run: a directory of contact files (natural order of names) or LAMMPS dumps, a multi-timestep "
                  "dump or .fstat file; distance of each snapshot to the previous and to the first, as CSV");
  cmd->add_flag("--matrix", o->matrix, "Pairwise matrix even for two inputs");
  cmd->add_option("--hom-dim", o->hom_dim,
                  "Homology dimension to compare (default: every dimension; 0 for a matrix)")
      ->check(CLI::Range(0, 2));
  cmd->add_option("--metric", o->metric, "Distance")
      ->check(CLI::IsMember(forcenet::frontend::choices::metric))
      ->capture_default_str();
  add_wasserstein_p_option(*cmd, o->p, o->p_given);
  cmd->add_option("--essential", o->essential,
                  "Essential classes: matched among themselves by birth (match; infinite if their numbers "
                  "differ) or taken as points (b, 0) (cap)")
      ->check(CLI::IsMember(forcenet::frontend::choices::essential))
      ->capture_default_str();
  add_jobs_option(*cmd, o->jobs, "Threads of a matrix");
  add_output_option(*cmd, o->output);

  // For contact-file inputs, the options of every subcommand (each input
  // finds its own companion positions; --hom-dim stands for --max-hom).
  auto& n = o->network;
  add_network_options(*cmd, n);
  for (const char* name : {"FILE", "--positions", "--max-hom"}) cmd->remove_option(cmd->get_option(name));

  cmd->callback([o] {
    struct PrintTimes {
      Options& o;
      ~PrintTimes() {
        if (o.network.timing) o.totals.print("distance");
      }
    } print_times{*o};
    if (!o->series.empty()) {
      if (!o->inputs.empty()) throw forcenet::InputError("give either --series DIR or input files, not both");
      run_series(*o);
    } else if (o->inputs.size() < 2) {
      throw forcenet::InputError("distance needs at least two inputs (or --series DIR)");
    } else if (o->inputs.size() == 2 && !o->matrix) {
      run_pair(*o);
    } else {
      run_matrix(*o);
    }
  });
}

}  // namespace pdtool
