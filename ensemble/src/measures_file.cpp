#include "forcenet/ensemble/measures_file.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "forcenet/error.hpp"

namespace forcenet::ensemble {

using nlohmann::json;

namespace {

constexpr const char* kFormat = "forcenet measures 1";

std::string exact(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

// A double as JSON: the shortest text that reads back to it (nlohmann's
// serializer), NaN as null, infinities as the strings "inf" and "-inf".
json number(double x) {
  if (std::isnan(x)) return nullptr;
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return x;
}

json numbers(std::span<const double> xs) {
  json a = json::array();
  for (double x : xs) a.push_back(number(x));
  return a;
}

struct Reader {
  const std::filesystem::path& file;
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(file.string() + ": " + what + " (a measures file: docs/ensembles.md)");
  }
  const json& at(const json& j, const char* key) const {
    if (!j.is_object() || !j.contains(key)) fail(std::string("no \"") + key + "\"");
    return j.at(key);
  }
  double real(const json& v, const char* what) const {
    if (v.is_null()) return std::numeric_limits<double>::quiet_NaN();
    if (v.is_string()) {
      if (v == "inf") return std::numeric_limits<double>::infinity();
      if (v == "-inf") return -std::numeric_limits<double>::infinity();
    }
    if (!v.is_number()) fail(std::string("\"") + what + "\" is not a number");
    return v.get<double>();
  }
  std::size_t count(const json& v, const char* what) const {
    if (!v.is_number_unsigned()) fail(std::string("\"") + what + "\" is not a count");
    return v.get<std::size_t>();
  }
  const json& array(const json& v, std::size_t n, const char* what) const {
    if (!v.is_array() || (n != kAny && v.size() != n))
      fail(std::string("\"") + what + "\" is not an array" + (n != kAny ? " of " + std::to_string(n) : std::string()));
    return v;
  }
  static constexpr std::size_t kAny = std::numeric_limits<std::size_t>::max();
};

// The plain fields of a snapshot's and of a threshold's measures, by their
// names in the file: the writer and the reader go through the same lists.
struct RealField {
  const char* name;
  double SnapshotMeasures::*member;
};
constexpr RealField kSnapshotReals[] = {
    {"rho", &SnapshotMeasures::rho},
    {"target_rho", &SnapshotMeasures::target_rho},
    {"pressure", &SnapshotMeasures::pressure},
    {"force_unit_si", &SnapshotMeasures::force_unit_si},
    {"seconds", &SnapshotMeasures::seconds},
    {"mean_force", &SnapshotMeasures::mean_force},
    {"z", &SnapshotMeasures::z},
    {"k2", &SnapshotMeasures::k2},
    {"z_all", &SnapshotMeasures::z_all},
    {"phi_c", &SnapshotMeasures::phi_c},
    {"pdf_above_share", &SnapshotMeasures::pdf_above_share},
};
struct CountField {
  const char* name;
  std::size_t SnapshotMeasures::*member;
};
constexpr CountField kSnapshotCounts[] = {
    {"particles", &SnapshotMeasures::particles},
    {"rattlers", &SnapshotMeasures::rattlers},
    {"contacts", &SnapshotMeasures::contacts},
};
struct ThresholdReal {
  const char* name;
  double ThresholdMeasures::*member;
};
constexpr ThresholdReal kThresholdReals[] = {
    {"threshold", &ThresholdMeasures::threshold},
    {"mean_size_N", &ThresholdMeasures::mean_size_N},
    {"plain_mean_size_N", &ThresholdMeasures::plain_mean_size_N},
    {"nper_N", &ThresholdMeasures::nper_N},
    {"shape", &ThresholdMeasures::shape},
    {"shape_iterated", &ThresholdMeasures::shape_iterated},
    {"shape_per_threshold", &ThresholdMeasures::shape_per_threshold},
    {"shape_without_pairs", &ThresholdMeasures::shape_without_pairs},
};

}  // namespace

std::string measure_options_key(const MeasureOptions& o) {
  std::ostringstream k;
  const auto& f = o.filtration;
  k << "normalize " << (f.normalize == topology::Normalization::Mean ? "mean" : "none") << "; rattlers "
    << (f.rattlers == topology::RattlerPolicy::Remove ? "remove" : "keep") << "; three_cycles "
    << (f.three_cycles == topology::ThreeCycles::Fill ? "fill" : "keep") << "; dim " << f.dim << "; max_hom "
    << f.max_hom << "; max_simplex_dim " << f.max_simplex_dim << "; walls "
    << (o.walls == topology::WallRule::Threshold ? "threshold" : "any") << "; bins " << exact(o.bins.rough_max_lifespan)
    << " " << exact(o.bins.medium_min_birth) << " " << exact(o.bins.strong_min_birth) << "; pdf " << o.pdf.bins << " "
    << exact(o.pdf.max) << "; skeleton " << (o.skeleton ? "on" : "off") << "; thresholds";
  for (double t : o.thresholds) k << " " << exact(t);
  return k.str();
}

std::string measures_json(std::span<const SnapshotMeasures> snapshots, const MeasureOptions& options,
                          const std::function<bool(const SnapshotMeasures&)>& keep_h0) {
  json root;
  root["format"] = kFormat;
  root["options"] = measure_options_key(options);
  json all = json::array();
  for (const auto& m : snapshots) {
    json s;
    s["realization"] = m.realization;
    s["stage"] = m.stage;
    for (const auto& f : kSnapshotReals) s[f.name] = number(m.*f.member);
    for (const auto& f : kSnapshotCounts) s[f.name] = m.*f.member;
    s["dim"] = m.dim;
    s["betti0"] = m.betti0;
    s["total_persistence"] = numbers(m.total_persistence);
    s["b2_skeleton"] = m.b2_skeleton ? json(*m.b2_skeleton) : json(nullptr);
    s["has_tp2_skeleton"] = m.tp2_skeleton.has_value();
    s["tp2_skeleton"] = m.tp2_skeleton ? number(*m.tp2_skeleton) : json(nullptr);
    s["bins"] = {m.bins.rough, m.bins.weak, m.bins.medium, m.bins.strong};
    // Thresholds column by column, F_th = 0 first (the at_zero row).
    std::vector<const ThresholdMeasures*> rows{&m.at_zero};
    for (const auto& t : m.thresholds) rows.push_back(&t);
    json cols;
    auto column = [&](const char* name, auto get) {
      json c = json::array();
      for (const auto* t : rows) c.push_back(get(*t));
      cols[name] = std::move(c);
    };
    for (const auto& f : kThresholdReals) column(f.name, [&f](const ThresholdMeasures& t) { return number(t.*f.member); });
    column("b0", [](const ThresholdMeasures& t) { return json(t.betti[0]); });
    column("b1", [](const ThresholdMeasures& t) { return json(t.betti[1]); });
    column("b2", [](const ThresholdMeasures& t) { return json(t.betti[2]); });
    column("clusters", [](const ThresholdMeasures& t) { return json(t.clusters); });
    column("percolating", [](const ThresholdMeasures& t) { return json(t.percolating ? 1 : 0); });
    s["thresholds"] = std::move(cols);
    s["pdf_density"] = numbers(m.pdf_density);
    s["pdf"] = {m.pdf.bins, number(m.pdf.max)};
    if (keep_h0(m)) {
      json h;
      h["dim"] = m.h0.dim;
      json births = json::array(), deaths = json::array();
      for (const auto& p : m.h0.pairs) {
        births.push_back(number(p.birth));
        deaths.push_back(number(p.death));
      }
      h["births"] = std::move(births);
      h["deaths"] = std::move(deaths);
      h["essential"] = numbers(m.h0.essential);
      s["h0"] = std::move(h);
    }
    all.push_back(std::move(s));
  }
  root["snapshots"] = std::move(all);
  return root.dump() + "\n";
}

MeasuresFile read_measures_json(const std::filesystem::path& file, const MeasureOptions& options) {
  const Reader r{file};
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string() + ": cannot open");
  json root;
  try {
    root = json::parse(in);
  } catch (const json::exception& e) {
    r.fail(std::string("not JSON: ") + e.what());
  }
  const json& format = r.at(root, "format");
  if (!format.is_string() || format != kFormat)
    r.fail("format is " + format.dump() + ", not \"" + kFormat + "\" (made by another version)");
  const json& key = r.at(root, "options");
  const std::string want = measure_options_key(options);
  if (!key.is_string()) r.fail("\"options\" is not a string");
  if (key.get<std::string>() != want) {
    // The first option that differs ("thresholds ..." last: the longest).
    std::istringstream there(key.get<std::string>()), here(want);
    std::string a, b;
    while (std::getline(there, a, ';') && std::getline(here, b, ';') && a == b) {
    }
    r.fail("made under other measure options ('" + a.substr(a.find_first_not_of(' ')) + "' there, '" +
           b.substr(b.find_first_not_of(' ')) + "' here)");
  }
  MeasuresFile out;
  for (const json& s : r.array(r.at(root, "snapshots"), Reader::kAny, "snapshots")) {
    SnapshotMeasures m;
    const json& realization = r.at(s, "realization");
    const json& stage = r.at(s, "stage");
    if (!realization.is_number_integer() || !stage.is_number_integer()) r.fail("\"realization\" or \"stage\" is not an integer");
    m.realization = realization.get<int>();
    m.stage = stage.get<int>();
    for (const auto& f : kSnapshotReals) m.*f.member = r.real(r.at(s, f.name), f.name);
    for (const auto& f : kSnapshotCounts) m.*f.member = r.count(r.at(s, f.name), f.name);
    const json& dim = r.at(s, "dim");
    if (!dim.is_number_integer()) r.fail("\"dim\" is not an integer");
    m.dim = dim.get<int>();
    const json& b0 = r.array(r.at(s, "betti0"), 3, "betti0");
    const json& tp = r.array(r.at(s, "total_persistence"), 3, "total_persistence");
    for (std::size_t d = 0; d < 3; ++d) {
      m.betti0[d] = r.count(b0[d], "betti0");
      m.total_persistence[d] = r.real(tp[d], "total_persistence");
    }
    if (const json& b2 = r.at(s, "b2_skeleton"); !b2.is_null()) m.b2_skeleton = r.count(b2, "b2_skeleton");
    const json& has_tp2 = r.at(s, "has_tp2_skeleton");
    if (!has_tp2.is_boolean()) r.fail("\"has_tp2_skeleton\" is not true or false");
    if (has_tp2.get<bool>()) m.tp2_skeleton = r.real(r.at(s, "tp2_skeleton"), "tp2_skeleton");
    const json& bins = r.array(r.at(s, "bins"), 4, "bins");
    m.bins.rough = r.count(bins[0], "bins");
    m.bins.weak = r.count(bins[1], "bins");
    m.bins.medium = r.count(bins[2], "bins");
    m.bins.strong = r.count(bins[3], "bins");
    const json& cols = r.at(s, "thresholds");
    const std::size_t rows = options.thresholds.size() + 1;
    auto col = [&](const char* name) -> const json& { return r.array(r.at(cols, name), rows, name); };
    std::vector<ThresholdMeasures> t(rows);
    for (std::size_t k = 0; k < rows; ++k) {
      for (const auto& f : kThresholdReals) t[k].*f.member = r.real(col(f.name)[k], f.name);
      t[k].betti = {r.count(col("b0")[k], "b0"), r.count(col("b1")[k], "b1"), r.count(col("b2")[k], "b2")};
      t[k].clusters = r.count(col("clusters")[k], "clusters");
      t[k].percolating = r.count(col("percolating")[k], "percolating") != 0;
    }
    m.at_zero = t[0];
    m.thresholds.assign(t.begin() + 1, t.end());
    for (const json& x : r.array(r.at(s, "pdf_density"), Reader::kAny, "pdf_density"))
      m.pdf_density.push_back(r.real(x, "pdf_density"));
    m.pdf_above_share = r.real(r.at(s, "pdf_above_share"), "pdf_above_share");
    const json& pdf = r.array(r.at(s, "pdf"), 2, "pdf");
    m.pdf.bins = r.count(pdf[0], "pdf");
    m.pdf.max = r.real(pdf[1], "pdf");
    const bool h0 = s.contains("h0");
    if (h0) {
      const json& h = s.at("h0");
      const json& hd = r.at(h, "dim");
      if (!hd.is_number_integer()) r.fail("\"h0\" \"dim\" is not an integer");
      m.h0.dim = hd.get<int>();
      const json& births = r.array(r.at(h, "births"), Reader::kAny, "births");
      const json& deaths = r.array(r.at(h, "deaths"), births.size(), "deaths");
      for (std::size_t k = 0; k < births.size(); ++k)
        m.h0.pairs.push_back({r.real(births[k], "births"), r.real(deaths[k], "deaths")});
      for (const json& x : r.array(r.at(h, "essential"), Reader::kAny, "essential"))
        m.h0.essential.push_back(r.real(x, "essential"));
    }
    out.snapshots.push_back(std::move(m));
    out.has_h0.push_back(h0);
  }
  return out;
}

}  // namespace forcenet::ensemble
