// Persistence, its measures, network statistics, distances and
// representatives, and reading any input pd-tool reads. The GIL is released
// around every library call that may take long, so Python threads run them
// on several cores at once.
#include <chrono>
#include <cstdio>
#include <cmath>
#include <limits>
#include <filesystem>
#include <mutex>
#include <optional>
#include <sstream>

#include "bindings.hpp"
#include "forcenet/error.hpp"
#include "forcenet/frontend/options.hpp"
#include "forcenet/frontend/tables.hpp"
#include "forcenet/frontend/thresholds.hpp"
#include "forcenet/io/contact_file.hpp"
#include "forcenet/io/csv_table.hpp"
#include "forcenet/io/diagram_file.hpp"
#include "forcenet/io/input_file.hpp"
#include "forcenet/io/mercury.hpp"
#include "forcenet/io/snapshot_sources.hpp"
#include "forcenet/topology/distance.hpp"
#include "forcenet/topology/measures.hpp"
#include "forcenet/topology/persistence.hpp"
#include "forcenet/topology/representatives.hpp"
#include "forcenet/topology/resources.hpp"

namespace forcenet::python {

namespace {

std::string one_of(const std::string& option, const std::string& value, std::initializer_list<const char*> allowed) {
  return frontend::one_of(option, value, std::vector<std::string>(allowed.begin(), allowed.end()),
                          frontend::Naming::Python);
}

}  // namespace

void reject_keywords(const py::kwargs& extra, const std::string& function) {
  for (auto item : extra)
    throw py::type_error(function + "() got an unexpected keyword argument '" + py::str(item.first).cast<std::string>() +
                         "'");
}

frontend::FiltrationChoice filtration_choice(const std::string& normalize, const std::string& rattlers,
                                            const std::string& three_cycles, int dim, const std::optional<int>& max_hom,
                                            const std::optional<int>& max_simplex_dim, const std::string& memory_budget) {
  frontend::FiltrationChoice c;
  c.normalize = normalize;
  c.rattlers = rattlers;
  c.three_cycles = three_cycles;
  c.dim = dim;
  c.max_hom = max_hom;
  c.max_simplex_dim = max_simplex_dim;
  c.memory_budget = memory_budget;
  return c;
}

ft::FiltrationOptions filtration_options(const std::string& normalize, const std::string& rattlers,
                                         const std::string& three_cycles, int dim, const std::optional<int>& max_hom,
                                         const std::optional<int>& max_simplex_dim, const std::string& memory_budget) {
  return frontend::filtration_options(
      filtration_choice(normalize, rattlers, three_cycles, dim, max_hom, max_simplex_dim, memory_budget),
      frontend::Naming::Python);
}

namespace {

using Result = ft::PersistenceResult;
using ResultPtr = std::shared_ptr<Result>;
using NetworkPtr = std::shared_ptr<ft::ContactNetwork>;

std::unique_ptr<ft::PersistenceBackend> backend_of(const std::string& name) {
  try {
    return ft::make_backend(name);
  } catch (const InputError& e) {
    throw InputError(std::string("backend: ") + e.what());
  }
}

ResultPtr persistence(const NetworkPtr& network, const std::string& normalize, const std::string& rattlers,
                      const std::string& three_cycles, const std::optional<int>& max_hom,
                      const std::optional<int>& max_simplex_dim, const std::string& backend_name, int dim,
                      const std::string& memory_budget) {
  const auto options = filtration_options(normalize, rattlers, three_cycles, dim, max_hom, max_simplex_dim,
                                          memory_budget);
  const auto backend = backend_of(backend_name);
  auto result = std::make_shared<Result>();
  py::gil_scoped_release unlocked;
  // The library's one-call form keeps its graph and scratch arrays per thread,
  // so repeated calls from one Python thread touch no fresh memory.
  *result = ft::compute_persistence(*network, options, *backend);
  return result;
}

// The in-process C++ time of persistence() without Python around it: best of
// `repeats` runs of the same calls (apps/bench/python_bench.py compares).
double time_persistence(const NetworkPtr& network, const std::string& backend_name, int repeats) {
  const auto backend = backend_of(backend_name);
  const ft::FiltrationOptions options;
  py::gil_scoped_release unlocked;
  double best = INFINITY;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto result = ft::compute_persistence(*network, options, *backend);
    (void)result;
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return best;
}

std::string number(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", x);
  return text;
}

// A diagram from arrays: `pairs` an (n, 2) array of (birth, death) rows and
// `essential` the births of classes that never die. superlevel: forcenet's
// layout (birth > death; a death of -inf is an essential class); else the
// sublevel layout of ripser.py and persim (birth < death, +inf deaths), read
// as the sublevel filtration in -force: every value is negated. A row of
// zero length is dropped, as persistence drops them. `name` starts messages.
ft::Diagram make_diagram(const py::object& pairs, const py::object& essential, int dim, bool superlevel,
                         const std::string& name) {
  if (dim < 0 || dim > 3) throw InputError(name + ": dim must be a homology dimension 0..3, got " + std::to_string(dim));
  ft::Diagram d;
  d.dim = dim;
  const auto a = py::array_t<double, py::array::forcecast>::ensure(pairs);
  if (!a) throw InputError(name + ": expected an (n, 2) array of (birth, death) rows");
  const bool empty = a.size() == 0 && a.ndim() <= 2;
  if (!empty && (a.ndim() != 2 || a.shape(1) != 2)) {
    std::string shape;
    for (py::ssize_t k = 0; k < a.ndim(); ++k) shape += (k ? ", " : "") + std::to_string(a.shape(k));
    throw InputError(name + ": expected an (n, 2) array of (birth, death) rows, got shape (" + shape +
                     (a.ndim() == 1 ? "," : "") + ")");
  }
  const double sign = superlevel ? 1.0 : -1.0;
  if (!empty) {
    const auto v = a.unchecked<2>();
    for (py::ssize_t k = 0; k < v.shape(0); ++k) {
      const double b = v(k, 0), e = v(k, 1);
      const std::string where = name + "[" + std::to_string(k) + "]: ";
      if (std::isnan(b) || std::isnan(e)) throw InputError(where + "NaN in a (birth, death) row");
      if (!std::isfinite(b)) throw InputError(where + "birth " + number(b) + " is not finite");
      const double never = superlevel ? -INFINITY : INFINITY;
      if (e == never) {
        d.essential.push_back(sign * b);
        continue;
      }
      if (!std::isfinite(e))
        throw InputError(where + "death " + number(e) + ": a class that never dies has death " +
                         (superlevel ? "-inf in forcenet's layout (superlevel=True)"
                                     : "+inf in the sublevel layout (superlevel=False)"));
      if (superlevel && b < e)
        throw InputError(where + "birth " + number(b) + " is below death " + number(e) +
                         ": forcenet's layout has birth > death (for ripser.py or persim diagrams pass superlevel=False)");
      if (!superlevel && b > e)
        throw InputError(where + "birth " + number(b) + " is above death " + number(e) +
                         ": the sublevel layout (superlevel=False) has birth < death");
      if (b != e) d.pairs.push_back({sign * b, sign * e});
    }
  }
  const auto ess = py::array_t<double, py::array::forcecast>::ensure(essential);
  if (!ess || ess.ndim() > 1) throw InputError(name + ": essential: expected a 1-D array of births");
  const auto count = ess.ndim() == 0 ? py::ssize_t{1} : ess.shape(0);
  for (py::ssize_t k = 0; k < count; ++k) {
    const double b = ess.data()[k];
    if (!std::isfinite(b))
      throw InputError(name + ": essential[" + std::to_string(k) + "]: birth " + number(b) + " is not finite");
    d.essential.push_back(sign * b);
  }
  d.canonicalize();
  return d;
}

// A result holding given diagrams (H0, H1, ... in list order), for the measures and distances.
std::shared_ptr<ft::PersistenceResult> result_of(const std::vector<ft::Diagram>& diagrams) {
  auto r = std::make_shared<ft::PersistenceResult>();
  r->diagrams = diagrams;
  for (std::size_t k = 0; k < r->diagrams.size(); ++k) r->diagrams[k].dim = static_cast<int>(k);
  r->dim = 0;
  r->max_hom = static_cast<int>(diagrams.size()) - 1;
  r->backend = "given";
  return r;
}

py::array_t<double> pairs_array(const ft::Diagram& d, double sign) {
  py::array_t<double> a({static_cast<py::ssize_t>(d.pairs.size()), py::ssize_t{2}});
  auto out = a.mutable_unchecked<2>();
  for (std::size_t k = 0; k < d.pairs.size(); ++k) {
    out(static_cast<py::ssize_t>(k), 0) = sign * d.pairs[k].birth;
    out(static_cast<py::ssize_t>(k), 1) = sign * d.pairs[k].death;
  }
  return a;
}

// ripser.py's layout: one (n, 2) array per dimension, essential classes last.
py::list dgms(const Result& r, bool negate, const std::string& essential) {
  one_of("essential", essential, {"inf", "zero", "drop"});
  const double sign = negate ? -1.0 : 1.0;
  py::list out;
  for (const auto& d : r.diagrams) {
    const std::size_t extra = essential == "drop" ? 0 : d.essential.size();
    py::array_t<double> a({static_cast<py::ssize_t>(d.pairs.size() + extra), py::ssize_t{2}});
    auto o = a.mutable_unchecked<2>();
    std::size_t row = 0;
    for (const auto& p : d.pairs) {
      o(static_cast<py::ssize_t>(row), 0) = sign * p.birth;
      o(static_cast<py::ssize_t>(row++), 1) = sign * p.death;
    }
    // An essential class never dies: +inf in the negated (sublevel) picture,
    // or the t = 0 of every measure (docs/conventions.md).
    for (std::size_t k = 0; k < extra; ++k) {
      o(static_cast<py::ssize_t>(row), 0) = sign * d.essential[k];
      o(static_cast<py::ssize_t>(row++), 1) =
          essential == "zero" ? 0.0 : (negate ? INFINITY : -INFINITY);
    }
    out.append(std::move(a));
  }
  return out;
}

std::string to_json(const Result& r) {
  std::ostringstream out;
  io::write_diagrams(out, r, io::DiagramFormat::Json);
  return out.str();
}

// thresholds=: a spec string (forcenet::frontend::parse_thresholds, as
// pd-tool's -t) or numbers, which follow the same rules.
std::vector<double> thresholds_of(const py::object& spec) {
  if (py::isinstance<py::str>(spec)) return frontend::parse_thresholds(spec.cast<std::string>(), "thresholds");
  std::vector<double> t;
  const auto a = py::array_t<double, py::array::forcecast>::ensure(spec);
  if (!a || a.ndim() > 1) throw InputError("thresholds: expected numbers or 'START:STOP:STEP'");
  const auto n = a.ndim() == 0 ? 1 : a.shape(0);
  for (py::ssize_t k = 0; k < n; ++k) t.push_back(a.data()[k]);
  frontend::check_thresholds(t, "thresholds");
  return t;
}

py::array_t<std::int64_t> betti(const Result& r, const py::object& thresholds) {
  const auto t = thresholds_of(thresholds);
  const auto k = static_cast<py::ssize_t>(r.diagrams.size());
  py::array_t<std::int64_t> a({static_cast<py::ssize_t>(t.size()), k});
  auto out = a.mutable_unchecked<2>();
  for (py::ssize_t d = 0; d < k; ++d) {
    const auto b = ft::betti_numbers(r.diagrams[static_cast<std::size_t>(d)], t);
    for (std::size_t row = 0; row < t.size(); ++row) out(static_cast<py::ssize_t>(row), d) = static_cast<std::int64_t>(b[row]);
  }
  return a;
}

const ft::Diagram& diagram_of(const Result& r, int k, const std::string& name) {
  if (k < 0 || k >= static_cast<int>(r.diagrams.size()))
    throw InputError(name + " has no H" + std::to_string(k) + " diagram (it goes up to H" +
                     std::to_string(static_cast<int>(r.diagrams.size()) - 1) + ")");
  return r.diagram(k);
}

py::dict bins(const Result& r, int hom_dim, double rough_max_lifespan, double medium_min_birth,
              double strong_min_birth) {
  ft::BinEdges e{rough_max_lifespan, medium_min_birth, strong_min_birth};
  const auto b = ft::persistence_bins(diagram_of(r, hom_dim, "hom_dim: the result"), e);
  py::dict d;
  d["rough"] = b.rough;
  d["weak"] = b.weak;
  d["medium"] = b.medium;
  d["strong"] = b.strong;
  return d;
}

// A table as NumPy columns named as pd-tool's CSV names them: counts as
// int64, numbers as float64 with NaN where the CSV leaves a field empty (a
// mean or ratio over nothing), texts as a str array.
template <class Row>
py::dict columns_of(const std::vector<frontend::Column<Row>>& columns, const std::vector<Row>& rows) {
  const auto n = static_cast<py::ssize_t>(rows.size());
  const auto nan = std::numeric_limits<double>::quiet_NaN();
  py::dict d;
  for (const auto& c : columns) {
    if (c.kind == frontend::CellKind::Count) {
      py::array_t<std::int64_t> a(n);
      for (py::ssize_t k = 0; k < n; ++k)
        a.mutable_data()[k] = static_cast<std::int64_t>(std::get<std::size_t>(c.get(rows[static_cast<std::size_t>(k)])));
      d[c.name] = a;
    } else if (c.kind == frontend::CellKind::Number) {
      py::array_t<double> a(n);
      for (py::ssize_t k = 0; k < n; ++k)
        a.mutable_data()[k] = std::get<std::optional<double>>(c.get(rows[static_cast<std::size_t>(k)])).value_or(nan);
      d[c.name] = a;
    } else {
      py::list text;
      for (const auto& r : rows) text.append(std::get<std::string>(c.get(r)));
      d[c.name] = py::module_::import("numpy").attr("array")(text);
    }
  }
  return d;
}

ft::StatsGraph stats_graph(const NetworkPtr& network, const std::string& walls, const std::string& normalize,
                           const std::string& rattlers, int dim) {
  const auto o = frontend::stats_options(
      filtration_choice(normalize, rattlers, frontend::defaults::three_cycles, dim, std::nullopt, std::nullopt, "0"),
      walls, frontend::Naming::Python);
  py::gil_scoped_release unlocked;
  return ft::build_stats_graph(*network, o);
}

// Columns named as pd-tool stats names them.
py::dict stats(const NetworkPtr& network, const py::object& thresholds, const std::string& walls,
               const std::string& normalize, const std::string& rattlers, int dim) {
  const auto t = thresholds_of(thresholds);
  const auto g = stats_graph(network, walls, normalize, rattlers, dim);
  ft::ContactNumber z;
  std::vector<ft::ClusterSummary> rows;
  {
    py::gil_scoped_release unlocked;
    z = ft::contact_number(g);
    rows = ft::cluster_summaries(g, t);
  }
  return columns_of(frontend::stats_columns(), frontend::stats_rows(rows, z));
}

py::dict pdf(const NetworkPtr& network, std::size_t bins, const std::optional<std::pair<double, double>>& range,
             const std::string& normalize, const std::string& rattlers, int dim) {
  ft::HistogramOptions o;
  o.bins = bins;
  if (range) {
    if (!(range->first < range->second)) throw InputError("range: LO must be below HI");
    o.lo = range->first;
    o.hi = range->second;
  }
  const auto g = stats_graph(network, frontend::defaults::walls, normalize, rattlers, dim);
  const auto h = ft::force_pdf(g, o);
  return columns_of(frontend::pdf_columns(), frontend::pdf_rows(h));
}

py::object distance(const Result& a, const Result& b, const std::string& metric, double p,
                    const std::optional<int>& hom_dim, const std::string& essential, bool like_with_like) {
  if (like_with_like && a.normalization != b.normalization)
    throw InputError("the first has " + std::string(a.normalization == ft::Normalization::Mean ? "mean-normalised" : "raw") +
                     " forces but the second does not: compare like with like (normalize)");
  ft::DistanceOptions o;
  o.metric = frontend::one_of("metric", metric, frontend::choices::metric, frontend::Naming::Python) == "wasserstein" ? ft::Metric::Wasserstein
                                                                                     : ft::Metric::Bottleneck;
  o.p = p;
  o.essential = frontend::one_of("essential", essential, frontend::choices::essential, frontend::Naming::Python) == "cap" ? ft::EssentialPolicy::Cap
                                                                         : ft::EssentialPolicy::Match;
  if (o.metric == ft::Metric::Wasserstein && !(p >= 1 && std::isfinite(p)))
    throw InputError("p must be a finite number >= 1, got " + std::to_string(p));
  if (hom_dim) {
    const auto& da = diagram_of(a, *hom_dim, "hom_dim: a");
    const auto& db = diagram_of(b, *hom_dim, "hom_dim: b");
    double v = 0;
    {
      py::gil_scoped_release unlocked;
      v = ft::diagram_distance(da, db, o);
    }
    return py::float_(v);
  }
  std::vector<double> values(std::min(a.diagrams.size(), b.diagrams.size()));
  {
    py::gil_scoped_release unlocked;
    for (std::size_t k = 0; k < values.size(); ++k) values[k] = ft::diagram_distance(a.diagrams[k], b.diagrams[k], o);
  }
  return to_numpy(values);
}

py::dict locate(const NetworkPtr& network, int hom_dim, const std::optional<std::vector<std::size_t>>& points,
                std::size_t top, const std::string& normalize, const std::string& rattlers,
                const std::string& three_cycles, int dim) {
  if (hom_dim != 0 && hom_dim != 1) throw InputError("hom_dim must be 0 (clusters) or 1 (loops), got " + std::to_string(hom_dim));
  if (points && top > 0) throw InputError("give point or top, not both");
  if ((!points || points->empty()) && top == 0) throw InputError("give point=I or top=N");
  const auto options = filtration_options(normalize, rattlers, three_cycles, dim, hom_dim, std::nullopt, "0");
  struct Point {
    std::size_t index;
    ft::DiagramPoint point;
    std::vector<ParticleId> a, b;
  };
  std::vector<Point> found;
  ft::FilteredGraph graph;
  std::size_t size = 0;
  {
    py::gil_scoped_release unlocked;
    graph = ft::build_filtration(*network, options);
    const ft::Representatives reps(graph);
    size = reps.size(hom_dim);
    const auto indices = top > 0 ? reps.top(hom_dim, top) : *points;
    for (std::size_t index : indices) {
    Point p{index, reps.point(hom_dim, index), {}, {}};
    if (hom_dim == 0) {
      const auto r = reps.cluster(index);
      p.a = original_ids(*network, r.at_birth);
      p.b = original_ids(*network, r.before_death);
      std::sort(p.a.begin(), p.a.end());
      std::sort(p.b.begin(), p.b.end());
    } else {
      p.a = original_ids(*network, reps.cycle(index).cycle);
    }
    found.push_back(std::move(p));
    }
  }
  py::dict j;
  j["dim"] = hom_dim;
  j["normalization"] = graph.normalization == ft::Normalization::Mean ? "mean" : "none";
  j["mean_force"] = graph.contacts ? py::object(py::float_(graph.mean_force)) : py::object(py::none());  // as pd-tool: null
  j["diagram_size"] = size;
  py::list list;
  for (const auto& p : found) {
    py::dict pj;
    pj["index"] = p.index;
    pj["birth"] = p.point.birth;
    // as in pd-tool locate (schema 2): an essential class never dies, so None
    pj["death"] = p.point.essential ? py::object(py::none()) : py::object(py::float_(p.point.death));
    pj["essential"] = p.point.essential;
    pj["persistence"] = p.point.essential ? py::object(py::none()) : py::object(py::float_(p.point.persistence()));
    if (hom_dim == 0) {
      pj["cluster_at_birth"] = to_numpy(p.a);
      pj["cluster_before_death"] = to_numpy(p.b);
    } else {
      pj["cycle"] = to_numpy(p.a);
    }
    list.append(std::move(pj));
  }
  j["points"] = list;
  return j;
}

// --- reading (the only place the package calls io's readers) -----------------------

struct ReadOptions {
  io::SourceOptions source;
  std::string file;
  std::optional<io::ContactColumns> columns;  // columns=: a contact table with a header
};

std::vector<std::string> strings(const py::handle& v, const std::string& name) {
  if (py::isinstance<py::str>(v)) {
    std::vector<std::string> out;
    std::stringstream in(v.cast<std::string>());
    std::string part;
    while (std::getline(in, part, ',')) out.push_back(part);
    return out;
  }
  try {
    return v.cast<std::vector<std::string>>();
  } catch (const py::cast_error&) {
    throw InputError(name + ": expected a string or a list of strings");
  }
}

// lammps_wall / fstat_wall: {"y-": "f_floor"} or ["y-=f_floor", ...].
std::vector<std::pair<std::string, std::string>> assignments(const py::handle& v, const std::string& option) {
  std::vector<std::pair<std::string, std::string>> out;
  if (py::isinstance<py::dict>(v)) {
    for (auto [k, x] : v.cast<py::dict>()) out.emplace_back(py::str(k).cast<std::string>(), py::str(x).cast<std::string>());
    return out;
  }
  for (const auto& text : strings(v, option)) out.push_back(frontend::split_assignment(text, option));
  return out;
}

ReadOptions read_options(const std::string& path, const py::dict& kw) {
  ReadOptions r;
  r.file = path;
  frontend::SourceChoice c;
  for (auto [key_h, v] : kw) {
    const auto key = py::str(key_h).cast<std::string>();
    if (v.is_none()) continue;
    if (key == "positions") c.positions = py::str(v).cast<std::string>();
    else if (key == "no_positions") c.no_positions = v.cast<bool>();
    else if (key == "atoms") c.atoms = py::str(v).cast<std::string>();
    else if (key == "dim") c.dim = v.cast<int>();
    else if (key == "lammps_id1") c.lammps_id1 = v.cast<std::string>();
    else if (key == "lammps_id2") c.lammps_id2 = v.cast<std::string>();
    else if (key == "lammps_force") c.lammps_force = v.cast<std::string>();
    else if (key == "lammps_normal") c.lammps_normal = v.cast<std::string>();
    else if (key == "lammps_tangential") c.lammps_tangential = strings(v, key);
    else if (key == "lammps_wall") {
      for (auto& w : assignments(v, key)) c.lammps_walls.push_back(std::move(w));
    } else if (key == "fstat_wall") {
      for (auto& w : assignments(v, key)) c.fstat_walls.push_back(std::move(w));
    } else if (key == "fstat_normal") {
      if (!py::isinstance<py::str>(v)) throw InputError(key + ": expected total, signed, clip or refuse");
      c.fstat_normal = v.cast<std::string>();
    } else if (key == "fstat_noncontact") {
      if (!py::isinstance<py::str>(v)) throw InputError(key + ": expected drop or keep");
      c.fstat_noncontact = v.cast<std::string>();
    } else if (key == "columns") {
      // {"i": "a", "j": "b", "force": "fn"}, "i=a,j=b,force=fn" or ["i=a", ...].
      std::vector<std::string> entries;
      if (py::isinstance<py::dict>(v)) {
        for (auto [k, x] : v.cast<py::dict>())
          entries.push_back(py::str(k).cast<std::string>() + "=" + py::str(x).cast<std::string>());
      } else {
        entries = strings(v, key);
      }
      r.columns = io::parse_contact_columns(entries, key);
    } else {
      throw InputError("unknown option '" + key + "'");
    }
  }
  r.source = frontend::source_options(c, frontend::Naming::Python);
  return r;
}

py::dict meta_of(const ft::Snapshot& s) {
  py::dict m;
  m["label"] = s.label;
  m["step"] = s.step ? py::object(py::int_(*s.step)) : py::object(py::none());
  m["time"] = s.time ? py::object(py::float_(*s.time)) : py::object(py::none());
  m["packing_fraction"] = s.packing_fraction ? py::object(py::float_(*s.packing_fraction)) : py::object(py::none());
  m["realization"] = s.realization ? py::object(py::int_(*s.realization)) : py::object(py::none());
  if (s.box) {
    m["box"] = py::make_tuple(std::vector<double>(s.box->lo.begin(), s.box->lo.end()),
                              std::vector<double>(s.box->hi.begin(), s.box->hi.end()));
  } else {
    m["box"] = py::none();
  }
  return m;
}

py::object wrap(ft::Snapshot&& s) {
  py::dict meta = meta_of(s);
  py::object net = py::cast(std::make_shared<ft::ContactNetwork>(std::move(s.network)));
  net.attr("meta") = meta;
  return net;
}

// pd-tool's rule for one network: a contact file keeps the contact reader's
// own messages; a LAMMPS dump or .fstat must hold exactly one snapshot.
py::object read(const std::string& path, const py::dict& kw) {
  const auto o = read_options(path, kw);
  ft::Snapshot snap;
  {
    py::gil_scoped_release unlocked;
    std::error_code ec;
    const bool external = std::filesystem::is_regular_file(path, ec) &&
                          io::detect_source_kind(path) != io::SourceKind::ContactFile;
    if (o.columns && external)
      throw InputError("columns: reads one contact table, not a LAMMPS or .fstat file");
    if (o.columns) {
      std::optional<std::filesystem::path> positions = o.source.positions;
      if (!positions && !o.source.no_positions) positions = io::companion_positions(path);
      snap.network = io::read_contact_table(path, *o.columns, positions);
      snap.label = io::input_name(path);
    } else if (!external) {
      std::optional<std::filesystem::path> positions = o.source.positions;
      if (!positions && !o.source.no_positions) positions = io::companion_positions(path);
      snap = io::read_contact_snapshot(path, positions);
    } else {
      auto source = io::open_snapshot_source(path, o.source);
      auto first = source->next();
      if (!first) throw ParseError(path, 0, "holds no snapshot");
      if (auto second = source->next())
        throw ParseError(path, 0, "holds more than one snapshot (" + first->label + ", " + second->label +
                                      ", ...); forcenet.snapshots walks them all");
      snap = std::move(*first);
    }
  }
  return wrap(std::move(snap));
}

class Snapshots {
public:
  Snapshots(const std::string& path, const py::dict& kw) {
    const auto o = read_options(path, kw);
    // As pd-tool series refuses --columns: a table is one network.
    if (o.columns) throw InputError("columns: reads one contact table (forcenet.read), not a series");
    py::gil_scoped_release unlocked;
    source_ = io::open_snapshot_source(path, o.source);
  }
  py::tuple next() {
    std::optional<ft::Snapshot> s;
    {
      py::gil_scoped_release unlocked;
      // Without the GIL two threads could share one iterator: one reads at a time.
      const std::lock_guard<std::mutex> lock(mutex_);
      s = source_->next();
    }
    if (!s) throw py::stop_iteration();
    py::object key = s->step ? py::object(py::int_(*s->step))
                   : s->time ? py::object(py::float_(*s->time))
                             : py::object(py::int_(index_));
    ++index_;
    return py::make_tuple(key, wrap(std::move(*s)));
  }

private:
  std::unique_ptr<ft::SnapshotSource> source_;
  std::mutex mutex_;
  std::size_t index_ = 0;
};

// A numeric table (compress-demo's and the ensemble's CSV files): numeric
// columns as float64 with NaN for empty fields, the others as strings.
py::dict read_table(const std::string& path) {
  io::CsvTable t;
  {
    py::gil_scoped_release unlocked;
    t = io::read_csv_table(path);
  }
  py::dict d;
  const auto np = py::module_::import("numpy");
  for (std::size_t c = 0; c < t.columns().size(); ++c) {
    const auto& name = t.columns()[c];
    try {
      d[py::str(name)] = to_numpy(t.numbers(name));
    } catch (const ParseError&) {
      py::list text;
      for (std::size_t r = 0; r < t.row_count(); ++r) text.append(t.text(r, c));
      d[py::str(name)] = np.attr("array")(text, py::arg("dtype") = "str");
    }
  }
  return d;
}

}  // namespace

void bind_analysis(py::module_& m) {
  py::class_<ft::Diagram>(m, "Diagram", R"(One persistence diagram (docs/python.md, "Diagrams from anywhere").

Diagram(pairs, essential=(), *, dim=0, superlevel=True)

pairs: an (n, 2) array of (birth, death) rows; essential: the births of the
classes that never die. superlevel=True is forcenet's layout (birth > death,
a death of -inf also marks an essential class); superlevel=False the sublevel
layout of ripser.py and persim (birth < death, +inf deaths), read as the
sublevel filtration in -force, so every value is negated. Rows of zero length
are dropped; the diagram is kept in forcenet's canonical order. dim: the
homology dimension (for the repr; in a list, the position decides).

Members: pairs, essential (NumPy arrays, forcenet's layout), dim, len().)")
      .def(py::init([](const py::object& pairs, const py::object& essential, const py::object& dim,
                       const py::object& superlevel, const py::kwargs& extra) {
             reject_keywords(extra, "Diagram");
             if (!py::isinstance<py::int_>(dim) || py::isinstance<py::bool_>(dim))
               throw InputError("dim: expected a whole number 0..3, got " + py::repr(dim).cast<std::string>());
             if (!py::isinstance<py::bool_>(superlevel))
               throw InputError("superlevel: expected True or False, got " + py::repr(superlevel).cast<std::string>());
             return make_diagram(pairs, essential, dim.cast<int>(), superlevel.cast<bool>(), "pairs");
           }),
           py::arg("pairs"), py::arg("essential") = py::tuple(), py::kw_only(), py::arg("dim") = 0,
           py::arg("superlevel") = true)
      .def_readonly("dim", &ft::Diagram::dim)
      .def_property_readonly("pairs", [](const ft::Diagram& d) { return pairs_array(d, 1.0); })
      .def_property_readonly("essential", [](const ft::Diagram& d) { return to_numpy(d.essential); })
      .def("__len__", &ft::Diagram::size)
      .def("__repr__", [](const ft::Diagram& d) {
        return "<forcenet.Diagram H" + std::to_string(d.dim) + ": " + std::to_string(d.pairs.size()) + " pairs, " +
               std::to_string(d.essential.size()) + " essential>";
      });

  py::class_<Result, ResultPtr>(m, "PersistenceResult",
                                R"(What forcenet.persistence returns (docs/python.md, "Persistence").

diagrams: one Diagram per homology dimension 0..max_hom; dgms(): the same in
the layout of ripser.py and persim; to_json(): the bytes of pd-tool diagrams
--format json; and the run's figures: dim, max_hom, backend, normalization,
mean_force, scale, particles, contacts, wall_contacts, rattlers_removed,
vertices, edges, simplices.)")
      .def_property_readonly("diagrams",
                             [](py::object self) {
                               auto& r = self.cast<Result&>();
                               py::list out;
                               for (auto& d : r.diagrams)
                                 out.append(py::cast(&d, py::return_value_policy::reference_internal, self));
                               return out;
                             })
      .def("dgms",
           [](const Result& r, const py::object& negate, const std::string& essential, const py::kwargs& extra) {
             reject_keywords(extra, "dgms");
             if (!py::isinstance<py::bool_>(negate))
               throw InputError("negate: expected True or False, got " + py::repr(negate).cast<std::string>());
             return dgms(r, negate.cast<bool>(), essential);
           },
           py::arg("negate") = true, py::arg("essential") = "inf",
           "ripser.py/persim layout: one (n, 2) array per dimension. negate=True gives (-birth, -death), so "
           "birth < death as in a sublevel filtration; essential='inf' puts never-dying classes at death +inf "
           "('zero': at the t = 0 of the measures, 'drop': left out).")
      .def("to_json", &to_json, "The bytes `pd-tool diagrams --format json` writes with the same options")
      .def_readonly("dim", &Result::dim)
      .def_readonly("max_hom", &Result::max_hom)
      .def_readonly("backend", &Result::backend)
      .def_property_readonly("normalization",
                             [](const Result& r) { return r.normalization == ft::Normalization::Mean ? "mean" : "none"; })
      .def_readonly("mean_force", &Result::mean_force)
      .def_readonly("scale", &Result::scale)
      .def_readonly("particles", &Result::particles)
      .def_readonly("contacts", &Result::contacts)
      .def_readonly("wall_contacts", &Result::wall_contacts)
      .def_readonly("rattlers_removed", &Result::rattlers_removed)
      .def_readonly("vertices", &Result::vertices)
      .def_readonly("edges", &Result::edges)
      .def_readonly("simplices", &Result::simplices)
      .def("__repr__", [](const Result& r) {
        std::string s = "<forcenet.PersistenceResult " + std::to_string(r.dim) + "D, " + r.backend + ":";
        for (const auto& d : r.diagrams)
          s += " H" + std::to_string(d.dim) + " " + std::to_string(d.pairs.size()) + "+" + std::to_string(d.essential.size());
        return s + ">";
      });

  m.def("_persistence", &persistence, py::arg("network"), py::arg("normalize"), py::arg("rattlers"),
        py::arg("three_cycles"), py::arg("max_hom"), py::arg("max_simplex_dim"), py::arg("backend"), py::arg("dim"),
        py::arg("memory_budget"));
  m.def("_time_persistence", &time_persistence, py::arg("network"), py::arg("backend"), py::arg("repeats"));
  m.def("_betti", &betti);
  m.def("_total_persistence", [](const Result& r) {
    std::vector<double> v;
    for (const auto& d : r.diagrams) v.push_back(ft::total_persistence(d));
    return to_numpy(v);
  });
  m.def("_bins", &bins);
  m.def("_stats", &stats);
  m.def("_pdf", &pdf);
  m.def("_distance", &distance);
  m.def("_make_diagram", &make_diagram);
  m.def("_result_of", &result_of);
  m.def("_locate", &locate);
  m.def("_read", &read);
  m.def("_contacts_text", [](const ft::ContactNetwork& n, const std::string& provenance) {
    std::ostringstream o;
    io::write_contacts(o, n, provenance);
    return py::bytes(o.str());
  });
  m.def("_positions_text", [](const ft::ContactNetwork& n, const std::string& provenance) {
    if (!n.has_geometry()) throw InputError("the network has no positions and radii");
    std::ostringstream o;
    io::write_positions(o, n, provenance);
    return py::bytes(o.str());
  });
  m.def("_read_table", &read_table);
  // Every default of the keyword arguments (forcenet::frontend::defaults), for the pure-Python part.
  py::dict defaults;
  defaults["normalize"] = frontend::defaults::normalize;
  defaults["rattlers"] = frontend::defaults::rattlers;
  defaults["three_cycles"] = frontend::defaults::three_cycles;
  defaults["backend"] = std::string(ft::default_backend_name());
  defaults["memory_budget"] = frontend::defaults::memory_budget;
  defaults["thresholds"] = frontend::defaults::thresholds;
  defaults["walls"] = frontend::defaults::walls;
  defaults["pdf_bins"] = frontend::defaults::pdf_bins;
  defaults["metric"] = frontend::defaults::metric;
  defaults["p"] = frontend::defaults::wasserstein_p;
  defaults["essential"] = frontend::defaults::essential;
  const ft::BinEdges edges;  // the paper's bins (bins())
  defaults["rough_max_lifespan"] = edges.rough_max_lifespan;
  defaults["medium_min_birth"] = edges.medium_min_birth;
  defaults["strong_min_birth"] = edges.strong_min_birth;
  m.attr("_defaults") = defaults;
  m.def("backends", &ft::backend_names,
        "The names of the persistence backends this build has, the values persistence(backend=...) takes");
  py::class_<Snapshots>(m, "_Snapshots")
      .def(py::init<const std::string&, const py::dict&>())
      .def("__iter__", [](py::object self) { return self; })
      .def("__next__", &Snapshots::next);
}

}  // namespace forcenet::python
