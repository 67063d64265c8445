// The markdown of docs/reproduction.md: numbers next to the paper's, the
// findings, the B2 section, figures, the DEM's reading of the paper, cost and
// commands. Everything printed is computed from the tables, or is a value of
// the paper labelled "paper".
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <fstream>
#include <limits>
#include <sstream>

#include "findings.hpp"
#include "lammps_protocol.hpp"
#include "sensitivity.hpp"
#include "format.hpp"
#include "forcenet/error.hpp"
#include "forcenet/figures/figures.hpp"
#include "forcenet/io/atomic_file.hpp"
#include "forcenet/topology/network_stats.hpp"
#include "report.hpp"

namespace forcenet::report {

namespace fs = std::filesystem;

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// The paper's values (Kovalcinova, Taranto & Kondic), per system.
struct PaperValues {
  const char* rho_j;
  const char* rho_max;
  const char* k_at_jamming;
  const char* phi_c;
  double particles;  // "≈ 2000" in 2D, "≈ 4000" in 3D (Sec. II)
};

PaperValues paper_values(const std::string& name) {
  if (name == "2d-hertz") return {"0.842", "0.906", "≈ 3", "≈ 0.5", 2000};
  if (name == "2d-linear") return {"0.834", "0.890", "≈ 3", "≈ 0.5", 2000};
  return {"0.57", "0.710", "≈ 6", "≈ 0.2", 4000};
}
constexpr int kPaperRealizations = 20;        // Sec. III
constexpr double kPaperRelaxWindow = 1.5e5;    // Sec. III: steps over which the kinetic energy is averaged
// A stage's measured rho may exceed its target by round-off; a quarter of the
// protocol's step keeps the last stage in the paper's range and nothing beyond.
constexpr double kRangeSlack = 0.005;


const char* system_label(const std::string& name) {
  if (name == "2d-hertz") return "2D nonlinear (Hertz)";
  if (name == "2d-linear") return "2D linear";
  return "3D nonlinear (Hertz)";
}

double rho(const System& s, std::size_t row) { return s.stages.at(row, "rho"); }

// The last stage's rho, when the run goes on past the paper's rho_max (e.g.
// --rho-max 0.95); nullopt for a run that ends there.
std::optional<double> past_paper_rho_max(const System& s) {
  const double last = rho(s, s.order.back());
  if (last > std::stod(paper_values(s.name).rho_max) + kRangeSlack) return last;
  return std::nullopt;
}

// Linear interpolation of a stage column at rho = x over all stages (sorted).
double interp_all(const System& s, const std::string& column, double x) {
  if (!s.stages.has(column)) return nan;
  for (std::size_t k = 0; k + 1 < s.order.size(); ++k) {
    const double x0 = rho(s, s.order[k]), x1 = rho(s, s.order[k + 1]);
    if (x >= x0 && x <= x1) {
      const double y0 = s.stages.at(s.order[k], column), y1 = s.stages.at(s.order[k + 1], column);
      return x1 == x0 ? y0 : y0 + (y1 - y0) * (x - x0) / (x1 - x0);
    }
  }
  return nan;
}

// φ_c of the pooled degree moments: ⟨k⟩/(⟨k²⟩ − ⟨k⟩) with ⟨k⟩ and ⟨k²⟩ the
// stage means over the realizations (stages.csv Z and k2), against the stage
// mean of the per-realization ratios (stages.csv phi_c). Each realization's
// moments count once, whatever its number of non-rattlers; one without any
// (Z = k2 = 0) scales both moments alike and leaves the ratio as it is. NaN
// without a k2 column or where ⟨k²⟩ <= ⟨k⟩.
double pooled_phi_c(double z, double k2) {
  return std::isfinite(z) && std::isfinite(k2) && k2 > z ? z / (k2 - z) : nan;
}
double pooled_phi_c_at_row(const System& s, std::size_t row) {
  if (!s.stages.has("k2")) return nan;
  return pooled_phi_c(s.stages.at(row, "Z"), s.stages.at(row, "k2"));
}
double pooled_phi_c_at_rho(const System& s, double x) { return pooled_phi_c(interp_all(s, "Z", x), interp_all(s, "k2", x)); }

// The row of the first stage with rho >= rho_J (the first jammed one), if any.
std::optional<std::size_t> first_jammed_row(const System& s) {
  for (std::size_t r : s.order)
    if (rho(s, r) >= s.rho_j) return r;
  return std::nullopt;
}

// "pooled P; per-realization mean M" for the tables that name both.
std::string phi_c_pair(double pooled, const std::string& mean) {
  return "pooled " + fixed(pooled, 3) + "; per-realization mean " + mean;
}

// The stage-by-stage table of φ_c for every system: the pooled ratio beside
// the mean of the realizations' own ratios (a realization still unjammed has
// a few small clusters, whose ratio is large).
std::string phi_c_by_stage(const std::vector<System>& systems) {
  std::ostringstream md;
  md << "### φ_c at each stage\n\n"
        "φ_c = ⟨k⟩/(⟨k²⟩ − ⟨k⟩) of the pooled moments: ⟨k⟩ = Z and ⟨k²⟩ (non-rattlers) averaged over the "
        "realizations first (stages.csv `Z`, `k2`; each realization counts once), then the ratio. Beside it the mean "
        "over the realizations of each one's own ratio (stages.csv `phi_c`, over the realizations where it is "
        "defined), the one transitions.csv carries (`phi_c_at_rho_J`, `phi_c_jammed`). At a stage where only some realizations are "
        "jammed, the unjammed ones (a few small clusters, whose ratio is large) pull the mean of ratios up while they weigh "
        "little in the pooled moments. Weighting each realization by its number of non-rattlers instead would need "
        "that number per realization, which the tables do not hold (only its mean, `rattler_fraction`). Stages "
        "where neither is defined are left out.\n\n";
  md << "| system | ρ | Z = ⟨k⟩ | ⟨k²⟩ | φ_c pooled | φ_c per-realization mean | 1/(⟨k⟩ − 1) |\n"
        "|---|---|---|---|---|---|---|\n";
  for (const auto& s : systems) {
    if (!s.stages.has("k2")) continue;
    for (std::size_t r : s.order) {
      const double z = s.stages.at(r, "Z"), k2 = s.stages.at(r, "k2");
      const double pooled = pooled_phi_c(z, k2), mean = s.stages.at(r, "phi_c");
      if (!std::isfinite(pooled) && !std::isfinite(mean)) continue;
      md << "| " << s.name << " | " << fixed(rho(s, r), 3) << " | " << fixed(z, 3) << " | " << fixed(k2, 3) << " | "
         << fixed(pooled, 3) << " | " << pm(mean, s.stages.at(r, "phi_c_se"), 3) << " | "
         << fixed(z > 1 ? 1 / (z - 1) : nan, 3) << " |\n";
    }
  }
  md << "\n";
  return md.str();
}

// Deterministic normal deviates (splitmix64 + Box-Muller), the same on every platform.
class Normal {
public:
  explicit Normal(std::uint64_t seed) : state_(seed) {}
  double next() {
    if (have_) {
      have_ = false;
      return spare_;
    }
    const double u1 = (static_cast<double>(bits() >> 11) + 1) * 0x1.0p-53;  // (0, 1]
    const double u2 = static_cast<double>(bits() >> 11) * 0x1.0p-53;
    const double r = std::sqrt(-2 * std::log(u1));
    spare_ = r * std::sin(2 * M_PI * u2);
    have_ = true;
    return r * std::cos(2 * M_PI * u2);
  }

private:
  std::uint64_t bits() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  std::uint64_t state_;
  double spare_ = 0;
  bool have_ = false;
};

// Standard error of rho_J: parametric bootstrap of the tanh fit to the stage
// means, each Z drawn from N(Z, Z_se). Counts the replicates that could be fitted.
struct RhoJError {
  double se = nan;
  int replicates = 0;
};

RhoJError rho_j_error(const System& s, int replicates) {
  RhoJError out;
  std::vector<double> r, z, e;
  for (std::size_t row : s.order) {
    // The quantity compress-demo fits (Z_all, every particle) when the tables have it.
    const std::string q = s.stages.has("Z_all") ? "Z_all" : "Z";
    const double zz = s.stages.at(row, q), ee = s.stages.at(row, q + "_se");
    if (!std::isfinite(zz)) continue;
    r.push_back(rho(s, row));
    z.push_back(zz);
    e.push_back(std::isfinite(ee) ? ee : 0);
  }
  if (replicates < 2 || r.size() < 5) return out;
  Normal g(0x5eed0000ULL + static_cast<std::uint64_t>(s.name.size()) * 7919ULL + static_cast<std::uint64_t>(s.dim));
  std::vector<double> fits;
  std::vector<double> zb(z.size());
  for (int b = 0; b < replicates; ++b) {
    for (std::size_t i = 0; i < z.size(); ++i) zb[i] = z[i] + e[i] * g.next();
    try {
      fits.push_back(s.transitions.has("rho_J_tanh") ? topology::steepest_rise(r, zb) : topology::fit_jamming(r, zb).rho_j);
    } catch (const InputError&) {
      // A replicate whose Z does not rise cannot be fitted; it is left out and counted.
    }
  }
  out.replicates = static_cast<int>(fits.size());
  if (fits.size() < 2) return out;
  double m = 0;
  for (double x : fits) m += x;
  m /= static_cast<double>(fits.size());
  double v = 0;
  for (double x : fits) v += (x - m) * (x - m);
  out.se = std::sqrt(v / static_cast<double>(fits.size() - 1));
  return out;
}

std::string get(const std::map<std::string, std::string>& m, const std::string& key) {
  auto it = m.find(key);
  return it == m.end() ? std::string() : it->second;
}

double get_number(const std::map<std::string, std::string>& m, const std::string& key) {
  const std::string v = get(m, key);
  if (v.empty()) return nan;
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  return end && *end == '\0' ? x : nan;
}

std::string shell_word(const std::string& s) {
  if (s.find_first_of(" \t'\"$\\") == std::string::npos && !s.empty()) return s;
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

// The bidisperse grid start of docs/dem.md: diameters 1 : 1.4 (paper), small :
// large = 2 : 1 (paper, round(N/3) large ones), mean diameter exactly 1; n =
// ceil(N^(1/D)) sites per side, spacing max(L/n, 1.01 d_large), box n x spacing.
struct GridStart {
  double sites = 0, box = 0, rho0 = 0, rho_at_paper_box = 0;
};

GridStart grid_start(double particles, int dim, double nominal_side) {
  GridStart g;
  const double large = std::round(particles / 3), small = particles - large;
  const double d_small = particles / (small + 1.4 * large), d_large = 1.4 * d_small;
  g.sites = std::ceil(std::pow(particles, 1.0 / dim) - 1e-9);
  const double spacing = std::max(nominal_side / g.sites, 1.01 * d_large);
  g.box = g.sites * spacing;
  const double vol_small = dim == 2 ? M_PI / 4 * d_small * d_small : M_PI / 6 * std::pow(d_small, 3);
  const double vol_large = dim == 2 ? M_PI / 4 * d_large * d_large : M_PI / 6 * std::pow(d_large, 3);
  const double solid = small * vol_small + large * vol_large;
  g.rho0 = solid / std::pow(g.box, dim);
  g.rho_at_paper_box = solid / std::pow(nominal_side, dim);
  return g;
}

std::string hours(double seconds) {
  if (!std::isfinite(seconds)) return "—";
  if (seconds < 120) return fixed(seconds, 0) + " s";
  if (seconds < 7200) return fixed(seconds / 60, 1) + " min";
  return fixed(seconds / 3600, 1) + " h";
}

// The refinement's time per realization, estimated at the system's own rate
// in its stages (an ensemble keeps no times for the sub-stages): 0 without
// a refinement on record, NaN when the stages' times are not all known.
double refine_time_per(const System& s) {
  const auto& c = s.cost;
  if (c.refine_runs == 0 || c.refine_steps == 0) return 0;
  if (!c.stage_seconds_known || c.stage_steps <= 0) return std::numeric_limits<double>::quiet_NaN();
  return c.refine_steps / static_cast<double>(c.refine_runs) * (c.stage_seconds / c.stage_steps);
}

// Which realizations a measured CPU per realization stands on, as " (...)",
// or "" when on all of them, each measured by its cpu.txt.
std::string cpu_coverage(const System::Cost& c) {
  std::vector<std::string> how;
  if (c.measured_runs() < c.runs)
    how.push_back(integer(static_cast<double>(c.measured_runs())) + " of " + integer(static_cast<double>(c.runs)) +
                  " realizations" +
                  (c.unmeasured_runs > 0 ? "; " + integer(static_cast<double>(c.unmeasured_runs)) +
                                               " left out, each with a worker process killed before it was measured"
                                         : std::string()));
  if (c.sampled_runs > 0)
    how.push_back(c.cpu_runs > 0 ? integer(static_cast<double>(c.sampled_runs)) + " sampled" : std::string("sampled"));
  return how.empty() ? "" : " (" + join(how, ", ") + ")";
}

// What the compute times of the cost table stand on: the DEM steps per
// realization, the refinement's share of them (which the times leave out)
// and the workers' measured CPU where realizations have it (run-rr/cpu.txt, or
// the sampled CPU of DIR/cost.csv). Empty when no system has a refinement or
// a measured CPU (the older data).
std::string cost_of_steps(const std::vector<System>& systems) {
  bool refine = false, measured = false, sampled = false;
  for (const auto& s : systems) {
    refine = refine || s.cost.refine_runs > 0;
    measured = measured || s.cost.measured_runs() > 0;
    sampled = sampled || s.cost.sampled_runs > 0;
  }
  if (!refine && !measured) return "";
  std::ostringstream md;
  const auto millions = [](double steps) { return fixed(steps / 1e6, 2) + " M"; };
  md << "DEM steps per realization (run-rr/stages.csv" << (refine ? ", run-rr/refine.csv" : "") << "):";
  std::vector<std::string> parts;
  for (const auto& s : systems) {
    const auto& c = s.cost;
    if (c.runs == 0) continue;
    std::string part = s.name + " " + millions(c.stage_steps / static_cast<double>(c.runs)) + " in the stages";
    if (c.refine_runs > 0) {
      const double per = c.refine_steps / static_cast<double>(c.refine_runs);
      part += " and " + millions(per) + " in the refinement's sub-stages (" +
              fixed(100 * per / (per + c.stage_steps / static_cast<double>(c.runs)), 0) + " % of the steps; " +
              integer(static_cast<double>(c.refine_runs)) + " of " + integer(static_cast<double>(c.runs)) +
              " realizations)";
    }
    parts.push_back(part);
  }
  md << " " << join(parts, "; ") << ".";
  if (refine) {
    md << " An ensemble keeps no times for the refinement's sub-stages, so the compute times above leave them out; "
          "at each system's own rate in its stages (their wall_seconds over their steps) the refinement adds about";
    std::vector<std::string> adds;
    for (const auto& s : systems)
      if (s.cost.refine_runs > 0) adds.push_back(s.name + " " + hours(refine_time_per(s)));
    md << " " << join(adds, ", ") << " per realization (an estimate), which the estimate of the full run below counts";
    md << (measured ? " where no CPU is measured." : ".");
  }
  if (measured) {
    md << " Measured CPU of the workers (the user + system time of every worker process of a realization, its "
          "stages and refinement together: run-rr/cpu.txt";
    if (sampled)
      md << ", or, for a compress-demo older than that record, the `sampled` cpu_seconds of the ensemble's cost.csv: "
            "apps/bench/cpu_sampler.sh read every process's CPU time every 20 s, and apps/bench/realization_cost.sh "
            "kept the realizations whose every process it saw (each process short by at most one interval)";
    md << "):";
    std::vector<std::string> cpus;
    for (const auto& s : systems) {
      const auto& c = s.cost;
      if (c.measured_runs() == 0) continue;
      cpus.push_back(s.name + " " + hours(c.measured_per_run()) + " per realization" + cpu_coverage(c));
    }
    md << " " << join(cpus, ", ") << ".";
    // Seconds are a machine's: where the runs name theirs (run-rr/machine.txt), say which.
    std::map<std::string, std::size_t> machines;
    std::size_t named = 0, measured_all = 0;
    for (const auto& s : systems) {
      measured_all += s.cost.measured_runs();
      for (const auto& [cpu, n] : s.cost.machines) {
        machines[cpu] += n;
        named += n;
      }
    }
    if (!machines.empty()) {
      std::vector<std::string> on;
      for (const auto& [cpu, n] : machines)
        on.push_back("`" + cpu + "` (" + integer(static_cast<double>(n)) + " realization" + (n == 1 ? "" : "s") + ")");
      md << " They are the seconds of the machines the realizations ran on (run-rr/machine.txt): " << join(on, ", ");
      if (named < measured_all) md << "; " << integer(static_cast<double>(measured_all - named)) << " others name none";
      md << (machines.size() > 1 ? "; a second on one is not a second on another." : ".");
    }
  }
  md << "\n\n";
  return md.str();
}

struct FigureInfo {
  const char* name;
  const char* caption;
};

std::string caption_of(const std::string& name) {
  static const FigureInfo known[] = {
      {"z-rho", "contact numbers Z_all = 2C/N (fitted) and Z (non-rattlers) against ρ, the tanh fit; the vertical line is ρ_J"},
      {"fig01-network", "a snapshot, contacts coloured and sized by force (paper Fig. 1)"},
      {"fig02-b0-surface", "B0/N over (ρ, F_th) (paper Fig. 2)"},
      {"fig03-pdf", "PDF of F/⟨F⟩ for the shown ρ (paper Fig. 3)"},
      {"fig04-mean-cluster-size", "⟨S⟩/N (paper Fig. 4)"},
      {"fig05-percolating", "N_per/N (paper Fig. 5)"},
      {"fig06-b0", "B0/N against ρ for several F_th (paper Fig. 6)"},
      {"fig07-b1", "B1/N against ρ (paper Fig. 7)"},
      {"fig08-shape-map", "S_p over (ρ, F_th) (paper Fig. 8)"},
      {"fig09-shape", "S_p for selected F_th (paper Fig. 9)"},
      {"fig10-diagram", "an H0 persistence diagram with its bins (paper Fig. 10)"},
      {"fig11-bins", "persistence-bin counts N0/N: rough, weak, medium, strong (paper Fig. 11)"},
      {"fig12-total-persistence", "TP0/N and TP1/N (paper Fig. 12)"},
  };
  for (const auto& k : known)
    if (name == k.name) return k.caption;
  return name;
}

bool it_capped(const Options& o, const std::string& name) { return o.capped.find(name) != o.capped.end(); }

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw Error(p.string() + ": cannot read");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The arguments that reproduce this page, in a fixed order, as given (paths
// are shown as the user gave them, relative ones staying relative).
std::string regenerate_arguments(const std::vector<System>& systems, const Options& options) {
  std::ostringstream a;
  for (const auto& s : systems) a << " --system " << s.name << "=" << shell_word(s.dir.generic_string());
  for (const auto& [name, dir] : options.capped) a << " --capped " << name << "=" << shell_word(dir.generic_string());
  for (const auto& c : options.size_checks) a << " --size-check " << c.name << "=" << shell_word(c.dir.generic_string());
  for (const auto& r : options.refined) a << " --refined " << r.name << "=" << shell_word(r.dir.generic_string());
  if (options.sensitivity) a << " --sensitivity " << shell_word(options.sensitivity->generic_string());
  for (std::size_t k = 0; k < options.command_args && k < options.commands.size(); ++k)
    a << " --command " << shell_word(options.commands[k]);
  if (options.commands_file) a << " --commands-file " << shell_word(options.commands_file->generic_string());
  if (options.figures_given)
    for (const auto& f : options.figures) a << " --figure " << shell_word(f);
  if (options.bootstrap_given) a << " --bootstrap " << options.bootstrap;
  if (options.max_figure_kb_given) a << " --max-figure-kb " << general(options.max_figure_kb, 10);
  if (options.draw_figures) a << " --draw-figures";
  if (options.figures_dir) a << " --figures-dir " << shell_word(options.figures_dir->generic_string());
  a << " --out " << shell_word(options.out.generic_string());
  return a.str();
}

// A private directory under the system's temporary directory, removed with
// everything in it when the report is done (or has failed).
class ScratchDir {
public:
  ScratchDir() {
    std::string pattern = (fs::temp_directory_path() / "repro-report-XXXXXX").string();
    if (!mkdtemp(pattern.data())) throw Error("cannot create a scratch directory for the figures: " + pattern);
    path_ = pattern;
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const noexcept { return path_; }

private:
  fs::path path_;
};


// The builds behind a system's runs, for the data table.
std::string builds_text(const System& s) {
  std::string out;
  for (const auto& b : s.builds) out += (out.empty() ? "`" : ", `") + b + "`";
  if (s.builds_missing) out += out.empty() ? "not recorded (runs made before run.txt named its build)" : " and unrecorded";
  return out.empty() ? "—" : out;
}

// The system of `systems` named `name`, or null.
const System* named(const std::vector<System>& systems, const std::string& name) {
  for (const auto& s : systems)
    if (s.name == name) return &s;
  return nullptr;
}

// A finding's verdict at the other sizes and under the sensitivity settings,
// measured: which of them change it, so that a reason about size or about a
// reading of the paper can be checked against data. Empty without either.
std::string measured_elsewhere(std::size_t k, const std::vector<Finding>& main,
                               const std::vector<Alternative>& checks, const std::vector<Alternative>& settings) {
  std::ostringstream out;
  auto verdict_of = [&](const Alternative& a) { return k < a.findings.size() ? a.findings[k].verdict : Verdict::unmeasurable; };
  const Verdict here = main[k].verdict;
  for (const auto& a : checks) {
    const Verdict v = verdict_of(a);
    out << "With " << a.label << ": **" << verdict_text(v) << "**" << (v == here ? " (as here)" : "") << ". ";
  }
  const Alternative* preset = nullptr;
  for (const auto& a : settings)
    if (a.setting == "preset") preset = &a;
  if (!settings.empty()) {
    const Verdict base = preset ? verdict_of(*preset) : here;
    std::vector<std::string> moved;
    for (const auto& a : settings) {
      if (&a == preset) continue;
      const Verdict v = verdict_of(a);
      if (v != base) moved.push_back(a.setting + " **" + verdict_text(v) + "**");
    }
    out << "Sensitivity settings";
    if (preset) out << " (against the preset's setting, **" << verdict_text(base) << "**)";
    out << ": ";
    if (moved.empty())
      out << "none changes the verdict.";
    else {
      out << join(moved);
      out << "; every other setting as " << (preset ? "the preset" : "here") << ".";
    }
  }
  std::string s = out.str();
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

// The paper's <k> ~ 6 near jamming in 3D against ours: where our contact
// number gets there, with and without the walls, and what the isostatic
// counts are. Every number from the tables and stage logs.
std::string k_in_3d(const System& s) {
  std::ostringstream md;
  double z_first = nan, rho_first = nan, rho_six = nan, z_last = nan;
  for (std::size_t r : s.order) {
    const double z = s.stages.at(r, "Z");
    if (!std::isfinite(rho_first) && rho(s, r) >= s.rho_j) {
      rho_first = rho(s, r);
      z_first = z;
    }
    if (!std::isfinite(rho_six) && std::isfinite(z) && z >= 6) rho_six = rho(s, r);
    z_last = z;
  }
  if (!std::isfinite(rho_first)) return {};
  md << "**⟨k⟩ in 3D** (`" << s.name << "`, " << integer(s.particles) << " spheres). The paper's ⟨k⟩ ≈ 6 near jamming (*paper*) "
     << "is the isostatic count of frictionless spheres (2d = 6 in d = 3); spheres with friction can jam with fewer "
        "contacts, down to d + 1 = 4 as μ → ∞. Ours (rattlers removed) is "
     << fixed(z_first, 2) << " at the first jammed stage (ρ = " << fixed(rho_first, 3) << ") and " << fixed(z_last, 2)
     << " at the last (ρ = " << fixed(rho(s, s.order.back()), 3) << "); ";
  if (std::isfinite(rho_six))
    md << "it first reaches 6 at ρ = " << fixed(rho_six, 3) << ", " << fixed(rho_six - s.rho_j, 3) << " above our ρ_J. ";
  else
    md << "it does not reach 6 in the data. ";
  md << "Counting wall contacts raises it by the amounts in the table above (W/N: wall contacts per sphere).\n\n";
  return md.str();
}

// Z (rattlers removed) at the first jammed stage of each 3D system, when there
// are several sizes: how the size moves it against the paper's ~6.
std::string k_in_3d_sizes(const std::vector<const System*>& d3) {
  if (d3.size() < 2) return {};
  std::vector<std::string> parts;
  for (const System* s : d3) {
    for (std::size_t r : s->order)
      if (rho(*s, r) >= s->rho_j) {
        parts.push_back(fixed(s->stages.at(r, "Z"), 2) + " with " + integer(s->particles) + " spheres (ρ = " +
                        fixed(rho(*s, r), 3) + ", ρ_J = " + fixed(s->rho_j, 3) + ")");
        break;
      }
  }
  return "**⟨k⟩ in 3D against the size.** Z (rattlers removed) at the first jammed stage: " + join(parts, "; ") +
         ". The paper's ≈ 6 is for ≈ " + integer(paper_values("3d-hertz").particles) + " spheres (*paper*).\n\n";
}
}  // namespace

void show_paper_range(System& s) {
  s.shown.clear();
  const double top = std::stod(paper_values(s.name).rho_max);
  for (std::size_t r : s.order)
    if (rho(s, r) <= top + kRangeSlack) s.shown.push_back(r);
}

// rho_J at the sub-stage resolution: every --refined set beside the stage
// estimate of the system it refines.
std::string refined_section(const std::vector<System>& systems, const std::vector<RefinedRhoJ>& refined,
                            const Options& options) {
  std::ostringstream md;
  md << "### ρ_J at the sub-stage resolution\n\n";
  if (refined.empty()) {
    md << "Not measured for the data on this page: no ensemble was given with its refinement (`repro-report "
          "--refined`, from `compress-demo --refine-step`). The stage estimate above cannot resolve ρ_J finer than "
          "the stage spacing Δρ = 0.02 where every realization jumps inside one stage.\n\n";
    return md.str();
  }
  md << "Each realization jumps between two consecutive stages Δρ = 0.02 apart: the pair with the steepest rise of "
        "its own Z_all = 2C/N (the estimator above, applied to one realization), its *stage bracket*. From the state "
        "at the bracket's lower end, copies of the run (the main trajectory is the same bits with or without them; "
        "`compress-demo --refine-step`, [data/README.md](data/README.md), \"Refined ρ_J\") measured, with a stage's compression at v0 and "
        "its relaxation rule, whether a packing is jammed: Z_all at least halfway from the lower stage's value to "
        "the upper stage's (the half-rise crossing, where the steepest rise lies for a jump). **Probes** compress "
        "from the lower stage straight to a packing fraction inside the bracket, the stage itself stopped early; a "
        "bisection over multiples of δρ locates the jump of our protocol to δρ, and a realization's refined ρ_J is "
        "the midpoint of its largest unjammed and smallest jammed packing fraction. **Steps** are sub-stages of δρ "
        "one after the other, each compressed and relaxed like a stage: a finer protocol, which goes on to its own "
        "first jammed sub-stage (at most one stage spacing past the bracket).\n\n";
  md << "| system | particles | realizations resolved | stage bracket (widest) | Z_all at the bracket's ends "
        "(mean) | δρ | refined ρ_J (probes) | sd between realizations | range | stage estimate (above) | steps of "
        "δρ: jammed within a stage spacing past the bracket | ρ_J of the steps | ρ_J (paper) |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : refined) {
    const System* main = nullptr;
    for (const auto& s : systems)
      if (s.name == r.name && s.particles == r.particles) main = &s;
    std::string stage_estimate = "—";
    if (main) stage_estimate = fixed(main->rho_j, 3);
    else
      for (const auto& c : options.size_checks)
        if (c.name == r.name) {
          const System other = load_system(c);
          if (other.particles == r.particles) stage_estimate = fixed(other.rho_j, 3) + " (size check)";
        }
    std::string count = integer(static_cast<double>(r.rho_j.size())) + " of " + integer(r.realizations);
    if (r.unresolved) count += " (" + integer(static_cast<double>(r.unresolved)) + " not narrowed)";
    std::string steps = integer(static_cast<double>(r.fine_jammed)) + " of " + integer(static_cast<double>(r.refined));
    if (std::isfinite(r.fine_unjammed_max))
      steps += (r.fine_jammed == 0 ? " (none jammed; unjammed up to ρ = " : " (the others unjammed up to ρ = ") +
               fixed(r.fine_unjammed_max, 4) + ")";
    md << "| " << r.name << " | " << integer(r.particles) << " | " << count << " | [" << fixed(r.bracket_lo, 3)
       << ", " << fixed(r.bracket_hi, 3) << "] | " << fixed(r.z_lo, 2) << " → " << fixed(r.z_hi, 2) << " | "
       << general(r.step, 4) << " | **" << pm(r.mean, r.se, 4) << "** | " << fixed(r.sd, 4) << " | "
       << fixed(r.min, 4) << " – " << fixed(r.max, 4) << " | " << stage_estimate << " | " << steps << " | "
       << (r.fine_jammed ? pm(r.fine_mean, r.fine_se, 4) : std::string("—")) << " | "
       << paper_values(r.name).rho_j << " |\n";
  }
  md << "\nF1 and F3 below are judged on the refined ρ_J (probes) where this table has one for the system judged "
        "(the other findings keep the stage estimate).\n\n";
  return md.str();
}

std::string build_report(std::vector<System>& systems, const Options& options, double fmax) {
  Criteria crit;
  // rho_J refined: each set refines the main system of its name and size (the
  // size checks are matched where they are loaded).
  std::vector<RefinedRhoJ> refined;
  for (const auto& in : options.refined) refined.push_back(load_refined(in));
  auto refine = [&](System& s) {
    for (const auto& r : refined)
      if (r.name == s.name && r.particles == s.particles) s.rho_j_refined = r.mean;
  };
  for (auto& s : systems) refine(s);
  std::ostringstream md;
  md << "# Reproducing the paper: our numbers next to Kovalcinova, Taranto & Kondic\n\n";
  md << "<!-- Generated by repro-report (apps/report) from the ensemble tables; do not edit by hand. "
        "Regenerate with the repro-report command at the end of the page. -->\n\n";
  md << "This page is **generated** by `repro-report` from the ensemble tables of `compress-demo --realizations R "
        "--analyze` (layout and schema: [ensembles.md](ensembles.md)). Every number on it comes from those tables, "
        "except the paper's values, which are marked *paper*. The paper is Kovalcinova, Taranto & Kondic, *Properties "
        "of interaction networks in compressed two and three dimensional particulate systems* (Secs. III–V).\n\n";

  // --- the data ---
  md << "## The data\n\n";
  md << "| system | preset | dim | law | particles (ours) | particles (paper) | realizations (ours) | realizations "
        "(paper) | stages | ρ range | build (run.txt) |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& s : systems) {
    const auto pv = paper_values(s.name);
    md << "| " << system_label(s.name) << " | `" << s.name << "` | " << s.dim << " | " << s.law << " | "
       << integer(s.particles) << " | ≈ " << integer(pv.particles) << " | " << integer(s.realizations) << " | "
       << kPaperRealizations << " | " << s.order.size() << " | " << fixed(rho(s, s.order.front()), 3) << " – "
       << fixed(rho(s, s.order.back()), 3) << " | " << builds_text(s) << " |\n";
  }
  md << "\n";
  md << "The build is the `git describe` of the compress-demo that ran the DEM (run.txt `build`, and `resumed_build` "
        "where a run was continued by another binary), so a reader can rebuild the same binary.";
  {
    // The analysing binary, where tables/analysis.txt records it (it may be
    // newer than the DEM's: the analysis reads the runs, it changes none).
    std::vector<std::string> analysed;
    for (const auto& s : systems)
      if (!s.analysis_build.empty())
        analysed.push_back("`" + s.name + "` `" + s.analysis_build + "`");
    if (!analysed.empty())
      md << " The tables were computed from those runs by the analysis of compress-demo (tables/analysis.txt "
            "`build`; it reads the runs and changes none): "
         << join(analysed, ", ") << ".";
  }
  md << "\n\n";
  bool fewer = false;
  for (const auto& s : systems) fewer = fewer || s.realizations < kPaperRealizations;
  for (const auto& s : systems) {
    const auto pv = paper_values(s.name);
    fewer = fewer || s.particles < pv.particles;
  }
  if (fewer)
    md << "**Smaller than the paper's ensemble.** Fewer particles and/or fewer realizations than the paper (20 "
          "realizations of ≈ 2000 disks / ≈ 4000 spheres, *paper*); the full-size run is given under \"Cost and "
          "commands\" below. Conclusions that need large systems are marked where they fail.\n\n";
  for (const auto& s : systems) {
    const double reached_min = [&] {
      double m = std::numeric_limits<double>::infinity();
      for (double x : s.stages.col("realizations"))
        if (std::isfinite(x)) m = std::min(m, x);
      return m;
    }();
    if (reached_min < s.realizations)
      md << "- `" << s.name << "`: some stages were reached by only " << integer(reached_min) << " of "
         << integer(s.realizations) << " realizations (stages.csv `realizations`).\n";
  }

  // --- F_max ---
  md << "## F_max and the ρ range shown\n\n";
  md << "The paper shows every measure only up to the ρ where the mean force ⟨F⟩ (averaged over realizations) reaches "
        "F_max = min over systems of F'_max, F'_max = max over ρ of ⟨F⟩ (Sec. III), so that all systems cover the same "
        "range of forces. Here ⟨F⟩ is in newtons (stages.csv `mean_force_si`), since the force unit differs between "
        "the two laws ([dem.md](dem.md)).\n\n";
  md << "F_max = **" << general(fmax, 5) << " N**.\n\n";
  // The same rule with <F> in simulation units (m̄ d_ave/τ_c², a different unit per law), for comparison.
  double fmax_sim = std::numeric_limits<double>::infinity();
  for (const auto& s : systems) {
    double m = -std::numeric_limits<double>::infinity();
    for (double x : s.stages.col("mean_force"))
      if (std::isfinite(x)) m = std::max(m, x);
    fmax_sim = std::min(fmax_sim, m);
  }
  auto cut_rho = [&](const System& s, const std::string& column, double cap) {
    double last = nan;
    for (std::size_t r : s.order) {
      const double x = s.stages.at(r, column);
      if (std::isfinite(x) && x > cap * (1 + 1e-12)) break;
      last = rho(s, r);
    }
    return last;
  };
  md << "| system | F'_max (N) | largest ρ with ⟨F⟩ ≤ F_max (ours) | stages shown | ρ_max (paper) | the same rule in "
        "simulation units | cap in the tables (N) |\n|---|---|---|---|---|---|---|\n";
  // The cap an analysis applied: the capped analysis directory's (--capped), else the tables' own.
  std::map<std::string, double> caps;
  for (const auto& s : systems) {
    double cap = s.transitions.at_or_nan(0, "mean_force_cap_si");
    auto it = options.capped.find(s.name);
    if (it != options.capped.end()) {
      const auto t = io::read_csv_table(it->second / "tables" / "transitions.csv");
      if (t.row_count() == 0 || !t.has_column("mean_force_cap_si"))
        throw InputError((it->second / "tables" / "transitions.csv").string() + ": no row or no column 'mean_force_cap_si'");
      cap = t.number(0, "mean_force_cap_si").value_or(nan);
    }
    caps[s.name] = cap;
    md << "| " << s.name << " | " << general(s.fmax_own, 5) << " | "
       << (s.shown.empty() ? std::string("—") : fixed(rho(s, s.shown.back()), 3)) << " | " << s.shown.size() << " of "
       << s.order.size() << " | " << paper_values(s.name).rho_max << " | "
       << (s.stages.has("mean_force") ? fixed(cut_rho(s, "mean_force", fmax_sim), 3) : std::string("—")) << " | "
       << (std::isfinite(cap) ? general(cap, 5) : std::string("none"))
       << (it_capped(options, s.name) ? " (capped analysis)" : "") << " |\n";
  }
  {
    // Runs that end at the paper's rho_max (a preset's last stage) leave the
    // rule only the choice of cutting earlier; runs that go on past it (e.g.
    // --rho-max 0.95) let the rule, not where a run stops, end the range.
    std::vector<std::string> past, at;
    for (const auto& s : systems) {
      if (const auto last = past_paper_rho_max(s))
        past.push_back("`" + s.name + "` to " + fixed(*last, 3) + " (the rule: " +
                       (s.shown.empty() ? std::string("—") : fixed(rho(s, s.shown.back()), 3)) + "; the paper: " +
                       paper_values(s.name).rho_max + ")");
      else
        at.push_back("`" + s.name + "`");
    }
    if (past.empty())
      md << "\nOur runs end at the paper's largest ρ of each system (the presets' last stage), so the ρ range the paper "
            "shows is our whole run and the rule can only cut a system earlier; ";
    else
      md << "\nOur runs go on past the paper's largest ρ (" << join(past, ", ")
         << (at.empty() ? std::string() : "; " + join(at, ", ") + (at.size() == 1 ? " ends" : " end") + " at the paper's")
         << "), so the rule, not where a run stops, decides how far each system is shown under it; ";
    md << "a rule that cuts a system earlier than the paper's ρ_max shows that the systems' mean forces compare "
          "differently in our DEM than in the paper's. ";
  }
  {
    bool mismatch = false;
    for (const auto& s : systems) {
      const double cap = caps[s.name];
      if (!std::isfinite(cap) || std::abs(cap - fmax) > 1e-6 * fmax) mismatch = true;
    }
    if (mismatch)
      md << "No analysis with this cap was given (its tables' `in_range` column and figures follow the cap); run "
            "`compress-demo ... --analyze --mean-force-max "
         << general(fmax, 10) << "` (scripts/reproduce.sh does) and pass it with `--capped NAME=DIR`.";
    else if (!options.capped.empty())
      md << "The capped analyses (`--mean-force-max` = F_max, tables and figures restricted to the stages above) are in "
            "the directories listed under \"Cost and commands\"; the figures on this page show whole runs.";
  }
  md << "\n\n";

  // --- numbers ---
  md << "## Numbers next to the paper's\n\n";
  const bool fit_all = !systems.empty() && systems.front().stages.has("Z_all");
  const bool steepest = !systems.empty() && systems.front().transitions.has("rho_J_tanh");
  md << "ρ_J is the inflection point of "
     << (fit_all ? "the contact number of every particle, Z_all = 2C/N (rattlers included: unlike the non-rattler "
                   "Z it is defined and smooth at the dilute stages, where nearly every particle is a rattler)"
                 : "Z(ρ)")
     << (steepest ? ": the steepest rise of its stage means, refined by a parabola through the neighbouring slopes "
                    "(transitions.csv `rho_J`; a tanh fit over every (realization, stage) point is shown beside it, "
                    "`rho_J_tanh`: Z keeps rising after the jump, which pulls a symmetric tanh's centre above the "
                    "jump)"
                  : ", by a tanh fit over every (realization, stage) point (transitions.csv)")
     << " ([statistics.md](statistics.md), [ensembles.md](ensembles.md)); its ± is a parametric bootstrap: the estimate repeated "
     << options.bootstrap
     << " times on the stage means with each Z drawn from N(Z, Z_se) (stages drawn independently, so the correlation "
        "of a realization's stages is ignored and the ± is a lower bound on the realization-to-realization spread; "
        "nor can it see the stage spacing). Where sub-stages refined a system's ρ_J (\"ρ_J at the sub-stage "
        "resolution\" below), the table leads with the refined value, ± its standard error over the realizations, "
        "and gives the stage estimate beside it. "
        "⟨k⟩ = Z (non-rattlers) is the stage mean interpolated at ρ_J (± the interpolated standard error), and, "
        "where the tables have it, its value at the first stage with ρ ≥ ρ_J, the first jammed packing (the paper "
        "quotes ⟨k⟩ \"close to jamming\"). φ_c = ⟨k⟩/(⟨k²⟩ − ⟨k⟩) is given twice: **pooled**, the ratio of the "
        "stage-mean moments (Z and k2, interpolated at ρ_J), and the per-realization mean, the stage mean of each "
        "realization's own ratio (± its standard error); they differ where only some realizations are jammed "
        "(\"φ_c at each stage\" below). The paper's φ_c estimate assumes "
        "⟨k²⟩ ≈ ⟨k⟩², i.e. φ_c ≈ 1/(⟨k⟩ − 1); that column is computed from our ⟨k⟩.\n\n";
  md << "| system | quantity | ours | paper |\n|---|---|---|---|\n";
  for (const auto& s : systems) {
    const auto pv = paper_values(s.name);
    const RhoJError e = rho_j_error(s, options.bootstrap);
    const double width = s.transitions.at_or_nan(0, "rho_J_width");
    const double bracketed = s.transitions.at_or_nan(0, "rho_J_bracketed");
    // Where the sub-stages refined it, the refined rho_J leads (its ± the
    // standard error over realizations); the stage estimate's bootstrap ±
    // cannot see the stage spacing, so it is said to be blind to it.
    const RefinedRhoJ* own = nullptr;
    for (const auto& r : refined)
      if (r.name == s.name && r.particles == s.particles) own = &r;
    std::string rj;
    std::vector<std::string> notes;
    if (own) {
      rj = "**" + pm(own->mean, own->se, 4) + "**";
      notes.push_back("refined, ± its standard error over realizations; stage estimate " + fixed(s.rho_j, 3) +
                      " in the stage bracket [" + fixed(own->bracket_lo, 3) + ", " + fixed(own->bracket_hi, 3) + "]");
    } else {
      rj = pm(s.rho_j, e.se, 3);
      notes.push_back("stage estimate, its ± blind to the stage spacing Δρ = 0.02");
    }
    const double centre = s.transitions.at_or_nan(0, "rho_J_tanh");
    if (std::isfinite(centre)) notes.push_back("tanh fit: centre " + fixed(centre, 3) + ", width " + fixed(width, 3));
    else if (std::isfinite(width)) notes.push_back("tanh width " + fixed(width, 3));
    rj += " (" + join(notes, "; ") + ")";
    if (std::isfinite(bracketed) && bracketed == 0) rj += ", not bracketed by data";
    md << "| " << s.name << " | ρ_J | " << rj << " | " << pv.rho_j << " |\n";
    md << "| " << s.name << " | largest ρ shown (F_max rule) | "
       << (s.shown.empty() ? std::string("—") : fixed(rho(s, s.shown.back()), 3)) << " (last stage "
       << fixed(s.transitions.at_or_nan(0, "rho_max"), 3) << ") | " << pv.rho_max << " |\n";
    const double z = s.transitions.at_or_nan(0, "Z_at_rho_J");
    const double phi = s.transitions.at_or_nan(0, "phi_c_at_rho_J");
    md << "| " << s.name << " | ⟨k⟩ = Z at ρ_J | " << pm(z, interp_all(s, "Z_se", s.rho_j), 2) << " | "
       << pv.k_at_jamming << " |\n";
    md << "| " << s.name << " | φ_c at ρ_J | "
       << phi_c_pair(pooled_phi_c_at_rho(s, s.rho_j), pm(phi, interp_all(s, "phi_c_se", s.rho_j), 3))
       << "; 1/(⟨k⟩ − 1) = " << fixed(z > 1 ? 1 / (z - 1) : nan, 3) << " | " << pv.phi_c << " |\n";
    if (s.transitions.has("Z_jammed")) {
      const double rho_jammed = s.transitions.at_or_nan(0, "rho_jammed");
      const double zj = s.transitions.at_or_nan(0, "Z_jammed"), pj = s.transitions.at_or_nan(0, "phi_c_jammed");
      md << "| " << s.name << " | ⟨k⟩ = Z at the first jammed stage (ρ = " << fixed(rho_jammed, 3) << ") | "
         << fixed(zj, 2) << " | " << pv.k_at_jamming << " |\n";
      const auto jr = first_jammed_row(s);
      md << "| " << s.name << " | φ_c at the first jammed stage | "
         << phi_c_pair(jr ? pooled_phi_c_at_row(s, *jr) : nan, fixed(pj, 3)) << "; 1/(⟨k⟩ − 1) = "
         << fixed(zj > 1 ? 1 / (zj - 1) : nan, 3) << " | " << pv.phi_c << " |\n";
    }
    {
      // Cross-check: the steepest rise of the stage-mean Z between consecutive stages.
      double best = -std::numeric_limits<double>::infinity(), at = nan, zmid = nan;
      for (std::size_t k = 0; k + 1 < s.order.size(); ++k) {
        const double r0 = rho(s, s.order[k]), r1 = rho(s, s.order[k + 1]);
        const std::string q = s.stages.has("Z_all") ? "Z_all" : "Z";
        const double z0 = s.stages.at(s.order[k], q), z1 = s.stages.at(s.order[k + 1], q);
        if (!(r1 > r0) || !std::isfinite(z0) || !std::isfinite(z1)) continue;
        const double slope = (z1 - z0) / (r1 - r0);
        if (slope > best) {
          best = slope;
          at = 0.5 * (r0 + r1);
          zmid = 0.5 * (z0 + z1);
        }
      }
      md << "| " << s.name << " | cross-check: midpoint of the steepest step of the fitted quantity between stages (its value there) | " << fixed(at, 3)
         << " (" << fixed(zmid, 2) << ") | |\n";
    }
    if (e.replicates < options.bootstrap)
      md << "| " << s.name << " | bootstrap replicates fitted | " << e.replicates << " of " << options.bootstrap
         << " | |\n";
  }
  md << "\n";

  {
    md << "ρ_J, ours minus the paper's:";
    bool first = true;
    for (const auto& s : systems) {
      md << (first ? " " : ", ") << s.name << " " << (s.rho_j >= std::stod(paper_values(s.name).rho_j) ? "+" : "")
         << fixed(s.rho_j - std::stod(paper_values(s.name).rho_j), 3);
      first = false;
    }
    md << ". The paper notes that its values \"may be influenced by the system size\"; ours come from the particle "
          "counts in the table at the top, in a walled box whose walls hold a larger share of the particles the "
          "smaller the system. A wide tanh (its width above) means the contact number rises over several stages; "
          "where it keeps rising after the jump, the tanh's centre lies above the steepest rise.\n\n";
  }
  md << refined_section(systems, refined, options);
  md << phi_c_by_stage(systems);

  // --- findings: over the paper's rho range (primary) and under F_max ---
  std::vector<System> paper_range = systems;
  for (auto& s : paper_range) show_paper_range(s);
  const auto findings = evaluate_findings(paper_range, crit);
  const auto findings_fmax = evaluate_findings(systems, crit);

  // The size checks, and the findings judged with each in place of its main system.
  std::vector<System> checks;
  std::vector<Alternative> check_verdicts;
  for (const auto& in : options.size_checks) {
    System other = load_system(in);
    refine(other);
    show_paper_range(other);
    if (named(paper_range, other.name))
      check_verdicts.push_back({other.name + " at " + integer(other.particles) + " particles (" +
                                    integer(other.realizations) + " realizations)",
                                std::string(), evaluate_findings_with(paper_range, other, crit)});
    checks.push_back(std::move(other));
  }

  // --- the same presets at another size ---
  if (!checks.empty()) {
    md << "### System size\n\n"
          "The same presets run at another size. ρ_J by the same estimator; ⟨k⟩ and φ_c at the first stage with "
          "ρ ≥ ρ_J.\n\n";
    md << "| system | particles | realizations | ρ_J | ρ of the first jammed stage | ⟨k⟩ there | φ_c there (pooled; "
          "per-realization mean) | ρ_J (paper) |\n"
          "|---|---|---|---|---|---|---|---|\n";
    auto row = [&](const System& s) {
      md << "| " << s.name << " | " << fixed(s.particles, 0) << " | " << fixed(s.realizations, 0) << " | "
         << fixed(s.rho_j, 3) << " | " << fixed(s.transitions.at_or_nan(0, "rho_jammed"), 3) << " | "
         << fixed(s.transitions.at_or_nan(0, "Z_jammed"), 2) << " | "
         << [&] {
              const auto jr = first_jammed_row(s);
              return fixed(jr ? pooled_phi_c_at_row(s, *jr) : nan, 3) + "; " +
                     fixed(s.transitions.at_or_nan(0, "phi_c_jammed"), 3);
            }()
         << " | " << paper_values(s.name).rho_j << " |\n";
    };
    for (const auto& other : checks) {
      if (const System* s = named(systems, other.name)) row(*s);
      row(other);
    }
    md << "\n";
    if (!check_verdicts.empty()) {
      md << "The paper's findings (below) judged again with each of these in place of the main system of its preset "
            "(the other systems as they are), over the paper's ρ range; only the verdicts that change are listed:\n\n"
            "| in place of the main system | verdicts that change |\n|---|---|\n";
      for (const auto& a : check_verdicts) {
        std::string changes;
        for (std::size_t k = 0; k < a.findings.size() && k < findings.size(); ++k) {
          if (a.findings[k].verdict == findings[k].verdict) continue;
          changes += (changes.empty() ? "" : "; ") + findings[k].id + ": " + verdict_text(findings[k].verdict) +
                     " → **" + verdict_text(a.findings[k].verdict) + "**";
        }
        md << "| " << a.label << " | " << (changes.empty() ? "none (every verdict as in the main result)" : changes)
           << " |\n";
      }
      md << "\n";
    }
  }

  // --- contacts with the walls (the realizations' stages.csv) ---
  {
    // Every system of the page: the main ones, then the size checks.
    std::vector<const System*> all;
    for (const auto& s : systems) all.push_back(&s);
    for (const auto& s : checks) all.push_back(&s);
    bool any = false;
    for (const System* s : all) any = any || !s->run_stages.empty();
    if (any) {
      md << "### Contacts with the walls\n\n"
            "Our systems are walled boxes, and a small box puts a large share of its particles at a wall. The "
            "contact numbers above count particle–particle contacts only; here each realization's `run-rr/stages.csv` "
            "(C particle–particle contacts, W particle–wall contacts, N particles) gives both, averaged over the "
            "realizations at the first jammed stage (the first with ρ ≥ ρ_J) and at the last one: Z_pp = 2C/N "
            "(every particle, rattlers included, as Z_all), Z_walls = (2C + W)/N with a wall contact counted as a "
            "contact of its particle, and W/N, about the share of particles touching a wall.\n\n";
      md << "| system | particles | stage | ρ | realizations | Z_pp = 2C/N | Z_walls = (2C + W)/N | W/N | ⟨k⟩ (paper) |\n"
            "|---|---|---|---|---|---|---|---|---|\n";
      for (const System* sp : all) {
        const System& s = *sp;
        if (s.run_stages.empty()) continue;
        std::vector<std::size_t> rows;  // stage rows: the first jammed and the last
        for (std::size_t r : s.order)
          if (rho(s, r) >= s.rho_j) {
            rows.push_back(r);
            break;
          }
        if (!s.order.empty() && (rows.empty() || rows.back() != s.order.back())) rows.push_back(s.order.back());
        for (std::size_t r : rows) {
          // Table stage k is run stage k - 1 (docs/ensembles.md).
          const long run_stage = std::lround(s.stages.at(r, "stage")) - 1;
          double zpp = 0, zw = 0, wn = 0;
          int n = 0;
          for (const auto& t : s.run_stages) {
            for (std::size_t k = 0; k < t.rows(); ++k) {
              if (std::lround(t.at(k, "stage")) != run_stage) continue;
              const double c = t.at(k, "contacts"), w = t.at(k, "wall_contacts");
              if (!std::isfinite(c) || !std::isfinite(w) || !(s.particles > 0)) continue;
              zpp += 2 * c / s.particles;
              zw += (2 * c + w) / s.particles;
              wn += w / s.particles;
              ++n;
            }
          }
          if (n == 0) continue;
          md << "| " << s.name << " | " << integer(s.particles) << " | "
             << (r == rows.front() && rho(s, r) >= s.rho_j ? "first jammed" : "last") << " | "
             << fixed(rho(s, r), 3) << " | " << n << " | " << fixed(zpp / n, 2) << " | " << fixed(zw / n, 2) << " | "
             << fixed(wn / n, 3) << " | " << paper_values(s.name).k_at_jamming << " |\n";
        }
      }
      md << "\n";
      std::vector<const System*> d3;
      for (const System* s : all)
        if (s->dim == 3) {
          md << k_in_3d(*s);
          d3.push_back(s);
        }
      md << k_in_3d_sizes(d3);
    }
  }


  // --- the sensitivity study (2d-hertz, one option changed at a time) ---
  std::vector<Alternative> sensitivity_verdicts;
  if (options.sensitivity) {
    SensitivityInput in;
    in.dir = *options.sensitivity;
    in.systems = &paper_range;
    in.findings = &findings;
    in.criteria = crit;
    in.paper_rho_j = std::stod(paper_values("2d-hertz").rho_j);
    SensitivityResult sr = sensitivity_section(in);
    md << sr.markdown;
    sensitivity_verdicts = std::move(sr.alternatives);
  }
  md << lammps_protocol_section(options);
  md << "## The paper's qualitative findings, one by one\n\n";
  md << "Each finding of Secs. III–V became a criterion that the tables either meet or not. Common definitions: "
        "*below jamming* is ρ < ρ_J − "
     << fixed(crit.below_gap, 2) << ", *near jamming* |ρ − ρ_J| ≤ " << fixed(crit.near, 2) << ", *well beyond* ρ ≥ ρ_J + "
     << fixed(crit.beyond, 2)
     << " (the protocol's step is Δρ = 0.02, *paper*); ρ_J is each system's own. \"se\" is the standard error over "
        "realizations from the tables.\n\n";
  md << "**Which stages.** The verdicts and evidence below use the stages up to the paper's largest ρ of each system "
        "(0.906, 0.890, 0.710, *paper*), i.e. the ρ range the paper shows. The paper obtained that range from its F_max "
        "rule; with our DEM the same rule cuts the systems elsewhere (table above), so the verdicts under F_max are "
        "given in a second column for comparison.\n\n";
  std::size_t n_holds = 0, n_fails = 0, n_unmeas = 0;
  for (const auto& f : findings) {
    if (f.verdict == Verdict::holds) ++n_holds;
    if (f.verdict == Verdict::fails) ++n_fails;
    if (f.verdict == Verdict::unmeasurable) ++n_unmeas;
  }
  const B2Summary b2 = evaluate_b2(paper_range, crit);
  const B2Summary b2_fmax = evaluate_b2(systems, crit);
  md << "Summary (the paper's ρ range): " << n_holds << " hold, " << n_fails << " do not hold, " << n_unmeas
     << " are not measurable here (of " << findings.size() << "; B2 in its own section below).\n\n";
  md << "| # | finding | verdict (the paper's ρ range) | verdict under F_max |\n|---|---|---|---|\n";
  for (std::size_t k = 0; k < findings.size(); ++k)
    md << "| " << findings[k].id << " | " << findings[k].title << " | **"
       << verdict_text(findings[k].verdict) << "** | " << verdict_text(findings_fmax[k].verdict) << " |\n";
  if (b2.present)
    md << "| B2 | B2 = 0 below ρ_J and growing beyond (3D) | flag complex: **"
       << verdict_text(b2.flag) << "**; 2-skeleton: **" << verdict_text(b2.skeleton) << "** | flag complex: "
       << verdict_text(b2_fmax.flag) << "; 2-skeleton: " << verdict_text(b2_fmax.skeleton) << " |\n";
  md << "\n";
  for (const auto& f : findings) {
    md << "### " << f.id << ". " << f.title << " — " << verdict_text(f.verdict) << "\n\n";
    md << "*Paper.* " << f.paper << "\n\n";
    md << "*Criterion.* " << f.criterion << "\n\n";
    md << "*Evidence.*\n\n" << f.evidence << "\n";
    md << "*Verdict:* **" << verdict_text(f.verdict) << "**.";
    if (!f.reason.empty()) md << " Likely reason: " << f.reason;
    md << "\n\n";
    const std::size_t k = static_cast<std::size_t>(&f - findings.data());
    const std::string elsewhere = measured_elsewhere(k, findings, check_verdicts, sensitivity_verdicts);
    if (!elsewhere.empty()) md << "*Measured elsewhere.* " << elsewhere << "\n\n";
  }

  // --- B2 ---
  md << "## B2: flag complex or 2-skeleton\n\n";
  md << "The paper (Sec. V A): \"in 3D, B2 vanishes for ρ < ρ_J and grows in a monotonous fashion as ρ increases beyond "
        "ρ_J\", and (Sec. V C) \"TP2 ≈ 0 for ρ < ρ_J and increases monotonously for ρ > ρ_J\". forcenet's default complex "
        "is the flag complex: every clique of contacts is filled, tetrahedra included, so the smallest cavities of a "
        "sphere packing — four mutually touching spheres — are never voids. The 2-skeleton keeps the triangles but leaves tetrahedra hollow, so every 4-clique of "
        "contacts is a void (stages.csv `B2_skel_N`, `TP2_skel_N`; `pd-tool --max-simplex-dim 2`).\n\n";
  if (!b2.present) {
    md << "No 3D system with B2 columns in this report.\n\n";
  } else {
    for (const auto& s : paper_range) {
      if (s.name != "3d-hertz") continue;
      double flag = 0, skel = 0;
      for (std::size_t r : s.shown) {
        const double a = s.stages.at(r, "B2_N"), b = s.stages.at_or_nan(r, "B2_skel_N");
        if (std::isfinite(a)) flag = std::max(flag, a);
        if (std::isfinite(b)) skel = std::max(skel, b);
      }
      md << "In our 3D data the largest B2/N over ρ is " << general(flag) << " in the flag complex and "
         << general(skel) << " in the 2-skeleton.\n\n";
    }
    std::ostringstream cr;
    md << "*Criterion* (for each of B2/N and TP2/N, each complex, F_th = 0): *vanishes below* — the largest value over "
          "the shown stages with ρ < ρ_J − "
       << fixed(crit.below_gap, 2) << " is below " << general(crit.b2_zero)
       << "; *grows monotonously beyond* — over the shown stages with ρ > ρ_J + " << fixed(crit.below_gap, 2)
       << " no step falls by more than twice its combined standard error (5 % of the final value where the table has "
          "no standard error), and the last value exceeds the first and is at least "
       << general(crit.b2_zero) << " and ten times the largest value below.\n\n";
    md << b2.evidence << "\n";
    auto says = [](Verdict flag, Verdict skel) {
      if (flag == Verdict::holds && skel != Verdict::holds) return "the flag complex matches the paper's statement";
      if (skel == Verdict::holds && flag != Verdict::holds) return "the 2-skeleton matches the paper's statement, the flag complex does not";
      if (skel == Verdict::holds && flag == Verdict::holds) return "both complexes match the paper's statement";
      return "neither complex matches the paper's statement";
    };
    md << "**Which one matches:** for B2, " << says(b2.flag, b2.skeleton) << "; for TP2, "
       << says(b2.flag_tp, b2.skeleton_tp)
       << ". The paper does not say which complex its B2 was computed on (it used JavaPlex); where only the "
          "2-skeleton matches, its B2 most likely counts hollow tetrahedra, i.e. comes from a complex built up to "
          "triangles only.\n\n";
    md << "<details><summary>B2/N and TP2/N per shown stage (3d-hertz)</summary>\n\n" << b2.table << "\n</details>\n\n";
  }

  // --- figures ---
  md << "## Figures\n\n";
  const fs::path out_dir = fs::absolute(options.out).parent_path();
  const fs::path fig_dir =
      fs::absolute(options.figures_dir ? *options.figures_dir : out_dir / "figures" / "reproduction");
  // With --draw-figures every system's figures are drawn from its tables into
  // a scratch directory first; the page then names figures by system, never by
  // the scratch path, so it does not depend on where that was.
  std::optional<ScratchDir> scratch;
  std::map<std::string, fs::path> source_dir;
  for (const auto& s : systems) {
    if (!options.draw_figures) {
      source_dir[s.name] = s.dir / "figures";
      continue;
    }
    if (!scratch) scratch.emplace();
    figures::FigureOptions fo;
    fo.out_dir = scratch->path() / s.name;
    figures::render_ensemble_figures(s.dir, fo);
    source_dir[s.name] = fo.out_dir;
  }
  auto shown_source = [&](const System& s, const std::string& name) {
    return options.draw_figures ? s.name + ": " + name + ".png (drawn)" : (source_dir[s.name] / (name + ".png")).string();
  };
  std::vector<std::string> missing, too_large;
  bool any_figure = false;
  for (const auto& name : options.figures) {
    std::ostringstream block;
    bool any = false;
    for (const auto& s : systems) {
      const fs::path src = source_dir[s.name] / (name + ".png");
      if (!fs::exists(src)) {
        missing.push_back(shown_source(s, name));
        continue;
      }
      const double kb = static_cast<double>(fs::file_size(src)) / 1024;
      if (kb > options.max_figure_kb) {
        std::string item(1, '`');
        item += shown_source(s, name);
        item += "` (";
        item += fixed(kb, 0);
        item += " kB)";
        too_large.push_back(item);
        continue;
      }
      fs::create_directories(fig_dir);
      const fs::path dst = fig_dir / (s.name + "-" + name + ".png");
      const std::string bytes = read_bytes(src);
      io::write_file_atomically(dst, [&](std::ostream& o) { o.write(bytes.data(), static_cast<std::streamsize>(bytes.size())); });
      block << "![" << s.name << ": " << caption_of(name) << "](" << fs::relative(dst, out_dir).generic_string()
            << ")\n";
      any = true;
    }
    if (any) {
      md << "### " << caption_of(name) << "\n\n" << block.str() << "\n";
      any_figure = true;
    }
  }
  if (!any_figure) md << "No figure was found.\n\n";
  if (!missing.empty()) {
    md << "Missing figures (not copied):";
    for (const auto& m : missing) md << " `" << m << "`";
    md << ".\n\n";
  }
  if (!too_large.empty()) {
    md << "Figures larger than " << fixed(options.max_figure_kb, 0) << " kB (not copied):";
    for (std::size_t k = 0; k < too_large.size(); ++k) md << (k ? ", " : " ") << too_large[k];
    md << ".\n\n";
  }
  if (options.draw_figures)
    md << "These figures were drawn from the tables by repro-report (`--draw-figures`); every figure of the paper, "
          "with the gnuplot script that draws it, comes from `forcenet-plot ensemble DIR` on an ensemble directory "
          "(`compress-demo --analyze` draws them too).\n\n";
  else
    md << "Every figure of the paper (and the gnuplot script that drew it) is in each ensemble's `figures/` directory.\n\n";

  // --- the DEM's reading ---
  md << "## What a reader comparing numbers must know about our DEM\n\n";
  md << "The full model, units and every reading of the paper are in [dem.md](dem.md). What matters here:\n\n";
  {
    const GridStart g2 = grid_start(paper_values("2d-hertz").particles, 2, 50);
    md << "- **The 2D start.** The paper's ≈ 2000 disks (*paper*) do not fit on a grid in its 50 × 50 box (*paper*) "
          "without overlaps, so our DEM keeps the particle count and lets the grid set the start box: "
       << integer(g2.sites) << "² sites, a start box of " << fixed(g2.box, 1) << " d_ave (ρ0 = " << fixed(g2.rho0, 3)
       << "), which passes through the paper's 50 × 50 at ρ = " << fixed(g2.rho_at_paper_box, 3)
       << ", before any stage the paper analyses (computed here with the rule of dem.md).\n";
    for (const auto& s : systems) {
      const double count = get_number(s.run, "count");
      const double side = get_number(s.run, "box_side");
      if (!std::isfinite(count) || !std::isfinite(side)) continue;
      const GridStart g = grid_start(count, s.dim, side);
      md << "- `" << s.name << "` here: " << integer(count) << " particles, nominal side " << general(side)
         << " d_ave, grid " << integer(g.sites) << (s.dim == 2 ? "²" : "³") << ", start box " << fixed(g.box, 2)
         << " d_ave, ρ0 = " << fixed(g.rho0, 3) << " (run-01/run.txt).\n";
    }
    md << "- **Force units.** Simulation units are m̄ d_ave/τ_c², and τ_c differs between the laws, so ⟨F⟩ is compared "
          "in newtons for F_max (above).\n";
    md << "- **Zero-force rule.** The paper's rule \"F_n = 0 when the damping exceeds the elastic force\" is read as "
          "clipping attractive forces (the literal reading cannot reach the intended restitution coefficient); γ_n is "
          "calibrated to the restitution coefficient given in dem.md at impact speed v0 (the paper gives none).\n";
    md << "- **Integrator and damping.** Velocity Verlet instead of the paper's predictor–corrector, which is unstable "
          "at the paper's time step in dense packings; the damping of every contact is capped (damping limit). In dense "
          "2D states the cap acts on nearly every contact, so the relaxation dynamics there is the cap's; the relaxed "
          "end states are what the snapshots record.\n";
    {
      bool shorter = false;
      for (const auto& s : systems) {
        const double w = get_number(s.run, "relax_window");
        shorter = shorter || (std::isfinite(w) && w < kPaperRelaxWindow);
      }
      md << "- **Relaxation windows.** The paper relaxes in windows of 1.5 × 10^5 steps (*paper*); "
         << (shorter ? "the small presets use shorter windows (below)." : "so do ours (below).");
    }
    {
      // Whether every stage met the kinetic-energy criterion before the cap of
      // 40 windows (stages.csv `relaxed`), where the realizations' logs say.
      std::size_t logged = 0, total = 0;
      std::vector<std::string> unrelaxed;
      for (const auto& s : systems) {
        std::size_t n = 0, bad = 0;
        bool has = false;
        for (const auto& t : s.run_stages) {
          if (!t.has("relaxed")) continue;
          has = true;
          for (std::size_t r = 0; r < t.rows(); ++r) {
            ++n;
            bad += t.at(r, "relaxed") == 0 ? 1 : 0;
          }
        }
        if (!has) continue;
        ++logged;
        total += n;
        if (bad > 0) unrelaxed.push_back(s.name + " " + std::to_string(bad) + " of " + std::to_string(n));
      }
      if (logged > 0 && unrelaxed.empty())
        md << " Every stage of every realization met the relaxation criterion before the cap of 40 windows "
              "(run-rr/stages.csv `relaxed`, "
           << total << " stages of " << logged << (logged == 1 ? " system" : " systems") << ").";
      else if (!unrelaxed.empty())
        md << " **Stages that ended at the cap of 40 windows without relaxing** (run-rr/stages.csv `relaxed` = 0; their "
              "packings were still moving when measured): "
           << join(unrelaxed, ", ") << ".";
    }
    md << "\n";
    {
      // Realizations the DEM stopped part-way (tables/stopped.csv): named, with
      // where each stopped; their completed stages are in the tables.
      std::vector<std::string> parts;
      bool overload = false;
      auto add = [&](const System& s) {
        if (s.stopped.empty()) return;
        // Realizations that stopped in the same stage, at the same rho and for
        // the same cause are one entry (a paper-size ensemble may stop all ten).
        struct Group {
          std::string where;
          std::vector<std::string> realizations, seeds;
        };
        std::vector<Group> groups;
        for (const auto& x : s.stopped) {
          const std::string why = x.cause == "overload"  ? "an overload at rest"
                                  : x.cause == "blow-up" ? "an unstable step"
                                                         : "an error";
          overload = overload || x.cause == "overload";
          const std::string where = "after stage " + std::to_string(x.stages - 1) + " at ρ = " + fixed(x.rho, 3) +
                                    ", in the stage to ρ = " + fixed(x.stopped_target_rho, 3) + ": " + why;
          auto g = std::find_if(groups.begin(), groups.end(), [&](const Group& e) { return e.where == where; });
          if (g == groups.end()) g = groups.insert(groups.end(), Group{where, {}, {}});
          g->realizations.push_back(std::to_string(x.realization));
          g->seeds.push_back(x.seed);
        }
        std::vector<std::string> each;
        for (const auto& g : groups) {
          const bool one = g.realizations.size() == 1;
          each.push_back((one ? "realization " : "realizations ") + join(g.realizations, ", ") +
                         (one ? " (seed " : " (seeds ") + join(g.seeds, ", ") + ") " + g.where);
        }
        parts.push_back("`" + s.name + "` at " + integer(s.particles) + " particles, " + std::to_string(s.stopped.size()) +
                        " of " + integer(s.realizations) + " (" + join(each, "; ") + ")");
      };
      for (const auto& s : systems) add(s);
      for (const auto& s : checks) add(s);
      if (!parts.empty()) {
        md << "- **Realizations the DEM stopped.** " << join(parts, "; ")
           << ". The tables hold the stages each completed (`compress-demo --keep-stopped`, tables/stopped.csv; the "
              "DEM's message is in its run-rr/progress.txt), so the stages after it average fewer realizations "
              "(stages.csv `realizations`); the same seed and binary stop at the same step again.";
        if (overload)
          md << " An overload is a contact squeezed past the overlap limit (0.25 of the contact distance) while the "
                "packing is at rest: the contact law's own response to the compression, not an unstable step "
                "([dem.md](dem.md), \"Why a run ended\").";
        md << "\n";
      }
    }
    bool walls = false;
    for (const auto& s : systems) walls = walls || !s.run_stages.empty();
    const std::string walls_ref = walls ? ", and \"Contacts with the walls\" for the share of particles at a wall and "
                                          "the contact number with wall contacts counted"
                                        : "";
    for (const auto& s : systems) {
      if (s.dim != 3) continue;
      if (s.particles < paper_values(s.name).particles) {
        md << "- **3D jamming.** Frictional spheres in a small walled box jam earlier than the paper's 3D system; "
              "compare ρ_J above"
           << walls_ref << ".\n";
        continue;
      }
      // At the paper's size: how far ours is from the paper's, and the smaller box beside it.
      md << "- **3D jamming.** At the paper's size (" << integer(s.particles) << " spheres) ours jam at ρ_J = "
         << fixed(s.rho_j, 3)
         << (s.rho_j_refined ? " (refined: " + fixed(*s.rho_j_refined, 4) + ")" : std::string()) << " against the paper's "
         << paper_values(s.name).rho_j << " (*paper*)";
      for (const auto& c : checks)
        if (c.name == s.name && c.particles < s.particles)
          md << "; the " << integer(c.particles) << "-sphere size check jams at " << fixed(c.rho_j, 3)
             << ", in a box whose walls hold more of its spheres";
      md << (walls ? " (\"Contacts with the walls\" gives the share of particles at a wall)" : "") << ".\n";
    }
    md << "\n";
    md << "The DEM parameters of realization 1 of each system (`run-01/run.txt`):\n\n";
    md << "| system | integrator | dt (τ_c) | zero-force rule | μ | damping limit | relaxation window (steps) | γ_n |\n"
          "|---|---|---|---|---|---|---|---|\n";
    for (const auto& s : systems) {
      if (s.run.empty()) {
        md << "| " << s.name << " | (no run-01/run.txt) | | | | | | |\n";
        continue;
      }
      md << "| " << s.name << " | " << get(s.run, "integrator") << " | " << general(get_number(s.run, "dt")) << " | "
         << get(s.run, "rule") << " | " << get(s.run, "mu") << " | " << general(get_number(s.run, "damping_limit"))
         << " | " << get(s.run, "relax_window") << " | " << general(get_number(s.run, "gamma_n"), 6) << " |\n";
    }
    md << "\n";
  }

  // --- cost and commands ---
  md << "## Realizations, cost and commands\n\n";
  md << "Compute time is transitions.csv `cpu_seconds`: each DEM run's own time per stage (stages.csv `wall_seconds` of "
        "the single-threaded run, so on a busy machine it includes waiting for a core), summed over stages and "
        "realizations, plus the analysis's CPU time.\n\n";
  md << "| system | realizations | seeds | particles | compute time (all realizations) | per realization | "
        "wall time of the command that wrote the tables |\n|---|---|---|---|---|---|---|\n";
  double full_cost = 0, full_cost_window = 0;
  bool cost_known = true, window_known = true;
  std::vector<std::string> estimated_from_cpu;  // the systems whose realizations have a measured CPU
  // A refinement set with runs of its own (not a system's directory): the
  // same seeds again, for a system whose runs never reached their refinement.
  // Its measured CPU per realization belongs to that system's cost.
  auto own_set = [&](const System& s) -> const RefinedRhoJ* {
    for (const auto& r : refined)
      if (r.name == s.name && r.particles == s.particles && r.dir != s.dir && r.cost.measured_runs() > 0) return &r;
    return nullptr;
  };
  for (const auto& s : systems) {
    const double cpu = s.transitions.at_or_nan(0, "cpu_seconds");
    const double wall = s.transitions.at_or_nan(0, "wall_seconds");
    const double per = cpu / s.realizations;
    double seed0 = get_number(s.ensemble, "seed");
    if (!std::isfinite(seed0)) seed0 = get_number(s.ensemble, "base_seed");
    if (!std::isfinite(seed0)) seed0 = 1;  // docs/ensembles.md: the default base seed
    md << "| " << s.name << " | " << integer(s.realizations) << " | " << integer(seed0) << "–"
       << integer(seed0 + s.realizations - 1) << " | " << integer(s.particles) << " | " << hours(cpu) << " | "
       << hours(per) << " | " << hours(wall) << " |\n";
    const double window = get_number(s.run, "relax_window");
    // A realization's cost: its workers' measured CPU where some realization has
    // one, else the stages' compute time and the refinement's estimate.
    const double measured = s.cost.measured_per_run();
    if (std::isfinite(measured)) estimated_from_cpu.push_back(s.name);
    double one = std::isfinite(measured) ? measured : per + refine_time_per(s);
    if (const auto* r = own_set(s)) one += r->cost.measured_per_run();
    if (std::isfinite(one)) {
      const double by_particles = one * (paper_values(s.name).particles / s.particles) * kPaperRealizations;
      full_cost += by_particles;
      if (std::isfinite(window) && window > 0)
        full_cost_window += by_particles * (kPaperRelaxWindow / window);
      else
        window_known = false;
    } else {
      cost_known = false;
    }
  }
  md << "\n" << cost_of_steps(systems);
  {
    std::vector<std::string> sets;
    for (const auto& s : systems)
      if (const auto* r = own_set(s)) {
        sets.push_back("`" + s.name + "`'s (" + r->dir.generic_string() + ", " + integer(r->realizations) +
                       " realizations" + (std::isfinite(r->rho_max) ? " to ρ " + fixed(r->rho_max, 2) : std::string()) +
                       ") " + hours(r->cost.measured_per_run()) + " per realization" + cpu_coverage(r->cost));
      }
    if (!sets.empty())
      md << "The refinement set of a system whose runs the DEM stopped before their refinement ran the same seeds "
            "again, each with the refinement; its workers' measured CPU: "
         << join(sets, "; ") << ". The cost below adds it to that system's, per realization.\n\n";
  }
  // The docs test runs every sh block (docs/README.md, "Examples that run"):
  // these take hours or rewrite this page, so each is marked as a fragment.
  md << "The data on this page were made by:\n\n<!-- fragment: CPU hours of DEM runs -->\n```sh\n";
  if (!options.commands.empty()) {
    for (const auto& c : options.commands) md << c << "\n";
  } else {
    for (const auto& s : systems) {
      std::string size = get(s.ensemble, "size");
      const double cap = s.transitions.at_or_nan(0, "mean_force_cap_si");
      md << "compress-demo --preset " << s.name << " --size " << (size.empty() ? "small" : size) << " --realizations "
         << integer(s.realizations) << " --analyze"
         << (std::isfinite(cap) ? " --mean-force-max " + general(cap, 10) : std::string()) << " --out-dir "
         << shell_word(s.dir.generic_string()) << "\n";
    }
    md << "# (reconstructed from the tables: repro-report was not given --command)\n";
  }
  md << "```\n\n";
  md << "The paper's full ensemble (20 realizations of each system at the paper's size, *paper*) in one command:\n\n"
        "<!-- fragment: many CPU hours -->\n```sh\nscripts/reproduce.sh --size paper --realizations 20 --jobs 2\n```\n\n";
  bool at_paper_size = !systems.empty();
  for (const auto& s : systems)
    at_paper_size = at_paper_size && s.particles >= paper_values(s.name).particles &&
                    get_number(s.run, "relax_window") == kPaperRelaxWindow;
  if (cost_known && at_paper_size) {
    // Every system at the paper's size and window: only the number of realizations is scaled.
    md << "**Its cost**, from ours: " << (estimated_from_cpu.size() == systems.size() ? "the workers' measured CPU" :
                                                                                          "the time")
       << " per realization above";
    if (!estimated_from_cpu.empty() && estimated_from_cpu.size() < systems.size())
      md << " (measured CPU for " << join(estimated_from_cpu, ", ")
         << "; for the others the compute time and the refinement's estimate)";
    md << ", times 20 realizations, gives **" << hours(full_cost) << "** of CPU time for the three systems, about "
       << hours(full_cost / 2) << " of wall time with `--jobs 2` on a 2-core machine (no other work on it). "
       << "docs/performance.md has the measured runs it comes from.\n\n";
  } else if (cost_known) {
    md << "**Estimate** of its cost (an estimate, not a measurement): the measured time per realization above";
    if (!estimated_from_cpu.empty())
      md << " (the workers' measured CPU for " << join(estimated_from_cpu, ", ")
         << (estimated_from_cpu.size() == systems.size() ? "" : "; for the others the compute time and the refinement's estimate")
         << ")";
    md << ", scaled by the particle count (≈ 2000 / ≈ 4000, *paper*, against ours) and by 20 realizations, gives "
       << hours(full_cost) << " of CPU time in total; this counts the cost per step only and is a lower bound.";
    if (window_known)
      md << " Most steps are relaxation, and the paper-size presets relax in the paper's windows of 1.5 × 10^5 steps "
            "(*paper*) instead of ours (run.txt `relax_window`); scaling by that ratio as well gives about **"
         << hours(full_cost_window) << "** of CPU time, about " << hours(full_cost_window / 2)
         << " of wall time with `--jobs 2` on a 2-core machine.";
    md << " docs/performance.md has a measured paper-size run to compare with.\n\n";
  }
  else
    md << "The tables carry no CPU time, so no estimate of the full run's cost is given.\n\n";
  if (cost_known) {
    // Our realizations are not quite the command's: they may go on past the
    // paper's rho_max (--rho-max), and the DEM may have stopped some part-way.
    std::vector<std::string> past, stopped;
    for (const auto& s : systems) {
      if (const auto last = past_paper_rho_max(s)) past.push_back("`" + s.name + "` to " + fixed(*last, 3));
      if (!s.stopped.empty())
        stopped.push_back(std::to_string(s.stopped.size()) + " of " + integer(s.realizations) + " realizations of `" +
                          s.name + "`");
    }
    if (!past.empty() || !stopped.empty()) {
      md << "**What these times are of.** They are the cost of our runs, not a measurement of the command above";
      if (!past.empty())
        md << ": ours go on past the paper's largest ρ (" << join(past, ", ")
           << "), where that command stops at the paper's";
      if (!stopped.empty())
        md << (past.empty() ? ": " : "; ") << "the DEM stopped " << join(stopped, ", ")
           << " part-way (above), so their times lack the stages after the stop and the refinement of ρ_J";
      md << ".\n\n";
    }
  }
  {
    std::vector<std::string> small, full;
    for (const auto& s : systems)
      (s.particles < paper_values(s.name).particles ? small : full).push_back("`" + s.name + "`");
    auto list = [](const std::vector<std::string>& v) {
      std::string out;
      for (std::size_t k = 0; k < v.size(); ++k) out += (k == 0 ? "" : k + 1 == v.size() ? " and " : ", ") + v[k];
      return out;
    };
    if (!small.empty() && full.empty())
      md << "**This page comes from the small systems** (particle counts at the top); the paper-size ensemble was not "
            "run for it, the command above does it.\n\n";
    else if (!small.empty())
      md << "**Sizes on this page.** " << list(full) << " at the paper's size; " << list(small)
         << " smaller (particle counts at the top), for which the estimate above scales the measured time; the "
            "command above runs them at the paper's size too.\n\n";
  }
  md << (options.draw_figures ? "To regenerate this page and its figures from the tables above (run from the "
                                 "repository's root; build/release/apps/report/repro-report after a release build):"
                               : "To regenerate this page from existing ensembles:")
     << "\n\n<!-- fragment: rewrites this page -->\n```sh\nrepro-report" << regenerate_arguments(systems, options)
     << "\n```\n";
  return md.str();
}

}  // namespace forcenet::report
