#include "lammps_protocol.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "format.hpp"
#include "forcenet/error.hpp"
#include "forcenet/topology/network_stats.hpp"

namespace fs = std::filesystem;

namespace forcenet::report {

namespace {

struct Curve {
  std::vector<double> rho, z;
};

Curve rising_curve(const Table& t, const fs::path& file) {
  Curve c;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const double x = t.at(r, "rho"), y = t.at(r, "Z");
    if (!std::isfinite(x) || !std::isfinite(y))
      throw InputError(file.string() + ": row " + std::to_string(r + 2) + ": rho or Z is not a number");
    if (!c.rho.empty() && !(x > c.rho.back()))
      throw InputError(file.string() + ": row " + std::to_string(r + 2) + ": rho does not increase");
    c.rho.push_back(x);
    c.z.push_back(y);
  }
  return c;
}

double rho_j_of(const Curve& c, const fs::path& file) {
  try {
    return topology::steepest_rise(c.rho, c.z);
  } catch (const InputError& e) {
    throw InputError(file.string() + ": no rho_J from its Z(rho): " + e.what());
  }
}

std::size_t first_at_or_above(const std::vector<double>& rho, double x) {
  for (std::size_t k = 0; k < rho.size(); ++k)
    if (rho[k] >= x) return k;
  return rho.size() - 1;
}

double mean_of(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? std::nan("") : s / static_cast<double>(v.size());
}

double se_of(const std::vector<double>& v) {
  if (v.size() < 2) return std::nan("");
  const double m = mean_of(v);
  double q = 0;
  for (double x : v) q += (x - m) * (x - m);
  return std::sqrt(q / static_cast<double>(v.size() - 1) / static_cast<double>(v.size()));
}

std::string get(const std::map<std::string, std::string>& m, const std::string& key) {
  const auto it = m.find(key);
  return it == m.end() ? std::string("—") : it->second;
}

// A number of setup.txt in 3 significant digits (they are written with 17).
std::string get_short(const std::map<std::string, std::string>& m, const std::string& key) {
  const auto it = m.find(key);
  if (it == m.end()) return "—";
  try {
    return general(std::stod(it->second), 3);
  } catch (const std::exception&) {
    return it->second;
  }
}

// The paper's value (its Table / Sec. III), labelled as such on the page.
constexpr double kPaperRhoJ2dHertz = 0.842;

}  // namespace

ProtocolComparison compare_protocol(const fs::path& lammps_dir, const std::string& size,
                                    const fs::path& forcenet_dir) {
  ProtocolComparison out;
  out.size = size;
  out.lammps_dir = lammps_dir / size;
  out.forcenet_dir = forcenet_dir;
  const auto ens = read_key_values(forcenet_dir / "ensemble.txt");
  const int base_seed = ens.count("base_seed") ? std::stoi(ens.at("base_seed")) : 1;
  std::vector<std::pair<int, fs::path>> seeds;
  for (const auto& e : fs::directory_iterator(out.lammps_dir)) {
    const std::string n = e.path().filename().string();
    if (n.rfind("seed-", 0) != 0 || !fs::exists(e.path() / "stages.csv")) continue;
    try {
      seeds.emplace_back(std::stoi(n.substr(5)), e.path());
    } catch (const std::exception&) {
      throw InputError(e.path().string() + ": expected seed-NN");
    }
  }
  std::sort(seeds.begin(), seeds.end());
  for (const auto& [seed, dir] : seeds) {
    ProtocolPair p;
    p.seed = seed;
    const fs::path lfile = dir / "stages.csv";
    char run[32];
    std::snprintf(run, sizeof run, "run-%02d", seed - base_seed + 1);
    const fs::path ffile = forcenet_dir / run / "stages.csv";
    if (!fs::exists(ffile)) throw InputError(lfile.string() + ": seed " + std::to_string(seed) + " has no partner " + ffile.string());
    const Table lt(io::read_csv_table(lfile)), ft(io::read_csv_table(ffile));
    for (const char* c : {"rho", "Z", "Z_nr", "percolating", "compression_steps"})
      if (!lt.has(c)) throw InputError(lfile.string() + ": no column '" + std::string(c) + "'");
    for (const char* c : {"rho", "Z", "compression_steps"})
      if (!ft.has(c)) throw InputError(ffile.string() + ": no column '" + std::string(c) + "'");
    const Curve lc = rising_curve(lt, lfile), fc = rising_curve(ft, ffile);
    p.rho_j_lammps = rho_j_of(lc, lfile);
    p.rho_j_forcenet = rho_j_of(fc, ffile);
    const std::size_t kl = first_at_or_above(lc.rho, p.rho_j_lammps), kf = first_at_or_above(fc.rho, p.rho_j_forcenet);
    p.rho_jammed_lammps = lc.rho[kl];
    p.z_jammed_lammps = lc.z[kl];
    p.z_nr_jammed_lammps = lt.at(kl, "Z_nr");
    p.percolating_jammed_lammps = lt.at(kl, "percolating") > 0.5;
    p.rho_jammed_forcenet = fc.rho[kf];
    p.z_jammed_forcenet = fc.z[kf];
    p.stages = std::min(lt.rows(), ft.rows());
    p.ke_last_lammps = lt.at_or_nan(lt.rows() - 1, "kinetic_energy");
    p.ke_last_forcenet = ft.at_or_nan(ft.rows() - 1, "kinetic_energy");
    {
      const auto setup = read_key_values(dir / "setup.txt");
      const auto t = setup.find("lammps_seconds");
      p.lammps_seconds = t == setup.end() ? std::nan("") : std::stod(t->second);
    }
    for (std::size_t k = 0; k < p.stages; ++k)
      if (lt.at(k, "compression_steps") == ft.at(k, "compression_steps")) ++p.same_compression;
    if (out.pairs.empty()) out.setup = read_key_values(dir / "setup.txt");
    out.pairs.push_back(p);
  }
  if (out.pairs.empty()) throw InputError(out.lammps_dir.string() + ": no seed-NN/stages.csv");
  return out;
}

std::string lammps_protocol_section(const Options& options) {
  // The 2d-hertz ensembles of the page, by size, and the data beside them.
  std::map<std::string, fs::path> ensembles;
  std::optional<fs::path> data;
  auto consider = [&](const SystemInput& in) {
    if (in.name != "2d-hertz") return;
    const auto ens = read_key_values(in.dir / "ensemble.txt");
    const auto size = ens.find("size");
    if (size != ens.end()) ensembles.emplace(size->second, in.dir);
    const fs::path candidate = in.dir.parent_path() / "lammps-protocol";
    if (!data && fs::is_directory(candidate)) data = candidate;
  };
  for (const auto& in : options.systems) consider(in);
  for (const auto& in : options.size_checks) consider(in);
  if (!data) return "";
  // DIR/SIZE holds the main runs, DIR/SIZE-VARIANT runs with one setup
  // option changed (its setup.txt says which), paired with the same ensemble.
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(*data))
    if (e.is_directory()) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  std::vector<ProtocolComparison> comparisons;
  for (const auto& name : names) {
    const auto e = ensembles.find(name.substr(0, name.find('-')));
    if (e == ensembles.end()) continue;
    comparisons.push_back(compare_protocol(*data, name, e->second));
  }
  if (comparisons.empty()) return "";

  std::ostringstream md;
  md << "## A second DEM on the same protocol (LAMMPS)\n\n";
  md << "LAMMPS (Debian's `lmp`, version " << get(comparisons.front().setup, "lammps_version")
     << ") ran the paper's protocol from forcenet's own start: `apps/report/lammps-protocol/` writes the start of a "
        "compress-demo seed (the same disks, radii, masses, grid positions and velocities) as a LAMMPS data file, "
        "moves four frictional Hertz walls in at v0 (plane regions of `fix wall/gran/region`, moving by a variable), "
        "compresses by the same number of steps per stage as compress-demo, relaxes in windows of the same length "
        "until the kinetic energy (translational + rotational) fluctuates by at most 10 % of its mean over a window, "
        "and dumps each relaxed stage's contact network, which forcenet's LAMMPS reader reads and "
        "`ensemble::measure_snapshot` measures as it measures compress-demo's stages. ρ_J is the same estimator for "
        "both codes, per realization: the steepest rise of Z(ρ) (every particle counted, as the ensembles fit it). "
        "The data and the command that remakes them: docs/data/lammps-protocol/README.md.\n\n";
  md << "**The law in LAMMPS** (`pair_style gran/hertz/history`, μ = " << get(comparisons.front().setup, "mu")
     << ", `limit_damping`; the same law on the walls): `" << get(comparisons.front().setup, "lammps_pair")
     << "`; walls `" << get(comparisons.front().setup, "lammps_wall")
     << "`. LAMMPS scales stiffness and damping by √(R_eff x) and the damping by m_eff; one set serves every pair, "
        "so the stiffness is forcenet's exactly for two mean disks and within √(R/R_ref) (0.94–1.11) for the others. "
        "LAMMPS has no damping cap, and forcenet's uncapped γ_n makes its velocity Verlet lose atoms at dt = 0.02 τ_c, "
        "so the damping rate of the mean pair is matched to forcenet's at the overlap "
        << get_short(comparisons.front().setup, "reference_overlap")
     << " d_ave (there forcenet's rate is its cap, damping_limit/dt) and grows as √x beyond it, where forcenet's "
        "stays at the cap; in the dilute stages LAMMPS damps collisions less than forcenet. The Coulomb cap rescales "
        "the spring LAMMPS' way (the spring carries the capped force minus the damping).\n\n";

  for (const auto& c : comparisons) {
    const std::size_t particles = c.setup.count("count") ? std::stoul(c.setup.at("count")) : 0;
    md << "**" << particles << " disks (" << c.size << "), " << c.pairs.size() << (c.pairs.size() == 1 ? " seed" : " seeds") << ", paired with "
       << c.forcenet_dir.generic_string() << "; damping matched at the overlap " << get_short(c.setup, "reference_overlap")
       << " d_ave.**\n\n";
    md << "| seed | forcenet ρ_J | LAMMPS ρ_J | LAMMPS − forcenet | first jammed stage ρ (forcenet / LAMMPS) | Z there "
          "(forcenet / LAMMPS, every particle) | LAMMPS Z without rattlers there | LAMMPS network percolates there | "
          "stages with equal compression steps | kinetic energy at the last stage (forcenet / LAMMPS) |\n"
          "|---|---|---|---|---|---|---|---|---|---|\n";
    std::vector<double> f, l, d, zf, zl;
    std::vector<double> seconds;
    std::size_t same_stage = 0, percolating = 0;
    for (const auto& p : c.pairs) {
      md << "| " << p.seed << " | " << fixed(p.rho_j_forcenet, 4) << " | " << fixed(p.rho_j_lammps, 4) << " | "
         << fixed(p.rho_j_lammps - p.rho_j_forcenet, 4) << " | " << fixed(p.rho_jammed_forcenet, 2) << " / "
         << fixed(p.rho_jammed_lammps, 2) << " | " << fixed(p.z_jammed_forcenet, 2) << " / "
         << fixed(p.z_jammed_lammps, 2) << " | " << fixed(p.z_nr_jammed_lammps, 2) << " | "
         << (p.percolating_jammed_lammps ? "yes" : "no") << " | " << p.same_compression << " of " << p.stages << " | "
         << general(p.ke_last_forcenet, 2) << " / " << general(p.ke_last_lammps, 2) << " |\n";
      if (std::isfinite(p.lammps_seconds)) seconds.push_back(p.lammps_seconds);
      f.push_back(p.rho_j_forcenet);
      l.push_back(p.rho_j_lammps);
      d.push_back(p.rho_j_lammps - p.rho_j_forcenet);
      zf.push_back(p.z_jammed_forcenet);
      zl.push_back(p.z_jammed_lammps);
      if (std::abs(p.rho_jammed_lammps - p.rho_jammed_forcenet) < 1e-3) ++same_stage;
      if (p.percolating_jammed_lammps) ++percolating;
    }
    const double md_ = mean_of(d), se = se_of(d);
    md << "| mean ± se | " << pm(mean_of(f), se_of(f), 4) << " | " << pm(mean_of(l), se_of(l), 4) << " | "
       << pm(md_, se, 4) << " | | " << pm(mean_of(zf), se_of(zf), 2) << " / " << pm(mean_of(zl), se_of(zl), 2)
       << " | | | | |\n\n";
    // Agreement at the protocol's resolution: the stage spacing is 0.02, so
    // two codes whose jumps fall in the same stage interval agree by any
    // estimator; half a stage is the tolerance of the mean difference.
    const bool agree = std::abs(md_) <= 0.01;
    const double gap_f = kPaperRhoJ2dHertz - mean_of(f), gap_l = kPaperRhoJ2dHertz - mean_of(l);
    md << "The first jammed stage is the same stage in both codes for " << same_stage << " of " << c.pairs.size()
       << " seeds; the LAMMPS network percolates there in " << percolating << " of " << c.pairs.size()
       << ". The mean paired difference of ρ_J is " << pm(md_, se, 4)
       << " (the stage spacing Δρ = 0.02 is the resolution of either). ";
    // Percolation and Z without rattlers: compress-demo's runs keep neither
    // per realization, so the ensemble's own (tables/transitions.csv, every
    // realization) stands beside the LAMMPS seeds'.
    {
      std::vector<double> znr;
      for (const auto& p : c.pairs) znr.push_back(p.z_nr_jammed_lammps);
      std::optional<double> rho_p;
      std::vector<Table> lts;
      for (const auto& p : c.pairs) {
        char name[32];
        std::snprintf(name, sizeof name, "seed-%02d", p.seed);
        lts.emplace_back(io::read_csv_table(c.lammps_dir / name / "stages.csv"));
      }
      std::size_t rows = lts.front().rows();
      for (const auto& t : lts) rows = std::min(rows, t.rows());
      for (std::size_t k = 0; k < rows && !rho_p; ++k) {
        std::size_t n = 0;
        for (const auto& t : lts) n += t.at(k, "percolating") > 0.5 ? 1 : 0;
        if (2 * n >= lts.size()) rho_p = mean_of([&] {
            std::vector<double> r;
            for (const auto& t : lts) r.push_back(t.at(k, "rho"));
            return r;
          }());
      }
      const fs::path tr = c.forcenet_dir / "tables" / "transitions.csv";
      if (fs::exists(tr)) {
        const Table t(io::read_csv_table(tr));
        md << "Without rattlers, Z at the first jammed stage is " << pm(mean_of(znr), se_of(znr), 2)
           << " in LAMMPS (these seeds) and " << fixed(t.at_or_nan(0, "Z_jammed"), 2) << " in forcenet's ensemble ("
           << integer(t.at_or_nan(0, "realizations")) << " realizations, its stage mean at ρ "
           << fixed(t.at_or_nan(0, "rho_jammed"), 2) << ", where some realizations may not have jammed yet); the network at F_th = 0 first percolates in at least half "
           << "of the realizations at ρ " << (rho_p ? fixed(*rho_p, 2) : std::string("—")) << " (LAMMPS) and "
           << fixed(t.at_or_nan(0, "rho_p_first"), 2) << " (forcenet). ";
      }
    }
    const bool variant = c.size.find('-') != std::string::npos;
    if (!seconds.empty())
      md << "LAMMPS took " << integer(mean_of(seconds)) << " s per seed on one core (mean). ";
    if (variant) {
      md << "With this variant's setting LAMMPS' ρ_J is "
         << (agree ? "still within half a stage of forcenet's." : "more than half a stage from forcenet's.") << "\n\n";
    } else if (agree) {
      md << "**They agree**: within half a stage; both stay below the paper's 0.842 (*paper*) by " << fixed(gap_f, 3)
         << " (forcenet) and " << fixed(gap_l, 3)
         << " (LAMMPS) at this size. A second, independent integrator, contact code and wall implementation on the "
            "same start and protocol puts the jump where forcenet does, with a different damping form and stiffness "
            "per pair and LAMMPS' Coulomb rescale. So the 2D gap to the paper is not a defect of forcenet's DEM: it "
            "is a property of the paper's code or of a choice the paper does not state (what else was tried: the "
            "section above and docs/sensitivity.md).\n\n";
    } else {
      md << "**They differ** by more than half a stage: LAMMPS " << (md_ > 0 ? "jams later" : "jams earlier")
         << ". The differences between the two DEMs as run here are the damping form (LAMMPS' grows as √x, "
            "forcenet's is capped; in the dilute stages LAMMPS damps collisions less), the stiffness per pair "
            "(one set in LAMMPS, √(R/R_ref) off for unequal disks), the Coulomb rescale of the spring and the "
            "integrator details; the start, the wall travel per stage (the column above) and the relaxation rule "
            "are the same.\n\n";
    }
  }
  return md.str();
}

}  // namespace forcenet::report
