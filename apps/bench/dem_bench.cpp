// DEM benchmarks (not tests): "accuracy" prints the error of binary
// collisions against the fine-step solution and the closed form next to the
// run time each dt costs on a dense packing; "throughput" prepares a dense
// packing of a paper system, measures particle-steps per second, and can
// write it as a LAMMPS data file so that scripts/dem_vs_lammps.sh runs the
// same state in LAMMPS (apps/bench/dem_vs_lammps.sh).
#include <CLI/CLI.hpp>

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
                                                        Real dt, Real skin) {
  dem::Preset p = dem::make_preset(preset, "paper", 1);
  dem::SimulationOptions so;
  so.model = dem::make_contact_model(p.model, dem::make_units(dem::MaterialParameters{}, p.law));
  so.integrator = kind;
  so.dt = dt > 0 ? dt : p.dt;
  if (skin > 0) so.skin = skin;
  p.protocol.wall_speed *= 10;  // faster than the paper (a benchmark set-up), slow enough to stay gentle
  p.protocol.delta_rho = rho;  // one stage: the first target is rho itself
  p.protocol.rho_max = rho;
  p.protocol.relax_window = 5000;
  p.protocol.max_relax_windows = 1;
  auto proto = std::make_unique<dem::CompressionProtocol<D>>(so, dem::make_grid_packing(p.packing), p.protocol);
  proto->run_stage();
  return proto;
}

// Process CPU time, not wall time: the benchmark machines are shared, and a
// single-threaded run's CPU time is what the core actually spent on it.
double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

template <int D>
double steps_per_second(dem::Simulation<D>& sim, std::uint64_t steps) {
  const double t0 = cpu_seconds();
  sim.run(steps);
  return static_cast<double>(steps) / (cpu_seconds() - t0);
}

template <int D>
void write_lammps_data(const dem::Simulation<D>& sim, const std::string& path) {
  std::ofstream out(path);
  out.precision(17);
  out << "forcenet dem_bench dense packing (units: d_ave, m_bar, tau_c)\n\n" << sim.size() << " atoms\n1 atom types\n\n";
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
    out << p + 1 << " 1 " << d << ' ' << sim.mass(p) / volume;
    for (int a = 0; a < 3; ++a) out << ' ' << (a < D ? sim.position(p)[a] : 0.0);
    out << '\n';
  }
}

// LAMMPS GRANULAR input for the same state: pair_style granular hertz with
// viscoelastic damping (eta = eta0 a m_eff, a = sqrt(R_eff x)) and
// linear_history friction; LAMMPS scales k_n and k_t by a, forcenet by x^beta,
// so the constants are converted at R_eff = 1/4 and m_eff = 1/2 (two mean
// particles): the same law for mean pairs, within the bidispersity for others.
// Tangential damping off (x_gamma_t = 0): LAMMPS' Verlet is unstable with it
// at this dt (FACTS), and it costs the same arithmetic either way.
template <int D>
void write_lammps_input(const dem::Simulation<D>& sim, const std::string& base, std::uint64_t steps) {
  const auto& m = sim.options().model;
  const Real a_scale = std::sqrt(0.25), m_eff = 0.5;
  const Real kn = m.k_n / a_scale, kt = m.k_t / a_scale;
  // LAMMPS has no damping limit: at the paper's damping its Verlet loses the
  // packing within a few hundred steps (damping rate * dt > 2 at these
  // overlaps), so the baseline runs with a tenth of it. Throughput does not
  // depend on the damping value, only on the arithmetic per contact.
  const Real eta0 = 0.1 * m.gamma_n / (a_scale * m_eff);
  std::ofstream in(base + ".in");
  in.precision(10);
  in << "# generated by dem_bench throughput: the forcenet dense packing in LAMMPS GRANULAR\n"
     << "units lj\ndimension " << D << "\natom_style sphere\nboundary f f " << (D == 2 ? "p" : "f") << "\n"
     << "comm_modify vel yes\nnewton off\nread_data " << base << ".data\n";
  const std::string model = "hertz " + std::to_string(kn) + " " + std::to_string(eta0) +
                            " damping viscoelastic limit_damping tangential linear_history " + std::to_string(kt) + " 0.0 " +
                            std::to_string(m.mu);
  in << "pair_style granular\npair_coeff * * " << model << "\n";
  const char* plane[3] = {"xplane", "yplane", "zplane"};
  for (int a = 0; a < D; ++a)
    in << "fix wall" << a << " all wall/gran granular " << model << " " << plane[a] << ' ' << sim.box_lo()[a] << ' '
       << sim.box_hi()[a] << "\n";
  in << "neighbor " << sim.options().skin << " bin\nneigh_modify delay 0 every 1 check yes\n"
     << "fix integrate all nve/sphere" << (D == 2 ? " disc" : "") << "\n"
     << (D == 2 ? "fix flat all enforce2d\n" : "") << "timestep " << sim.options().dt << "\n"
     << "thermo " << steps / 4 << "\nthermo_style custom step atoms ke\nrun " << steps << "\n";
}

template <int D>
int throughput(dem::CompressionProtocol<D>& proto, std::uint64_t steps, const std::string& lammps, const char* label) {
  auto& sim = proto.simulation();
  const auto net = sim.snapshot();
  const auto c0 = sim.counters();
  const double rate = steps_per_second(sim, steps);
  const auto& c = sim.counters();
  std::printf("%s: %zu particles, rho %.4f, Z %.3f, %s dt %.4g, skin %.3g: %.3f M particle-steps/s (%llu steps, %llu "
              "list builds, %.2f list pairs per particle, damping limit acted %.3g times per contact-step)\n",
              label, sim.size(), sim.packing_fraction(), 2.0 * static_cast<double>(net.contact_count()) / static_cast<double>(sim.size()),
              dem::integrator_name(sim.options().integrator).c_str(), sim.options().dt, sim.options().skin,
              rate * static_cast<double>(sim.size()) / 1e6, static_cast<unsigned long long>(steps),
              static_cast<unsigned long long>(c.neighbour_builds - c0.neighbour_builds),
              static_cast<double>(c.pair_checks - c0.pair_checks) / static_cast<double>(steps) /
                  static_cast<double>(sim.size()),
              static_cast<double>(c.damping_limited - c0.damping_limited) /
                  std::max(1.0, static_cast<double>(steps) * static_cast<double>(net.contact_count())));
  if (!lammps.empty()) {
    write_lammps_data(sim, lammps + ".data");
    write_lammps_input(sim, lammps, steps);
  }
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
  thr->add_option("--preset", preset, "2d-hertz or 3d-hertz")->capture_default_str();
  thr->add_option("--rho", rho, "Packing fraction")->capture_default_str();
  thr->add_option("--steps", steps, "Steps to time")->capture_default_str();
  thr->add_option("--integrator", integrator, "verlet or gear")->capture_default_str();
  thr->add_option("--dt", dt, "Time step (default: the paper's)");
  thr->add_option("--skin", skin, "Verlet-list skin in d_ave (default: the library's; LAMMPS gets the same)");
  thr->add_option("--lammps", lammps, "Also write BASE.data and BASE.in: the same packing and model for LAMMPS");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    if (*thr) {
      const auto kind = dem::parse_integrator(integrator);
      if (preset == "3d-hertz") {
        auto p = make_dense<3>(preset, rho, kind, dt, skin);
        return throughput(*p, steps, lammps, preset.c_str());
      }
      auto p = make_dense<2>(preset, rho, kind, dt, skin);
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
