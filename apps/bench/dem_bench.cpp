// DEM benchmarks (not tests): "accuracy" prints the error of binary
// collisions against the fine-step solution and the closed form next to the
// run time each dt costs on a dense packing; "throughput" prepares a dense
// packing of a paper system, measures particle-steps per second, and can
// write it as a LAMMPS data file and inputs in LAMMPS's two Hertz styles, so
// that apps/bench/dem_vs_lammps.sh runs the same state and law in LAMMPS.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <cstdio>
#include <fstream>
#include <string>

#include "forcenet/dem/protocol.hpp"
#include "forcenet/error.hpp"

namespace dem = forcenet::dem;
using dem::Real;

namespace {

// A head-on collision of two unit-mass disks of diameter 1 at relative speed v.
struct Collision {
  Real e = 0, duration = 0, energy = 0;
};
Collision collide(const dem::ContactModel& m, Real v, Real dt, dem::IntegratorKind kind) {
  dem::SimulationOptions o;
  o.model = m;
  o.dt = dt;
  o.integrator = kind;
  o.walls = 0;
  o.skin = 0.1;
  o.max_overlap_fraction = 0.01;  // collisions at v0 overlap by ~1e-4; lets the start check pass large dt
  dem::Simulation<2> sim(o, {-10, -10, 0}, {10, 10, 0});
  sim.add_particle(dem::Vec<2>(-0.5, 0), dem::Vec<2>(0.5 * v, 0), 0.5, 1.0, 0.125);
  sim.add_particle(dem::Vec<2>(0.5, 0), dem::Vec<2>(-0.5 * v, 0), 0.5, 1.0, 0.125);
  const Real e0 = sim.kinetic_energy();
  std::uint64_t steps = 0;
  do {
    sim.run(1);
    ++steps;
  } while ((sim.position(0) - sim.position(1)).norm() < 1.0);
  const Real gap = (sim.position(0) - sim.position(1)).norm() - 1.0;
  const Real rel = (sim.velocity(1) - sim.velocity(0))[0];
  return {rel / v, static_cast<Real>(steps) * dt - gap / rel, sim.kinetic_energy() / e0 - 1.0};
}

struct Dense {
  int dim = 2;
  std::unique_ptr<dem::CompressionProtocol<2>> p2;
  std::unique_ptr<dem::CompressionProtocol<3>> p3;
};

// The paper system compressed quickly (10 v0) to rho and relaxed briefly.
template <int D>
std::unique_ptr<dem::CompressionProtocol<D>> make_dense(const std::string& preset, Real rho, dem::IntegratorKind kind,
                                                        Real dt, Real skin, unsigned threads = 1,
                                                        const std::string& state = "") {
  dem::Preset p = dem::make_preset(preset, "paper", 1);
  dem::SimulationOptions so;
  so.model = dem::make_contact_model(p.model, dem::make_units(dem::MaterialParameters{}, p.law));
  so.integrator = kind;
  so.dt = dt > 0 ? dt : p.dt;
  if (skin > 0) so.skin = skin;
  so.threads = threads;
  p.protocol.wall_speed *= 10;  // faster than the paper (a benchmark set-up), slow enough to stay gentle
  p.protocol.delta_rho = rho;  // one stage: the first target is rho itself
  p.protocol.rho_max = rho;
  p.protocol.relax_window = 5000;
  p.protocol.max_relax_windows = 1;
  auto proto = std::make_unique<dem::CompressionProtocol<D>>(so, dem::make_grid_packing(p.packing), p.protocol);
  // --state FILE: the dense state from FILE when it exists (a checkpoint of
  // an earlier preparation with the same options), else prepared and saved
  // there; so that a profiler (callgrind) can skip the preparation.
  if (!state.empty()) {
    std::ifstream in(state, std::ios::binary);
    if (in) {
      proto->simulation().load_state(in);
      return proto;
    }
  }
  proto->run_stage();
  if (!state.empty()) {
    std::ofstream out(state, std::ios::binary);
    proto->simulation().save_state(out);
    if (!out) throw forcenet::Error("dem_bench: cannot write " + state);
  }
  return proto;
}

// Process CPU time, not wall time: the benchmark machines are shared, and a
// single-threaded run's CPU time is what the core actually spent on it.
double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }
double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// The rates of one timed run: per CPU second (all threads' CPU time; on one
// thread the figure a shared machine still measures fairly) and per second
// of wall time (what a user of several threads sees).
struct Rates {
  double cpu = 0, wall = 0;
};

template <int D>
double steps_per_second(dem::Simulation<D>& sim, std::uint64_t steps) {
  const double t0 = cpu_seconds();
  sim.run(steps);
  return static_cast<double>(steps) / (cpu_seconds() - t0);
}

template <int D>
Rates timed_rates(dem::Simulation<D>& sim, std::uint64_t steps) {
  const double c0 = cpu_seconds(), w0 = wall_seconds();
  sim.run(steps);
  const double c = cpu_seconds() - c0, w = wall_seconds() - w0;
  return {static_cast<double>(steps) / c, static_cast<double>(steps) / w};
}

// Two atom types (1 small, 2 large) so that LAMMPS's per-type-pair
// coefficients can carry the per-pair conversion below.
template <int D>
int type_of(const dem::Simulation<D>& sim, std::size_t p, Real split) {
  return sim.radius(p) < split ? 1 : 2;
}

template <int D>
Real radius_split(const dem::Simulation<D>& sim) {
  Real lo = sim.radius(0), hi = lo;
  for (std::size_t p = 0; p < sim.size(); ++p) lo = std::min(lo, sim.radius(p)), hi = std::max(hi, sim.radius(p));
  return 0.5 * (lo + hi);
}

template <int D>
void write_lammps_data(const dem::Simulation<D>& sim, const std::string& path) {
  std::ofstream out(path);
  out.precision(17);
  const Real split = radius_split(sim);
  out << "forcenet dem_bench dense packing (units: d_ave, m_bar, tau_c)\n\n" << sim.size() << " atoms\n2 atom types\n\n";
  const char* axis[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    const Real lo = a < D ? sim.box_lo()[a] : -0.5, hi = a < D ? sim.box_hi()[a] : 0.5;
    // LAMMPS walls (fix wall/gran) at the box faces; the box itself a bit larger.
    out << (a < D ? lo - 1 : lo) << ' ' << (a < D ? hi + 1 : hi) << ' ' << axis[a] << "lo " << axis[a] << "hi\n";
  }
  out << "\nAtoms # sphere\n\n";
  for (std::size_t p = 0; p < sim.size(); ++p) {
    const Real d = 2 * sim.radius(p);
    const Real volume = M_PI * d * d * d / 6.0;  // read_data takes mass / (4/3 pi r^3), in 2D too
    out << p + 1 << ' ' << type_of(sim, p, split) << ' ' << d << ' ' << sim.mass(p) / volume;
    for (int a = 0; a < 3; ++a) out << ' ' << (a < D ? sim.position(p)[a] : 0.0);
    out << '\n';
  }
  // The velocities too, so that LAMMPS starts from the same state, not from rest.
  out << "\nVelocities\n\n";
  for (std::size_t p = 0; p < sim.size(); ++p) {
    const auto v = sim.velocity(p);
    const auto w = sim.spin(p);
    out << p + 1;
    for (int a = 0; a < 3; ++a) out << ' ' << (a < D ? v[a] : 0.0);
    if constexpr (D == 2) out << " 0 0 " << w[0] << '\n';
    else out << ' ' << w[0] << ' ' << w[1] << ' ' << w[2] << '\n';
  }
}

// One contact class (a type pair, or a type on a wall): forcenet's law
// expressed in LAMMPS's terms. Both LAMMPS styles write the Hertz force as
//   sqrt(R x) [K_n x - m_eff g_n v_n] - sqrt(R x) [K_t xi + m_eff g_t v_t]
// (gran/hertz/history; granular hertz + mindlin + viscoelastic is the same
// with eta_n0 = g_n and the tangential damping x_gamma_t * the normal one),
// forcenet's as  k_n x^1.5 - c_n(x) v_n - k_t x^0.5 xi - c_t(x) v_t  with
// c(x) = min(gamma x^0.5, kappa / (dt inv_mass)) (the damping limit; inv_mass
// includes the rotation for c_t). So K_n = k_n / sqrt(R), K_t = k_t / sqrt(R)
// exactly, per class; LAMMPS has no damping cap, so g_n and g_t are set to
// give forcenet's capped coefficient at the class's mean overlap in this
// state (the nearest match: the same where the overlap is the mean one, in
// proportion to sqrt(x) elsewhere). limit_damping is forcenet's zero-force
// rule (the normal force clipped at 0).
struct PairClass {
  Real r_eff = 0, m_eff = 0, inv_t = 0;  // reduced radius, reduced mass, tangential inverse mass
  Real overlap_sum = 0;
  std::size_t contacts = 0;
  Real kn = 0, kt = 0, gn = 0, gt = 0;  // LAMMPS K_n, K_t, g_n (= eta_n0), g_t
  bool capped_n = false, capped_t = false;
};

template <int D>
struct LammpsModel {
  Real split = 0;
  PairClass pair[3];  // 1-1, 1-2, 2-2
  PairClass wall[2];  // type 1, type 2 on a wall
  PairClass mean_pair, mean_wall;  // contact-weighted means (gran/hertz/history has one set of each)
};

template <int D>
LammpsModel<D> convert_model(const dem::Simulation<D>& sim) {
  const auto& m = sim.options().model;
  const Real kappa = sim.options().damping_limit, dt = sim.options().dt;
  const Real lever = D == 2 ? 2.0 : 2.5;  // r^2 / I times m: disks m r^2 / 2, spheres 2 m r^2 / 5
  LammpsModel<D> lm;
  lm.split = radius_split(sim);
  Real rad[2] = {0, 0}, mass[2] = {0, 0};
  for (std::size_t p = 0; p < sim.size(); ++p) {
    const int t = type_of(sim, p, lm.split) - 1;
    rad[t] = sim.radius(p), mass[t] = sim.mass(p);
  }
  for (int a = 0; a < 2; ++a)
    for (int b = a; b < 2; ++b) {
      auto& c = lm.pair[a + b];
      c.r_eff = rad[a] * rad[b] / (rad[a] + rad[b]);
      c.m_eff = mass[a] * mass[b] / (mass[a] + mass[b]);
      c.inv_t = (1 + lever) * (1 / mass[a] + 1 / mass[b]);
    }
  for (int a = 0; a < 2; ++a) lm.wall[a] = {rad[a], mass[a], (1 + lever) / mass[a]};
  const auto net = sim.snapshot();
  for (std::size_t k = 0; k < net.contact_count(); ++k) {
    const auto i = net.contact_i(k), j = net.contact_j(k);
    auto& c = lm.pair[type_of(sim, i, lm.split) - 1 + type_of(sim, j, lm.split) - 1];
    c.overlap_sum += sim.radius(i) + sim.radius(j) - (sim.position(i) - sim.position(j)).norm();
    ++c.contacts;
  }
  for (std::size_t k = 0; k < net.wall_contact_count(); ++k) {
    const auto i = net.wall_contact_particle(k);
    const int w = static_cast<int>(net.wall_contact_wall(k)), a = w / 2;
    const Real dist = (w & 1) ? sim.box_hi()[a] - sim.position(i)[a] : sim.position(i)[a] - sim.box_lo()[a];
    auto& c = lm.wall[type_of(sim, i, lm.split) - 1];
    c.overlap_sum += sim.radius(i) - dist;
    ++c.contacts;
  }
  auto fill = [&](PairClass& c, Real fallback_overlap) {
    const Real x = c.contacts ? c.overlap_sum / static_cast<Real>(c.contacts) : fallback_overlap;
    const Real a = std::sqrt(c.r_eff * x);
    Real cn = m.gamma_n * std::sqrt(x), ct = m.gamma_t * std::sqrt(x);
    if (kappa > 0 && cn / c.m_eff > kappa / dt) cn = kappa / dt * c.m_eff, c.capped_n = true;
    if (kappa > 0 && ct * c.inv_t > kappa / dt) ct = kappa / dt / c.inv_t, c.capped_t = true;
    c.kn = m.k_n / std::sqrt(c.r_eff);
    c.kt = m.k_t / std::sqrt(c.r_eff);
    c.gn = cn / (c.m_eff * a);
    c.gt = ct / (c.m_eff * a);
  };
  Real all_sum = 0;
  std::size_t all_n = 0;
  for (const auto& c : lm.pair) all_sum += c.overlap_sum, all_n += c.contacts;
  const Real mean_x = all_n ? all_sum / static_cast<Real>(all_n) : 1e-3;
  for (auto& c : lm.pair) fill(c, mean_x);
  for (auto& c : lm.wall) fill(c, mean_x);
  // gran/hertz/history and fix wall/gran hertz/history take one set for every
  // pair: the contact-weighted mean of the per-class values.
  auto average = [](const PairClass* cs, int n, PairClass& out) {
    std::size_t total = 0;
    for (int k = 0; k < n; ++k) total += cs[k].contacts;
    for (int k = 0; k < n; ++k) {
      const Real w = total ? static_cast<Real>(cs[k].contacts) / static_cast<Real>(total) : 1.0 / n;
      out.kn += w * cs[k].kn, out.kt += w * cs[k].kt, out.gn += w * cs[k].gn, out.gt += w * cs[k].gt;
    }
    out.contacts = total;
  };
  average(lm.pair, 3, lm.mean_pair);
  average(lm.wall, 2, lm.mean_wall);
  return lm;
}

std::string num(Real x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", x);
  return buf;
}

// The LAMMPS input for the same state, in one of two styles:
//   "hertz"    pair_style gran/hertz/history (one coefficient set, the mean pair)
//   "granular" pair_style granular hertz + mindlin + viscoelastic, per type pair
// Both print, after the run, the atoms kept, the kinetic energy (translational
// + rotational), the particle-particle contacts, and (in the log) the
// neighbour-list builds, for comparison with forcenet's own counts.
template <int D>
void write_lammps_input(const dem::Simulation<D>& sim, const LammpsModel<D>& lm, const std::string& base,
                        const std::string& style, std::uint64_t steps) {
  const auto& m = sim.options().model;
  std::ofstream in(base + "." + style + ".in");
  in << "# generated by dem_bench throughput: the forcenet dense packing in LAMMPS, " << style << " style\n"
     << "units lj\ndimension " << D << "\natom_style sphere\nboundary f f " << (D == 2 ? "p" : "f") << "\n"
     << "comm_modify vel yes\nread_data " << base << ".data\n";
  const char* plane[3] = {"xplane", "yplane", "zplane"};
  std::string walls;
  if (style == "hertz") {
    const auto& p = lm.mean_pair;
    const auto& w = lm.mean_wall;
    in << "pair_style gran/hertz/history " << num(p.kn) << ' ' << num(p.kt) << ' ' << num(p.gn) << ' ' << num(p.gt)
       << ' ' << num(m.mu) << " 1 limit_damping\npair_coeff * *\n";
    for (int a = 0; a < D; ++a)
      in << "fix wall" << a << " all wall/gran hertz/history " << num(w.kn) << ' ' << num(w.kt) << ' ' << num(w.gn)
         << ' ' << num(w.gt) << ' ' << num(m.mu) << " 1 limit_damping " << plane[a] << ' ' << num(sim.box_lo()[a])
         << ' ' << num(sim.box_hi()[a]) << "\n";
  } else {
    auto model = [&](const PairClass& c) {
      const Real xgt = c.gn > 0 ? c.gt / c.gn : 0;
      return "hertz " + num(c.kn) + " " + num(c.gn) + " tangential mindlin " + num(c.kt) + " " + num(xgt) + " " +
             num(m.mu) + " damping viscoelastic limit_damping";
    };
    in << "pair_style granular\n"
       << "pair_coeff 1 1 " << model(lm.pair[0]) << "\npair_coeff 1 2 " << model(lm.pair[1]) << "\npair_coeff 2 2 "
       << model(lm.pair[2]) << "\ngroup small type 1\ngroup large type 2\n";
    for (int a = 0; a < D; ++a)
      for (int t = 0; t < 2; ++t)
        in << "fix wall" << a << t << ' ' << (t ? "large" : "small") << " wall/gran granular " << model(lm.wall[t])
           << ' ' << plane[a] << ' ' << num(sim.box_lo()[a]) << ' ' << num(sim.box_hi()[a]) << "\n";
  }
  in << "neighbor " << num(sim.options().skin) << " bin\nneigh_modify delay 0 every 1 check yes\n"
     << "fix integrate all nve/sphere" << (D == 2 ? " disc" : "") << "\n"
     << (D == 2 ? "fix flat all enforce2d\n" : "") << "timestep " << num(sim.options().dt) << "\n"
     << "compute ket all ke\ncompute ker all erotate/sphere\ncompute cc all contact/atom\n"
     << "compute ncc all reduce sum c_cc\nvariable contacts equal c_ncc/2\nvariable ke equal c_ket+c_ker\n"
     << "thermo_style custom step atoms v_ke v_contacts\nthermo_modify norm no\nthermo " << steps << "\n"
     // read_data cannot carry the tangential springs, so the packing slips
     // when LAMMPS starts (its kinetic energy jumps by 10^4 within 100 steps
     // and decays): an untimed warm-up of the same length lets that settle.
     << "run " << steps << "\n"
     << "print \"dem_bench after the warm-up: atoms $(atoms) KE $(v_ke:%.6e) contacts $(v_contacts:%.0f)\"\n"
     << "run " << steps << "\n"
     << "print \"dem_bench after the run: atoms $(atoms) KE $(v_ke:%.6e) contacts $(v_contacts:%.0f)\"\n";
}

template <int D>
void print_conversion(const LammpsModel<D>& lm) {
  const char* names[3] = {"small-small", "small-large", "large-large"};
  std::printf("LAMMPS constants per contact class (K_n K_t g_n g_t; mean overlap; forcenet's damping cap acting "
              "at it on normal/tangential):\n");
  auto line = [](const char* name, const PairClass& c) {
    std::printf("  %-12s %7zu contacts  K_n %.6g  K_t %.6g  g_n %.6g  g_t %.6g  mean overlap %.4g  cap %s/%s\n", name,
                c.contacts, c.kn, c.kt, c.gn, c.gt, c.contacts ? c.overlap_sum / static_cast<Real>(c.contacts) : 0.0,
                c.capped_n ? "yes" : "no", c.capped_t ? "yes" : "no");
  };
  for (int k = 0; k < 3; ++k) line(names[k], lm.pair[k]);
  line("small-wall", lm.wall[0]);
  line("large-wall", lm.wall[1]);
  std::printf("  gran/hertz/history (one set, contact-weighted mean): pairs K_n %.6g K_t %.6g g_n %.6g g_t %.6g; "
              "walls K_n %.6g K_t %.6g g_n %.6g g_t %.6g\n",
              lm.mean_pair.kn, lm.mean_pair.kt, lm.mean_pair.gn, lm.mean_pair.gt, lm.mean_wall.kn, lm.mean_wall.kt,
              lm.mean_wall.gn, lm.mean_wall.gt);
}

template <int D>
int throughput(dem::CompressionProtocol<D>& proto, std::uint64_t steps, const std::string& lammps, const char* label) {
  auto& sim = proto.simulation();
  const auto net = sim.snapshot();
  if (!lammps.empty()) {
    // Written before the run: LAMMPS starts from the state forcenet starts from.
    const auto lm = convert_model(sim);
    print_conversion(lm);
    write_lammps_data(sim, lammps + ".data");
    write_lammps_input(sim, lm, lammps, "hertz", steps);
    write_lammps_input(sim, lm, lammps, "granular", steps);
  }
  const auto c0 = sim.counters();
  const Rates rates = timed_rates(sim, steps);
  const double rate = sim.options().threads > 1 ? rates.wall : rates.cpu;
  const auto& c = sim.counters();
  const auto after = sim.snapshot();
  // The rate first: per CPU second on one thread, per wall second on several
  // (dem_vs_lammps.sh reads the number before "M particle-steps/s").
  std::printf("%s: %u thread(s), %zu particles, rho %.4f, Z %.3f, %s dt %.4g, skin %.3g: %.3f M particle-steps/s (%s; "
              "%.3f per CPU second, %.3f per wall second; %llu steps, %llu "
              "list builds, %.2f list pairs per particle, damping limit acted %.3g times per contact-step)\n",
              label, sim.options().threads, sim.size(), sim.packing_fraction(), 2.0 * static_cast<double>(net.contact_count()) / static_cast<double>(sim.size()),
              dem::integrator_name(sim.options().integrator).c_str(), sim.options().dt, sim.options().skin,
              rate * static_cast<double>(sim.size()) / 1e6, sim.options().threads > 1 ? "wall time" : "CPU time",
              rates.cpu * static_cast<double>(sim.size()) / 1e6, rates.wall * static_cast<double>(sim.size()) / 1e6,
              static_cast<unsigned long long>(steps),
              static_cast<unsigned long long>(c.neighbour_builds - c0.neighbour_builds),
              static_cast<double>(c.pair_checks - c0.pair_checks) / static_cast<double>(steps) /
                  static_cast<double>(sim.size()),
              static_cast<double>(c.damping_limited - c0.damping_limited) /
                  std::max(1.0, static_cast<double>(steps) * static_cast<double>(net.contact_count())));
  std::printf("%s after the run: atoms %zu KE %.6e contacts %zu (before: %zu) list builds %llu\n", label, sim.size(),
              sim.kinetic_energy(), after.contact_count(), net.contact_count(),
              static_cast<unsigned long long>(c.neighbour_builds - c0.neighbour_builds));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dem_bench: accuracy and throughput of forcenet's DEM"};
  app.require_subcommand(1);
  app.add_subcommand("accuracy", "Collision error against dt for both integrators, with run time");
  auto* thr = app.add_subcommand("throughput", "Particle-steps per second on a dense paper system");
  std::string preset = "2d-hertz", lammps, integrator = "verlet";
  double rho = 0.85, dt = 0, skin = 0;
  std::uint64_t steps = 20000;
  unsigned threads = 1;
  std::string state;
  thr->add_option("--preset", preset, "2d-hertz or 3d-hertz")->capture_default_str();
  thr->add_option("--rho", rho, "Packing fraction")->capture_default_str();
  thr->add_option("--steps", steps, "Steps to time")->capture_default_str();
  thr->add_option("--integrator", integrator, "verlet or gear")->capture_default_str();
  thr->add_option("--threads", threads, "Threads stepping the system (the rate is then per wall second)")
      ->check(CLI::Range(1u, dem::kMaxThreads))
      ->capture_default_str();
  thr->add_option("--state", state, "Load the dense state from this checkpoint, or prepare it and save it there");
  thr->add_option("--dt", dt, "Time step (default: the paper's)");
  thr->add_option("--skin", skin, "Verlet-list skin in d_ave (default: the library's; LAMMPS gets the same)");
  thr->add_option("--lammps", lammps,
                 "Also write BASE.data, BASE.hertz.in and BASE.granular.in: the same packing and model for LAMMPS");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    if (*thr) {
      const auto kind = dem::parse_integrator(integrator);
      if (preset == "3d-hertz") {
        auto p = make_dense<3>(preset, rho, kind, dt, skin, threads, state);
        return throughput(*p, steps, lammps, preset.c_str());
      }
      auto p = make_dense<2>(preset, rho, kind, dt, skin, threads, state);
      return throughput(*p, steps, lammps, preset.c_str());
    }
    // Accuracy: Hertz pair at impact speed v0 (the paper's units), e = 0.5.
    const dem::Units hz = dem::make_units(dem::MaterialParameters{}, dem::NormalLaw::Hertz);
    dem::ModelSpec spec;
    spec.mu = 0;
    const dem::ContactModel damped = dem::make_contact_model(spec, hz);
    dem::ContactModel elastic = damped;
    elastic.gamma_n = 0;
    const auto exact = dem::solve_collision(dem::NormalLaw::Hertz, dem::ZeroForceRule::Attractive, hz.k_n,
                                            damped.gamma_n, 0.5, hz.v0);
    const Real t_el = dem::elastic_duration(dem::NormalLaw::Hertz, hz.k_n, 0.5, hz.v0);
    // Cost: wall time to simulate one tau_c of the dense 2D paper system (2000 disks, rho 0.85).
    std::printf("Hertz pair collision at v0 (reduced mass 1/2): reference e = %.6f, duration %.6f tau_c (damped), "
                "%.6f (elastic, closed form)\n",
                exact.restitution, exact.duration, t_el);
    std::printf("| integrator | dt / tau_c | error in e | rel. error in duration | elastic: rel. error in duration | "
                "elastic: energy drift | s per tau_c, 2000 dense disks |\n|---|---|---|---|---|---|---|\n");
    for (auto kind : {dem::IntegratorKind::Verlet, dem::IntegratorKind::Gear}) {
      auto dense = make_dense<2>("2d-hertz", 0.85, kind, 0.005, 0);
      const double sps = steps_per_second(dense->simulation(), 2000);
      for (Real h : {0.05, 0.02, 0.01, 0.005, 0.002, 0.001}) {
        const auto d = collide(damped, hz.v0, h, kind);
        const auto el = collide(elastic, hz.v0, h, kind);
        std::printf("| %s | %.3g | %+.2e | %+.2e | %+.2e | %+.2e | %.3g |\n", dem::integrator_name(kind).c_str(), h,
                    d.e - exact.restitution, d.duration / exact.duration - 1, el.duration / t_el - 1, el.energy,
                    1.0 / h / sps);
      }
    }
    return 0;
  } catch (const forcenet::Error& e) {
    std::fprintf(stderr, "dem_bench: %s\n", e.what());
    return 1;
  }
}
