#include "sensitivity.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>

#include "forcenet/ensemble/ensemble.hpp"
#include "forcenet/error.hpp"
#include "forcenet/io/csv_table.hpp"
#include "forcenet/topology/network_stats.hpp"
#include "format.hpp"

namespace forcenet::report {

namespace fs = std::filesystem;

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// The name of the main 2d-hertz ensemble when it is the base of the settings
// at its own size (NAME-paper, sensitivity.sh).
constexpr const char* kMainName = "main 2d-hertz";

struct Realization {
  std::string name;  // run-rr
  bool complete = false;
  std::string failed;  // progress.txt's state when the DEM stopped the run ("failed: ..."), else empty
  double rho_j = nan;
  Table stages;
};

struct Setting {
  std::string name;
  fs::path dir;
  std::map<std::string, std::string> ensemble;
  double planned = nan;  // ensemble.txt realizations
  double particles = nan;
  std::vector<Realization> runs;
  std::size_t stopped = 0;  // realizations the DEM stopped (Realization::failed)
  std::vector<std::string> builds;  // distinct, in order of first appearance
  bool builds_missing = false;      // some run.txt names no build
  // Over the complete realizations.
  std::size_t complete = 0;
  double rho_j = nan, rho_j_se = nan;
  double z_pp = nan, z_walls = nan, w_share = nan;  // at the first stage with rho >= rho_j, each realization
  // From tables/transitions.csv, when the ensemble was analysed with every realization.
  bool tables = false;
  double table_rho_j = nan, z_jammed = nan, phi_c_jammed = nan, phi_c_pooled_jammed = nan;
  // rho_J refined to the sub-stage step (run-rr/refine.csv, docs/data/README.md
  // "Refined rho_J"), over the complete realizations whose probes resolved it.
  std::vector<ensemble::RealizationRefinement> refinements;
  ensemble::RefinedJamming refined;
  // Stages that ended at the window cap without meeting the relaxation
  // criterion (stages.csv relaxed = 0), over all its realizations, and their rho range.
  std::size_t stages = 0, unrelaxed = 0;
  double unrelaxed_lo = nan, unrelaxed_hi = nan;
};

double number_or_nan(const std::string& s) {
  try {
    std::size_t used = 0;
    const double v = std::stod(s, &used);
    return used == s.size() ? v : nan;
  } catch (const std::exception&) {
    return nan;
  }
}

// ensemble.txt values as a reader wants them: 0.20000000000000001 as 0.2.
std::string shown_value(const std::string& v) {
  const double x = number_or_nan(v);
  return std::isfinite(x) ? general(x, 6) : v;
}

Setting load_setting(const fs::path& dir) {
  Setting s;
  s.name = dir.filename().string();
  s.dir = dir;
  s.ensemble = read_key_values(dir / "ensemble.txt");
  const auto get = [&](const char* key) {
    const auto it = s.ensemble.find(key);
    if (it == s.ensemble.end()) throw InputError((dir / "ensemble.txt").string() + ": no '" + key + "' line");
    const double v = number_or_nan(it->second);
    if (!std::isfinite(v)) throw InputError((dir / "ensemble.txt").string() + ": '" + key + "' is not a number");
    return v;
  };
  s.planned = get("realizations");
  s.particles = get("count");
  const double rho_max = get("rho_max");

  std::vector<fs::path> run_dirs;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    if (n.rfind("run-", 0) == 0 && fs::exists(e.path() / "stages.csv")) run_dirs.push_back(e.path());
  }
  std::sort(run_dirs.begin(), run_dirs.end());
  for (const auto& rd : run_dirs) {
    Realization r;
    r.name = rd.filename().string();
    r.stages = Table(io::read_csv_table(rd / "stages.csv"));
    for (const char* c : {"stage", "target_rho", "rho", "Z", "contacts", "wall_contacts"})
      if (!r.stages.has(c)) throw InputError((rd / "stages.csv").string() + ": no column '" + c + "'");
    const std::size_t n = r.stages.rows();
    r.complete = n > 0 && r.stages.at(n - 1, "target_rho") >= rho_max - 1e-9;
    if (r.complete) {
      try {
        r.rho_j = topology::steepest_rise(r.stages.col("rho"), r.stages.col("Z"));
      } catch (const InputError& e) {
        throw InputError((rd / "stages.csv").string() + ": no rho_J from its Z(rho): " + e.what());
      }
    }
    if (!r.complete) {
      const auto progress = read_key_values(rd / "progress.txt");
      const auto state = progress.find("state");
      if (state != progress.end() && state->second.rfind("failed", 0) == 0) r.failed = state->second;
    }
    s.stopped += r.failed.empty() ? 0 : 1;
    s.stages += n;
    if (r.stages.has("relaxed"))
      for (std::size_t row = 0; row < n; ++row)
        if (r.stages.at(row, "relaxed") == 0) {
          ++s.unrelaxed;
          const double x = r.stages.at(row, "target_rho");
          s.unrelaxed_lo = std::isfinite(s.unrelaxed_lo) ? std::min(s.unrelaxed_lo, x) : x;
          s.unrelaxed_hi = std::isfinite(s.unrelaxed_hi) ? std::max(s.unrelaxed_hi, x) : x;
        }
    if (r.complete && fs::exists(rd / "refine.csv")) {
      s.refinements.push_back(ensemble::read_realization_refinement(rd / "refine.csv", realization_of(rd)));
    }
    merge_builds(s.builds, run_builds(rd / "run.txt", s.builds_missing));
    s.runs.push_back(std::move(r));
  }

  s.refined = ensemble::summarize_refinement(s.refinements);
  std::vector<double> rj;
  for (const auto& r : s.runs)
    if (r.complete) rj.push_back(r.rho_j);
  s.complete = rj.size();
  if (!rj.empty()) {
    double sum = 0;
    for (double x : rj) sum += x;
    s.rho_j = sum / static_cast<double>(rj.size());
    if (rj.size() > 1) {
      double ss = 0;
      for (double x : rj) ss += (x - s.rho_j) * (x - s.rho_j);
      s.rho_j_se = std::sqrt(ss / static_cast<double>(rj.size() - 1) / static_cast<double>(rj.size()));
    }
    // Contacts at each complete realization's first stage at or past the setting's rho_J.
    double zpp = 0, zw = 0, wn = 0;
    int k = 0;
    for (const auto& r : s.runs) {
      if (!r.complete) continue;
      for (std::size_t row = 0; row < r.stages.rows(); ++row) {
        if (r.stages.at(row, "rho") < s.rho_j) continue;
        const double c = r.stages.at(row, "contacts"), w = r.stages.at(row, "wall_contacts");
        if (std::isfinite(c) && std::isfinite(w)) {
          zpp += 2 * c / s.particles;
          zw += (2 * c + w) / s.particles;
          wn += w / s.particles;
          ++k;
        }
        break;
      }
    }
    if (k > 0) {
      s.z_pp = zpp / k;
      s.z_walls = zw / k;
      s.w_share = wn / k;
    }
  }

  const fs::path transitions = dir / "tables" / "transitions.csv";
  if (fs::exists(transitions)) {
    Table t(io::read_csv_table(transitions));
    if (t.rows() > 0 && t.has("realizations") && t.at(0, "realizations") == s.planned &&
        s.complete == static_cast<std::size_t>(s.planned)) {
      s.tables = true;
      s.table_rho_j = t.at_or_nan(0, "rho_J");
      s.z_jammed = t.at_or_nan(0, "Z_jammed");
      s.phi_c_jammed = t.at_or_nan(0, "phi_c_jammed");
      // The pooled φ_c at that stage: the stage-mean moments' ratio (report.cpp, "φ_c at each stage").
      const fs::path stages = dir / "tables" / "stages.csv";
      const double rho_jammed = t.at_or_nan(0, "rho_jammed");
      if (fs::exists(stages) && std::isfinite(rho_jammed)) {
        Table st(io::read_csv_table(stages));
        if (st.has("rho") && st.has("Z") && st.has("k2"))
          for (std::size_t row = 0; row < st.rows(); ++row)
            if (std::abs(st.at(row, "rho") - rho_jammed) <= 1e-9 * std::max(1.0, rho_jammed)) {
              const double z = st.at(row, "Z"), k2 = st.at(row, "k2");
              if (std::isfinite(z) && std::isfinite(k2) && k2 > z) s.phi_c_pooled_jammed = z / (k2 - z);
              break;
            }
      }
    }
  }
  return s;
}

// "+0.0123" / "-0.0123": the sign always shown, for differences.
std::string signed_fixed(double x, int digits) { return (x >= 0 ? std::string("+") : std::string()) + fixed(x, digits); }

// The ensemble.txt lines of s that `base` sets otherwise, as "key = value".
std::string ensemble_differences(const Setting& s, const Setting& base) {
  std::string out;
  for (const auto& [key, value] : s.ensemble) {
    if (key == "realizations" || key == "base_seed") continue;
    const auto it = base.ensemble.find(key);
    if (it != base.ensemble.end() && it->second == value) continue;
    out += (out.empty() ? "" : ", ") + key + " = " + shown_value(value);
  }
  return out.empty() ? "—" : out;
}

// The "differs from" cell: against the preset, or against the main ensemble
// for a setting at its size.
std::string differences(const Setting& s, const Setting* base) {
  if (!base || &s == base) return "(the preset)";
  const std::string d = ensemble_differences(s, *base);
  if (base->name == kMainName) return d + " (at " + integer(s.particles) + " particles, against the main ensemble)";
  return d;
}

// What the setting's ensemble.txt sets otherwise than the main 2d-hertz
// ensemble's (the size preset's count, box and relaxation window, ...).
std::string main_differences(const Setting& s, const SensitivityInput& in) {
  for (const auto& x : *in.systems) {
    if (x.name != "2d-hertz") continue;
    std::string out;
    for (const auto& [key, value] : s.ensemble) {
      if (key == "realizations" || key == "base_seed" || key == "size") continue;
      const auto it = x.ensemble.find(key);
      if (it == x.ensemble.end() || it->second == value) continue;
      out += (out.empty() ? "" : ", ") + key + " = " + shown_value(value) + " (not " + shown_value(it->second) + ")";
    }
    return out.empty() ? "nothing" : out;
  }
  return "nothing";
}

// The verdicts with this setting's ensemble in place of the main 2d-hertz one.
std::vector<Finding> verdicts_with(const Setting& s, const SensitivityInput& in) {
  System alt = load_system({"2d-hertz", s.dir});
  show_paper_range(alt);
  return evaluate_findings_with(*in.systems, std::move(alt), in.criteria);
}

std::string verdict_changes(const std::vector<Finding>& from, const std::vector<Finding>& to, const char* same) {
  std::string out;
  for (std::size_t k = 0; k < to.size() && k < from.size(); ++k) {
    if (to[k].verdict == from[k].verdict) continue;
    out += (out.empty() ? "" : "; ") + to[k].id + ": " + verdict_text(from[k].verdict) + " → **" +
           verdict_text(to[k].verdict) + "**";
  }
  return out.empty() ? same : out;
}

// The realizations the DEM stopped, per setting: where (the stage's target
// rho, from the message) and the first message in full, from progress.txt.
std::string stopped_runs(const std::vector<Setting>& settings) {
  std::ostringstream md;
  for (const auto& s : settings) {
    std::vector<std::string> where;
    std::string first;
    for (const auto& r : s.runs) {
      if (r.failed.empty()) continue;
      if (first.empty()) first = r.name + ": " + r.failed;
      const auto at = r.failed.find("rho -> ");
      const double target =
          at == std::string::npos ? nan : number_or_nan(r.failed.substr(at + 7, r.failed.find(')', at) - at - 7));
      where.push_back(std::isfinite(target) ? r.name + " at ρ → " + fixed(target, 3) : r.name);
    }
    if (where.empty()) continue;
    md << "**" << s.name << "**: " << where.size() << " of " << integer(s.planned)
       << " realizations stopped by the DEM (their progress.txt `state`): " << join(where) << ". The first says: \""
       << first << "\"\n\n";
  }
  return md.str();
}

}  // namespace

// The settings whose stages ended at the relaxation cap (40 windows,
// ProtocolOptions::max_relax_windows) without meeting the kinetic-energy
// criterion: their packings there are not at rest. Empty when every stage relaxed.
std::string unrelaxed_stages(const std::vector<Setting>& settings) {
  std::vector<std::string> parts;
  for (const auto& s : settings)
    if (s.unrelaxed > 0)
      parts.push_back(s.name + " " + std::to_string(s.unrelaxed) + " of its " + std::to_string(s.stages) +
                      " stages (target ρ " +
                      (s.unrelaxed_lo == s.unrelaxed_hi ? fixed(s.unrelaxed_lo, 3)
                                                         : fixed(s.unrelaxed_lo, 3) + "–" + fixed(s.unrelaxed_hi, 3)) +
                      ")");
  if (parts.empty()) return "";
  return "**Stages that did not relax.** These stages ended at the cap of 40 relaxation windows without meeting the "
         "kinetic-energy criterion (stages.csv `relaxed` = 0), so their packings were still moving when measured: " +
         join(parts, "; ") + ". Every other stage of the study relaxed.\n\n";
}

// The settings' rho_J at the sub-stage resolution, where their realizations
// refined it (compress-demo refines by default): the stage estimator above
// cannot resolve differences under about 0.005, this one resolves the step.
// Empty when no setting has a refinement (the older data).
template <class BaseOf>
std::string refined_table(const std::vector<Setting>& settings, const BaseOf& base_of) {
  const auto resolved = [](const Setting& s) { return s.refined.refined - s.refined.unresolved; };
  bool any = false;
  for (const auto& s : settings) any = any || resolved(s) > 0;
  if (!any) return "";
  std::ostringstream md;
  md << "ρ_J at the sub-stage resolution (run-rr/refine.csv: from the state at the lower end of each realization's "
        "stage bracket, probes compressed straight into the bracket and a bisection to the sub-stage step, as in "
        "\"ρ_J at the sub-stage resolution\" above for the main ensembles): the mean ± standard error of the "
        "resolved realizations' refined ρ_J, and Δ against the same for the setting's base (the preset, or the main "
        "2d-hertz ensemble for a setting at its size; standard errors added in quadrature).\n\n";
  md << "| setting | realizations resolved | stage bracket (widest) | step | refined ρ_J ± se | sd | Δ vs base |\n"
        "|---|---|---|---|---|---|---|\n";
  const auto mean_of = [](const ensemble::MeanSe& m) { return m.mean ? *m.mean : nan; };
  const auto se_of = [](const ensemble::MeanSe& m) { return m.se ? *m.se : nan; };
  for (const auto& s : settings) {
    const auto& r = s.refined;
    if (r.refined == 0) continue;
    std::string delta = "—";
    const Setting* base = base_of(s);
    if (base && &s != base && resolved(*base) > 0 && resolved(s) > 0) {
      const double d = mean_of(r.rho_j) - mean_of(base->refined.rho_j);
      const double a = se_of(r.rho_j), b = se_of(base->refined.rho_j);
      const double se = std::hypot(std::isfinite(a) ? a : 0.0, std::isfinite(b) ? b : 0.0);
      delta = se > 0 ? signed_fixed(d, 4) + " ± " + fixed(se, 4) : signed_fixed(d, 4);
      if (base->name == kMainName) delta += " (vs main: " + fixed(mean_of(base->refined.rho_j), 4) + ")";
    }
    md << "| " << s.name << " | " << resolved(s) << " of " << s.complete << " | "
       << (r.bracket_lo && r.bracket_hi ? "[" + fixed(*r.bracket_lo, 3) + ", " + fixed(*r.bracket_hi, 3) + "]"
                                        : std::string("—"))
       << " | " << (r.step ? general(*r.step, 3) : std::string("—")) << " | "
       << pm(mean_of(r.rho_j), se_of(r.rho_j), 4) << " | " << (r.rho_j_sd ? fixed(*r.rho_j_sd, 4) : std::string("—"))
       << " | " << delta << " |\n";
  }
  md << "\n";
  return md.str();
}

SensitivityResult sensitivity_section(const SensitivityInput& in) {
  SensitivityResult result;
  std::vector<Setting> settings;
  std::vector<fs::path> dirs;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(in.dir, ec))
    if (fs::exists(e.path() / "ensemble.txt")) dirs.push_back(e.path());
  if (ec) throw InputError(in.dir.string() + ": cannot read the sensitivity directory: " + ec.message());
  std::sort(dirs.begin(), dirs.end());
  // The preset first, the others by name.
  std::stable_partition(dirs.begin(), dirs.end(), [](const fs::path& p) { return p.filename() == "preset"; });
  for (const auto& d : dirs) settings.push_back(load_setting(d));
  const Setting* preset = nullptr;
  for (const auto& s : settings)
    if (s.name == "preset") preset = &s;
  // The settings at the main ensemble's size, where it has another one than the
  // preset's (NAME-paper), are compared with the main ensemble itself.
  std::optional<Setting> main_ref;
  bool other_sizes = false;
  for (const auto& s : settings) other_sizes = other_sizes || (preset && s.particles != preset->particles);
  for (const auto& x : *in.systems)
    if (other_sizes && x.name == "2d-hertz" && x.particles != preset->particles && fs::exists(x.dir / "ensemble.txt")) {
      main_ref = load_setting(x.dir);
      main_ref->name = kMainName;
    }
  auto base_of = [&](const Setting& s) -> const Setting* {
    if (main_ref && s.particles == main_ref->particles) return &*main_ref;
    return preset;
  };

  std::ostringstream md;
  md << "## What moves ρ_J: the sensitivity study\n\n";
  md << "One 2d-hertz ensemble per setting, each changing one option of `compress-demo` from the preset "
        "([sensitivity.md](sensitivity.md) has the commands and the options). ρ_J of a realization is the steepest "
        "rise of its own Z(ρ) between stages (stages.csv `Z` = 2C/N), refined as the ensembles' estimator is; the "
        "table gives the mean ± standard error over the realizations that reached ρ_max, Δ against the preset's "
        "mean (standard errors added in quadrature), and at each realization's first stage at or past that mean "
        "Z_pp = 2C/N and Z_walls = (2C + W)/N (W: wall contacts). A setting at the main ensemble's size (its name "
        "ends in -paper) is compared with the main ensemble instead of the preset. The last columns come from the ensemble's tables, "
        "once every realization is in: ρ_J of the stage means, and Z (rattlers removed) and φ_c at its first "
        "jammed stage. The paper's ρ_J is "
     << fixed(in.paper_rho_j, 3)
     << " (*paper*). A realization's ρ_J is resolved by the stages (Δρ = 0.02, refined by the parabola): where every "
        "realization jumps between the same two stages the standard error is far below that resolution, so read "
        "differences under about 0.005 as none.\n\n";
  if (settings.empty()) {
    md << "No setting has been run yet (`" << in.dir.generic_string() << "` holds none).\n\n";
    result.markdown = md.str();
    return result;
  }

  md << "| setting | differs from the preset (ensemble.txt) | realizations at ρ_max | ρ_J ± se | Δρ_J vs preset "
        "| ρ_J − paper | Z_pp there | Z_walls there | ρ_J (stage means) | Z, φ_c pooled (per-realization mean) at the first "
        "jammed stage |\n"
        "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& s : settings) {
    std::string delta = "—";
    const Setting* base = base_of(s);
    if (base && &s != base && s.complete > 0 && base->complete > 0) {
      const double d = s.rho_j - base->rho_j;
      const double se = std::hypot(std::isfinite(s.rho_j_se) ? s.rho_j_se : 0.0,
                                   std::isfinite(base->rho_j_se) ? base->rho_j_se : 0.0);
      delta = se > 0 ? signed_fixed(d, 4) + " ± " + fixed(se, 4) : signed_fixed(d, 4);
    }
    const std::string to_paper =
        s.complete > 0 ? signed_fixed(s.rho_j - in.paper_rho_j, 4) : std::string("—");
    const std::size_t under_way = s.runs.size() - s.complete - s.stopped;
    md << "| " << s.name << " | " << differences(s, base) << " | " << s.complete << " of " << integer(s.planned)
       << (under_way > 0 ? " (" + std::to_string(under_way) + " under way)" : "")
       << (s.stopped > 0 ? " (" + std::to_string(s.stopped) + " stopped by the DEM)" : "")
       << " | " << pm(s.rho_j, s.rho_j_se, 4) << " | " << delta << " | " << to_paper << " | " << fixed(s.z_pp, 2)
       << " | " << fixed(s.z_walls, 2) << " | " << (s.tables ? fixed(s.table_rho_j, 4) : "—") << " | "
       << (s.tables && (std::isfinite(s.z_jammed) || std::isfinite(s.phi_c_jammed))
               ? fixed(s.z_jammed, 2) + ", " + fixed(s.phi_c_pooled_jammed, 3) + " (" + fixed(s.phi_c_jammed, 3) + ")"
               : std::string("—"))
       << " |\n";
  }
  md << "\n";
  md << refined_table(settings, base_of);
  md << unrelaxed_stages(settings);
  md << stopped_runs(settings);

  // The findings with each analysed setting in place of the main 2d-hertz
  // ensemble. Where the main one has another size than the settings, the
  // settings are compared with the preset's setting (one change at a time,
  // the size included) and the preset's row carries the change of size.
  bool any_tables = false;
  for (const auto& s : settings) any_tables = any_tables || s.tables;
  if (any_tables && in.findings) {
    double main_particles = nan;
    for (const auto& x : *in.systems)
      if (x.name == "2d-hertz") main_particles = x.particles;
    std::vector<std::pair<const Setting*, std::vector<Finding>>> judged;
    for (const auto& s : settings)
      if (s.tables) judged.emplace_back(&s, verdicts_with(s, in));
    const std::vector<Finding>* baseline = in.findings;
    const bool other_size = preset && preset->tables && preset->particles != main_particles;
    if (other_size)
      for (const auto& [s, v] : judged)
        if (s == preset) baseline = &v;
    md << "The paper's findings (next section) judged again with each complete setting's ensemble in place of the "
          "main 2d-hertz one (the other systems as they are), over the paper's ρ range; only the verdicts that "
          "change are listed";
    if (other_size)
      md << ", against the preset's setting (" << integer(preset->particles)
         << " particles, as every setting). The preset's row gives what changes from the main result ("
         << integer(main_particles) << " particles) to the preset's setting, which differs from it in "
         << main_differences(*preset, in) << " (ensemble.txt): the effect of the size, with what the size preset sets";
    md << ":\n\n| setting | verdicts that change |\n|---|---|\n";
    for (const auto& [s, v] : judged) {
      // The preset's row and the settings at the main size: against the main result.
      const bool base = (other_size && s == preset) || (main_ref && base_of(*s) == &*main_ref);
      md << "| " << s->name << " | "
         << verdict_changes(base ? *in.findings : *baseline, v,
                            base || !other_size ? "none (every verdict as in the main result)"
                                                : "none (every verdict as with the preset)")
         << " |\n";
      result.alternatives.push_back({"sensitivity setting " + s->name + " (" + integer(s->particles) + " particles)",
                                     s->name, v});
    }
    md << "\n";
  }

  // Where the study stands, and what it shows so far, from the numbers above.
  std::size_t done = 0, ended = 0;
  for (const auto& s : settings) {
    done += s.complete == static_cast<std::size_t>(s.planned) ? 1 : 0;
    ended += s.stopped > 0 && s.complete + s.stopped == static_cast<std::size_t>(s.planned) ? 1 : 0;
  }
  md << "**Where it stands.** " << done << " of the " << settings.size()
     << " settings begun have all their realizations";
  if (ended > 0)
    md << "; " << ended << (ended == 1 ? " has" : " have") << " the rest of its realizations stopped by the DEM (above)";
  done += ended;
  if (done < settings.size())
    md << "; the study continues with `apps/compress-demo/sensitivity.sh COMPRESS_DEMO SETTING ...` "
          "(sensitivity.md), which resumes what is under way";
  md << ".";
  std::vector<std::string> reach, moves;
  for (const auto& s : settings) {
    if (s.complete < 2) continue;
    if (std::abs(s.rho_j - in.paper_rho_j) <= 0.015) reach.push_back(s.name);
    const Setting* base = base_of(s);
    if (base && &s != base && base->complete >= 2) {
      // Where both resolved the sub-stage refinement in two or more
      // realizations, its means and their standard errors (the stage
      // estimator cannot read differences under the stage spacing, and its
      // bootstrap error is 0 where every realization jumps in the same stage);
      // else the stage estimator's, and a difference that prints as 0.000 is
      // no move whatever its error.
      const auto resolved = [](const Setting& x) { return x.refined.refined - x.refined.unresolved; };
      const auto& a = s.refined.rho_j;
      const auto& b = base->refined.rho_j;
      if (resolved(s) >= 2 && resolved(*base) >= 2 && a.mean && b.mean && a.se && b.se) {
        const double d = *a.mean - *b.mean, se = std::hypot(*a.se, *b.se);
        if (std::isfinite(se) && std::abs(d) > 2 * se)
          moves.push_back(s.name + " (" + signed_fixed(d, 4) + ", refined)");
      } else {
        const double d = s.rho_j - base->rho_j, se = std::hypot(s.rho_j_se, base->rho_j_se);
        if (std::isfinite(se) && std::abs(d) > 2 * se && std::abs(d) >= 0.0005)
          moves.push_back(s.name + " (" + signed_fixed(d, 3) + ")");
      }
    }
  }
  md << " Of the settings with at least two realizations at ρ_max, ";
  if (reach.empty())
    md << "none comes within ±0.015 of the paper's ρ_J";
  else {
    md << "within ±0.015 of the paper's ρ_J: ";
    md << join(reach);
  }
  md << "; ";
  if (moves.empty())
    md << "none moves ρ_J from the preset's by more than twice the standard error of the difference";
  else {
    md << "moving ρ_J from the preset's by more than twice the standard error of the difference (refined ρ_J where "
          "both have it): ";
    md << join(moves);
  }
  md << ".";
  std::vector<std::string> builds;
  bool missing = false;
  for (const auto& s : settings) {
    missing = missing || s.builds_missing;
    merge_builds(builds, s.builds);
  }
  // The acceptance rule for an explanation of the 2D gap (docs/sensitivity.md,
  // "The readings"): at the main ensemble's size, rho_J near the paper's and
  // Z (rattlers removed) near 3 at the first jammed stage.
  if (main_ref) {
    std::vector<std::string> judged, explain;
    for (const auto& s : settings) {
      if (base_of(s) != &*main_ref || s.complete == 0) continue;
      const auto& r = s.refined;
      const bool refined = r.refined > r.unresolved && r.rho_j.mean;
      const double rj = refined ? *r.rho_j.mean : s.rho_j;
      const bool near = std::abs(rj - in.paper_rho_j) <= 0.015;
      const bool z_known = s.tables && std::isfinite(s.z_jammed);
      const bool z3 = z_known && std::abs(s.z_jammed - 3.0) <= 0.5;
      judged.push_back(s.name + " ρ_J " + fixed(rj, 4) + (refined ? " (refined)" : "") + ", Z " +
                       (z_known ? fixed(s.z_jammed, 2) : std::string("— (tables not yet made)")));
      if (near && z3) explain.push_back(s.name);
    }
    if (!judged.empty()) {
      md << " **Which setting at the main size gives the paper's 2D jamming** (ρ_J within ±0.015 of "
         << fixed(in.paper_rho_j, 3) << " and Z, rattlers removed, within 3 ± 0.5 at the first jammed stage): "
         << join(judged, "; ") << ". ";
      if (explain.empty())
        md << "None does, so none of them explains the gap.";
      else
        md << join(explain) << (explain.size() == 1 ? " does" : " do")
           << "; an explanation must also leave 3D at ≈ 0.57, which only a 3D run of the same setting can show.";
    }
  }
  md << " Builds behind these runs (run.txt `build`, `resumed_build`): ";
  md << join(builds, ", ", "`");
  if (missing) md << (builds.empty() ? "" : "; ") << "not recorded for runs made before run.txt named its build";
  md << ".\n\n";
  result.markdown = md.str();
  return result;
}

}  // namespace forcenet::report
