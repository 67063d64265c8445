// Reading an ensemble directory (docs/ensembles.md) for the report, and the
// paper's F_max rule.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <sstream>
#include <string_view>

#include "forcenet/ensemble/ensemble.hpp"
#include "forcenet/error.hpp"
#include "format.hpp"
#include "report.hpp"

namespace forcenet::report {

namespace fs = std::filesystem;

std::vector<std::string> default_figures() {
  return {"z-rho",     "fig02-b0-surface", "fig03-pdf",  "fig04-mean-cluster-size", "fig05-percolating", "fig06-b0",
          "fig07-b1",  "fig09-shape",      "fig10-diagram", "fig11-bins",            "fig12-total-persistence"};
}

const std::vector<double>& Table::col(const std::string& column) const {
  auto it = cache_.find(column);
  if (it != cache_.end()) return it->second;
  return cache_.emplace(column, table_.numbers(column)).first->second;
}

double Table::at_or_nan(std::size_t row, const std::string& column) const {
  if (!has(column)) return std::numeric_limits<double>::quiet_NaN();
  return at(row, column);
}

namespace {

Table read_required(const fs::path& dir, const std::string& name) {
  const fs::path path = dir / "tables" / name;
  if (!fs::exists(path)) throw InputError(path.string() + ": missing table (run compress-demo --analyze first)");
  auto table = io::read_csv_table(path);
  if (table.row_count() == 0) throw ParseError(path.string(), 0, "table has no rows");
  return Table(std::move(table));
}

void require_columns(const Table& t, std::initializer_list<const char*> names) {
  for (const char* n : names)
    if (!t.has(n)) throw InputError(t.csv().source() + ": no column '" + n + "'");
}

}  // namespace

// "key = value" lines (run.txt, ensemble.txt); "key: value" and "key value"
// are accepted too. '#' starts a comment line.
std::map<std::string, std::string> read_key_values(const fs::path& path) {
  std::map<std::string, std::string> out;
  std::ifstream in(path);
  if (!in) return out;
  std::string line;
  auto trim = [](std::string s) {
    const auto a = s.find_first_not_of(" \t\r");
    if (a == std::string::npos) return std::string();
    const auto b = s.find_last_not_of(" \t\r");
    return s.substr(a, b - a + 1);
  };
  while (std::getline(in, line)) {
    line = trim(line);
    if (line.empty() || line[0] == '#') continue;
    std::size_t cut = line.find('=');
    if (cut == std::string::npos) cut = line.find(':');
    if (cut == std::string::npos) cut = line.find_first_of(" \t");
    if (cut == std::string::npos) continue;
    const std::string key = trim(line.substr(0, cut));
    const std::string value = trim(line.substr(cut + 1));
    if (!key.empty() && out.find(key) == out.end()) out.emplace(key, value);
  }
  return out;
}

std::vector<std::string> run_builds(const fs::path& run_txt, bool& missing) {
  std::vector<std::string> ids;
  std::ifstream in(run_txt);
  std::string line;
  while (std::getline(in, line)) {
    for (std::string_view key : {std::string_view("build = "), std::string_view("resumed_build = ")}) {
      if (line.compare(0, key.size(), key) != 0) continue;
      const std::string rest = line.substr(key.size());
      ids.push_back(rest.substr(0, rest.find(' ')));
    }
  }
  if (ids.empty()) missing = true;
  return ids;
}

// The realization number of a run-rr folder (0 when the name has none).
int realization_of(const std::filesystem::path& run) {
  const std::string name = run.filename().string();
  int n = 0;
  for (std::size_t k = 4; k < name.size(); ++k) {
    if (name[k] < '0' || name[k] > '9' || n > 100000000) return 0;
    n = 10 * n + (name[k] - '0');
  }
  return n;
}

void merge_builds(std::vector<std::string>& into, const std::vector<std::string>& more) {
  for (const auto& b : more)
    if (std::find(into.begin(), into.end(), b) == into.end()) into.push_back(b);
}

double System::Cost::measured_per_run() const {
  if (measured_runs() == 0) return std::numeric_limits<double>::quiet_NaN();
  return (cpu_seconds + sampled_seconds) / static_cast<double>(measured_runs());
}

namespace {

// The DEM steps of a run's stage or sub-stage log: compression + relaxation.
double dem_steps(const Table& t) {
  double steps = 0;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const double c = t.at_or_nan(r, "compression_steps"), x = t.at_or_nan(r, "relaxation_steps");
    if (std::isfinite(c)) steps += c;
    if (std::isfinite(x)) steps += x;
  }
  return steps;
}

// DIR/cost.csv (apps/bench/realization_cost.sh): the CPU seconds sampled for
// each realization whose every process the sampler saw, by realization number.
// Empty without the file; throws InputError for a missing column or a bad value.
std::map<int, double> sampled_cpu(const fs::path& file) {
  std::map<int, double> out;
  if (!fs::exists(file)) return out;
  const Table t(io::read_csv_table(file));
  require_columns(t, {"realization", "cpu_seconds", "cpu_source"});
  for (std::size_t r = 0; r < t.rows(); ++r) {
    if (t.text(r, "cpu_source") != "sampled") continue;
    const double n = t.csv().required(r, "realization"), cpu = t.csv().required(r, "cpu_seconds");
    if (!(n >= 1 && n == std::floor(n)) || !std::isfinite(cpu) || cpu < 0)
      throw InputError(file.string() + ": row " + std::to_string(r + 1) +
                       ": realization must be a whole number from 1 and cpu_seconds a CPU time");
    out[static_cast<int>(n)] = cpu;
  }
  return out;
}

void add_stage_cost(System::Cost& cost, const Table& stages) {
  ++cost.runs;
  cost.stage_steps += dem_steps(stages);
  for (std::size_t r = 0; r < stages.rows(); ++r) {
    const double w = stages.at_or_nan(r, "wall_seconds");
    if (std::isfinite(w))
      cost.stage_seconds += w;
    else
      cost.stage_seconds_known = false;
  }
}

// One realization's cost: its stage and sub-stage steps and times, and its
// workers' CPU from run-rr/cpu.txt, else from the sampled CPU of cost.csv.
void add_run_cost(System::Cost& cost, const fs::path& run, const Table& stages, const std::map<int, double>& sampled) {
  add_stage_cost(cost, stages);
  if (fs::exists(run / "refine.csv")) {
    cost.refine_steps += dem_steps(Table(io::read_csv_table(run / "refine.csv")));
    ++cost.refine_runs;
  }
  bool measured = false;
  const auto cpu = forcenet::ensemble::read_realization_cpu(run / "cpu.txt");
  if (cpu && cpu->whole()) {
    cost.cpu_seconds += cpu->cpu_seconds;
    ++cost.cpu_runs;
    measured = true;
  } else if (const auto it = sampled.find(realization_of(run)); it != sampled.end()) {
    cost.sampled_seconds += it->second;
    ++cost.sampled_runs;
    measured = true;
  } else if (cpu) {
    ++cost.unmeasured_runs;  // a process of it ran unmeasured: its CPU is not known
  }
  if (measured && fs::exists(run / "machine.txt"))
    if (const auto m = read_key_values(run / "machine.txt"); m.count("cpu") && !m.at("cpu").empty())
      ++cost.machines[m.at("cpu")];
}

// The run-rr folders of an ensemble directory, sorted.
std::vector<fs::path> run_dirs(const fs::path& dir) {
  std::vector<fs::path> runs;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().filename().string().rfind("run-", 0) == 0) runs.push_back(e.path());
  std::sort(runs.begin(), runs.end());
  return runs;
}

}  // namespace

System load_system(const SystemInput& input) {
  if (input.name != "2d-hertz" && input.name != "2d-linear" && input.name != "3d-hertz")
    throw InputError("--system " + input.name + ": unknown system (2d-hertz, 2d-linear or 3d-hertz)");
  System s;
  s.name = input.name;
  s.dir = input.dir;
  s.stages = read_required(input.dir, "stages.csv");
  s.thresholds = read_required(input.dir, "thresholds.csv");
  s.pdf = read_required(input.dir, "pdf.csv");
  s.transitions = read_required(input.dir, "transitions.csv");
  s.diagram = read_required(input.dir, "diagram_example.csv");
  s.ensemble = read_key_values(input.dir / "ensemble.txt");
  s.run = read_key_values(input.dir / "run-01" / "run.txt");
  if (const auto a = read_key_values(input.dir / "tables" / "analysis.txt"); a.count("build")) s.analysis_build = a.at("build");
  // The realizations' own stage logs, for what the tables do not carry (wall
  // contacts), and the builds their run.txt name.
  {
    const std::map<int, double> sampled = sampled_cpu(input.dir / "cost.csv");
    for (const auto& run : run_dirs(input.dir)) {
      if (fs::exists(run / "stages.csv")) {
        Table t(io::read_csv_table(run / "stages.csv"));
        require_columns(t, {"stage", "contacts", "wall_contacts"});
        add_run_cost(s.cost, run, t, sampled);
        s.run_stages.push_back(std::move(t));
      }
      if (fs::exists(run / "run.txt")) merge_builds(s.builds, run_builds(run / "run.txt", s.builds_missing));
    }
  }

  // The realizations the DEM stopped (tables/stopped.csv) and its messages.
  if (fs::exists(input.dir / "tables" / "stopped.csv")) {
    const auto t = io::read_csv_table(input.dir / "tables" / "stopped.csv");
    std::map<int, fs::path> run_of;
    for (const auto& run : run_dirs(input.dir)) run_of[realization_of(run)] = run;
    for (std::size_t r = 0; r < t.row_count(); ++r) {
      System::Stopped x;
      x.realization = static_cast<int>(t.required(r, "realization"));
      x.seed = t.text(r, "seed");
      x.stages = static_cast<int>(t.required(r, "stages"));
      x.rho = t.required(r, "rho");
      x.stopped_stage = static_cast<int>(t.required(r, "stopped_stage"));
      x.stopped_target_rho = t.required(r, "stopped_target_rho");
      x.cause = t.text(r, "cause");
      if (const auto it = run_of.find(x.realization); it != run_of.end()) {
        const auto progress = read_key_values(it->second / "progress.txt");
        const std::string failed = "failed: ";
        if (const auto st = progress.find("state"); st != progress.end() && st->second.rfind(failed, 0) == 0)
          x.message = st->second.substr(failed.size());
      }
      s.stopped.push_back(std::move(x));
    }
  }

  require_columns(s.stages, {"stage", "target_rho", "rho", "realizations", "Z", "Z_se", "phi_c", "phi_c_se",
                             "mean_force_si", "B0_N", "B1_N", "TP0_N", "TP1_N", "weak_N", "strong_N",
                             "pdf_above_share"});
  require_columns(s.thresholds, {"stage", "rho", "F_th", "B0_N", "S_N", "Nper_N", "Sp"});
  require_columns(s.pdf, {"stage", "f_lo", "f_hi", "f_mid", "density"});
  require_columns(s.transitions, {"preset", "dim", "law", "particles", "realizations", "rho_J", "Z_at_rho_J",
                                  "phi_c_at_rho_J", "rho_max"});
  require_columns(s.diagram, {"birth", "death", "bin"});

  const std::string& preset = s.transitions.text(0, "preset");
  if (preset != s.name)
    throw InputError(s.transitions.csv().source() + ": preset '" + preset + "', but --system names it '" + s.name + "'");
  s.dim = static_cast<int>(s.transitions.csv().required(0, "dim"));
  s.law = s.transitions.text(0, "law");
  s.particles = s.transitions.csv().required(0, "particles");
  s.realizations = s.transitions.csv().required(0, "realizations");
  for (std::size_t k = 0; k < s.stopped.size(); ++k)
    if (s.stopped[k].realization < 1 || s.stopped[k].realization > s.realizations)
      throw InputError((input.dir / "tables" / "stopped.csv").string() + ": line " + std::to_string(k + 2) +
                       ": realization " + std::to_string(s.stopped[k].realization) + " is not one of the ensemble's " +
                       integer(s.realizations));
  s.rho_j = s.transitions.csv().required(0, "rho_J");

  const auto& rho = s.stages.col("rho");
  const auto& force = s.stages.col("mean_force_si");
  s.order.resize(s.stages.rows());
  std::iota(s.order.begin(), s.order.end(), std::size_t{0});
  for (std::size_t r = 0; r < s.stages.rows(); ++r)
    if (!std::isfinite(rho[r]))
      throw ParseError(s.stages.csv().source(), r + 2, "column 'rho' is empty or not finite");
  std::stable_sort(s.order.begin(), s.order.end(), [&](std::size_t a, std::size_t b) { return rho[a] < rho[b]; });
  s.fmax_own = -std::numeric_limits<double>::infinity();
  for (std::size_t r = 0; r < s.stages.rows(); ++r)
    if (std::isfinite(force[r])) s.fmax_own = std::max(s.fmax_own, force[r]);
  if (!std::isfinite(s.fmax_own))
    throw InputError(s.stages.csv().source() + ": column 'mean_force_si' has no finite value");

  // Thresholds: the distinct values, and the row of every (stage, threshold).
  const auto& fth = s.thresholds.col("F_th");
  const auto& tstage = s.thresholds.col("stage");
  for (double f : fth)
    if (std::isfinite(f)) s.f_th.push_back(f);
  std::sort(s.f_th.begin(), s.f_th.end());
  s.f_th.erase(std::unique(s.f_th.begin(), s.f_th.end(), [](double a, double b) { return std::abs(a - b) < 1e-9; }),
               s.f_th.end());
  for (std::size_t r = 0; r < s.thresholds.rows(); ++r) {
    if (!std::isfinite(fth[r]) || !std::isfinite(tstage[r]))
      throw ParseError(s.thresholds.csv().source(), r + 2, "empty stage or F_th");
    const auto k = static_cast<std::size_t>(
        std::lower_bound(s.f_th.begin(), s.f_th.end(), fth[r] - 1e-9) - s.f_th.begin());
    s.threshold_row[std::lround(tstage[r])][k] = r;
  }
  return s;
}

RefinedRhoJ load_refined(const SystemInput& input) {
  RefinedRhoJ out;
  out.name = input.name;
  out.dir = input.dir;
  const Table tr(read_required(input.dir, "transitions.csv"));
  require_columns(tr, {"preset", "particles", "realizations"});
  if (tr.text(0, "preset") != input.name)
    throw InputError(tr.csv().source() + ": preset '" + tr.text(0, "preset") + "', but --refined names it '" +
                     input.name + "'");
  out.particles = tr.csv().required(0, "particles");
  out.realizations = tr.csv().required(0, "realizations");
  out.rho_max = tr.at_or_nan(0, "rho_max");
  {
    const std::map<int, double> sampled = sampled_cpu(input.dir / "cost.csv");
    for (const auto& run : run_dirs(input.dir))
      if (fs::exists(run / "stages.csv")) add_run_cost(out.cost, run, Table(io::read_csv_table(run / "stages.csv")), sampled);
  }
  const Table t(read_required(input.dir, "refine.csv"));
  require_columns(t, {"realization", "refined", "refine_step", "lo_rho", "hi_rho", "lo_Z", "hi_Z", "resolved",
                      "refined_lo", "refined_hi", "rho_J", "fine_jammed", "fine_lo", "fine_rho_J"});
  out.rows = t.rows();
  std::vector<double> zl, zh, width, fine;
  bool first = true;
  out.fine_unjammed_max = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t r = 0; r < t.rows(); ++r) {
    if (t.at(r, "refined") != 1) continue;
    ++out.refined;
    const double lo = t.at(r, "lo_rho"), hi = t.at(r, "hi_rho"), step = t.at(r, "refine_step");
    if (!std::isfinite(lo) || !std::isfinite(hi) || !std::isfinite(step))
      throw ParseError(t.csv().source(), r + 2, "a refined realization without its bracket or step");
    out.step = step;
    if (t.at(r, "fine_jammed") == 1) {
      ++out.fine_jammed;
      fine.push_back(t.at(r, "fine_rho_J"));
    } else {
      const double u = t.at(r, "fine_lo");
      out.fine_unjammed_max = std::isfinite(out.fine_unjammed_max) ? std::max(out.fine_unjammed_max, u) : u;
    }
    if (t.at(r, "resolved") != 1) {
      ++out.unresolved;
      continue;
    }
    out.bracket_lo = first ? lo : std::min(out.bracket_lo, lo);
    out.bracket_hi = first ? hi : std::max(out.bracket_hi, hi);
    first = false;
    zl.push_back(t.at(r, "lo_Z"));
    zh.push_back(t.at(r, "hi_Z"));
    const double rj = t.at(r, "rho_J");
    if (!(rj > lo && rj < hi)) throw ParseError(t.csv().source(), r + 2, "rho_J outside [lo_rho, hi_rho]");
    out.rho_j.push_back(rj);
    width.push_back(t.at(r, "refined_hi") - t.at(r, "refined_lo"));
  }
  if (out.rho_j.empty()) throw InputError(t.csv().source() + ": no realization with a resolved refined bracket");
  auto mean = [](const std::vector<double>& v) {
    double m = 0;
    for (double x : v) m += x;
    return v.empty() ? std::numeric_limits<double>::quiet_NaN() : m / static_cast<double>(v.size());
  };
  auto sd = [](const std::vector<double>& v, double m) {
    if (v.size() < 2) return std::numeric_limits<double>::quiet_NaN();
    double ss = 0;
    for (double x : v) ss += (x - m) * (x - m);
    return std::sqrt(ss / static_cast<double>(v.size() - 1));
  };
  out.mean = mean(out.rho_j);
  out.sd = sd(out.rho_j, out.mean);
  out.se = out.sd / std::sqrt(static_cast<double>(out.rho_j.size()));
  out.z_lo = mean(zl);
  out.z_hi = mean(zh);
  out.width = mean(width);
  out.min = *std::min_element(out.rho_j.begin(), out.rho_j.end());
  out.max = *std::max_element(out.rho_j.begin(), out.rho_j.end());
  out.fine_mean = mean(fine);
  out.fine_sd = sd(fine, out.fine_mean);
  out.fine_se = out.fine_sd / std::sqrt(static_cast<double>(fine.size()));
  return out;
}

std::vector<std::string> read_commands_file(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string() + ": cannot read the commands file");
  std::vector<std::string> out;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    out.push_back(line);
  }
  if (in.bad()) throw InputError(path.string() + ": read error");
  if (out.empty()) throw InputError(path.string() + ": no command in the file");
  return out;
}

double compute_fmax(const std::vector<System>& systems) {
  double f = std::numeric_limits<double>::infinity();
  for (const auto& s : systems) f = std::min(f, s.fmax_own);
  return f;
}

void apply_fmax(std::vector<System>& systems, double fmax) {
  for (auto& s : systems) {
    s.shown.clear();
    const auto& force = s.stages.col("mean_force_si");
    // Up to the first stage whose <F> exceeds F_max (a stage without contacts
    // has no <F> and is shown); the relative tolerance keeps the system that
    // defines F_max at its own maximum.
    for (std::size_t r : s.order) {
      if (std::isfinite(force[r]) && force[r] > fmax * (1 + 1e-12)) break;
      s.shown.push_back(r);
    }
  }
}

}  // namespace forcenet::report
