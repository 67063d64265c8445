// Energy without damping (issue 6, item 6): a dense packing between fixed
// walls, gamma_n = gamma_t = 0, the preset's default dt, kicked so that
// contacts open and close. Total energy = translational + rotational kinetic
// + the normal springs of every pair and wall contact + the Cundall-Strack
// springs (Simulation::potential_energy()).
//
//  * mu = 0: nothing dissipates, so E must stay within a band around E(0)
//    (velocity Verlet is symplectic: the error oscillates, it does not grow;
//    Gear's predictor-corrector is not, and it drifts).
//  * mu > 0: Coulomb sliding dissipates, so E may fall but must not rise
//    above E(0) by more than a small band (the spring is capped, never
//    pumped), and it must stay finite and bounded.
//
// Built twice: the quick version (label unit, ~1 s) and, with
// FORCENET_DEM_ENERGY_LONG, the long one (label long, ~20 s in Release).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "forcenet/dem/packing.hpp"
#include "forcenet/dem/protocol.hpp"
#include "forcenet/dem/simulation.hpp"

using namespace forcenet::dem;

namespace {

// Distinct suite names: both executables register their tests with ctest.
#ifdef FORCENET_DEM_ENERGY_LONG
constexpr bool kLong = true;
#define ENERGY_SUITE DemEnergyLong
#else
constexpr bool kLong = false;
#define ENERGY_SUITE DemEnergy
#endif

struct Drift {
  Real max_rel = 0;        // max |E - E0| / E0 over the samples
  Real max_rise = 0;       // max (E - E0) / E0
  Real final_rel = 0;      // (E_end - E0) / E0
  Real contacts = 0;       // pair contacts per particle at the end
  std::uint64_t steps = 0;
};

// A dense state: the preset's packing compressed with damping to rho, relaxed
// a little, then copied into an undamped simulation with fixed walls and a
// random kick of speed `kick` per component.
template <int D>
std::unique_ptr<Simulation<D>> dense_undamped(const char* preset, std::size_t count, Real rho, IntegratorKind kind,
                                              Real mu, Real kick, Real dt_factor = 1) {
  Preset p = make_preset(preset, "small", 11);
  p.packing.count = count;
  p.packing.box_side = 0;
  p.model.mu = mu;
  const Packing packing = make_grid_packing(p.packing);
  SimulationOptions so;
  so.model = make_contact_model(p.model, make_units(MaterialParameters{}, p.law));
  so.integrator = IntegratorKind::Verlet;
  so.dt = p.dt;
  Simulation<D> squeeze(so, packing.lo, packing.hi);
  for (std::size_t i = 0; i < packing.size(); ++i) {
    Vec<D> x, v;
    for (int a = 0; a < D; ++a) {
      x[a] = packing.position[i][a];
      v[a] = packing.velocity[i][a];
    }
    squeeze.add_particle(x, v, packing.radius[i], packing.mass[i], packing.inertia[i]);
  }
  squeeze.set_wall_speed(0.02);
  while (squeeze.packing_fraction() < rho) squeeze.run(50);
  squeeze.set_wall_speed(0);
  squeeze.run(2000);

  SimulationOptions free = so;
  free.model.gamma_n = 0;
  free.model.gamma_t = 0;
  free.integrator = kind;
  free.dt = dt_factor * p.dt;
  free.initial_overlap_tolerance = 0.1;  // the compressed state overlaps (a few %)
  std::array<Real, 3> lo{0, 0, 0}, hi{0, 0, 0};
  for (int a = 0; a < D; ++a) {
    lo[static_cast<std::size_t>(a)] = squeeze.box_lo()[a];
    hi[static_cast<std::size_t>(a)] = squeeze.box_hi()[a];
  }
  auto sim = std::make_unique<Simulation<D>>(free, lo, hi);
  SplitMix64 rng(99);
  for (std::size_t i = 0; i < squeeze.size(); ++i) {
    Vec<D> v = squeeze.velocity(i);
    for (int a = 0; a < D; ++a) v[a] += kick * (2 * rng.uniform() - 1);
    sim->add_particle(squeeze.position(i), v, squeeze.radius(i), squeeze.mass(i), packing.inertia[i],
                      squeeze.spin(i));
  }
  return sim;
}

template <int D>
Drift measure(Simulation<D>& sim, std::uint64_t steps, std::uint64_t every) {
  sim.run(1);  // springs exist from the first force evaluation
  const Real e0 = sim.kinetic_energy() + sim.potential_energy();
  Drift d;
  for (std::uint64_t s = 0; s < steps; s += every) {
    sim.run(every);
    const Real e = sim.kinetic_energy() + sim.potential_energy();
    EXPECT_TRUE(std::isfinite(e));
    d.max_rel = std::max(d.max_rel, std::abs(e - e0) / e0);
    d.max_rise = std::max(d.max_rise, (e - e0) / e0);
    d.final_rel = (e - e0) / e0;
  }
  d.steps = steps;
  d.contacts = 2.0 * static_cast<Real>(sim.snapshot().contact_count()) / static_cast<Real>(sim.size());
  return d;
}

void report(const char* what, const Drift& d) {
  std::printf("%-40s %8llu steps, Z = %.2f: max |dE|/E0 = %.3e, max rise = %.3e, final = %+.3e\n", what,
              static_cast<unsigned long long>(d.steps), d.contacts, d.max_rel, d.max_rise, d.final_rel);
}

const std::uint64_t kSteps2D = kLong ? 60000 : 5000;
const std::uint64_t kSteps3D = kLong ? 30000 : 2000;

}  // namespace

// The bands below are about three times the drifts measured in Release on
// this machine (docs/reliability.md has the figures).

TEST(ENERGY_SUITE, FrictionlessHertzVerletConserves2D) {
  auto sim = dense_undamped<2>("2d-hertz", 300, 0.84, IntegratorKind::Verlet, 0, 0.05);
  const Drift d = measure(*sim, kSteps2D, 100);
  report("2d-hertz mu=0 verlet dt=0.02", d);
  EXPECT_GT(d.contacts, 2.0);  // a dense state: the test exercises many contacts
  EXPECT_LT(d.max_rel, 5e-3);
}

TEST(ENERGY_SUITE, FrictionlessLinearVerletConserves2D) {
  auto sim = dense_undamped<2>("2d-linear", 300, 0.84, IntegratorKind::Verlet, 0, 0.005);
  const Drift d = measure(*sim, kSteps2D, 100);
  report("2d-linear mu=0 verlet dt=0.02", d);
  EXPECT_GT(d.contacts, 2.0);
  EXPECT_LT(d.max_rel, 2e-3);
}

TEST(ENERGY_SUITE, FrictionlessHertzVerletConserves3D) {
  auto sim = dense_undamped<3>("3d-hertz", 250, 0.60, IntegratorKind::Verlet, 0, 0.05);
  const Drift d = measure(*sim, kSteps3D, 100);
  report("3d-hertz mu=0 verlet dt=0.005", d);
  EXPECT_GT(d.contacts, 2.0);
  EXPECT_LT(d.max_rel, 2e-3);
}

// Gear's 5-value predictor-corrector is not symplectic, and on an undamped
// oscillator it is unstable for omega dt above ~0.3 (docs/dem.md, the table
// of amplification factors). The dense 2D Hertz state at the paper's dt has
// contacts at omega dt ~ 0.4-0.5: the energy grows (this test says by how
// much, and fails if that ever stops, so that the docs get updated); run on,
// it blows up (the overlap limit stops it after ~1.5e4 steps). At a quarter
// of that dt, and for the linear law (omega dt ~ 0.1) at the default dt, it
// drifts slowly and steadily upwards: the band is a drift per step.
TEST(ENERGY_SUITE, FrictionlessHertzGearGrowsAtDefaultDt2D) {
  auto sim = dense_undamped<2>("2d-hertz", 300, 0.84, IntegratorKind::Gear, 0, 0.05);
  const Drift d = measure(*sim, 5000, 100);
  report("2d-hertz mu=0 gear dt=0.02", d);
  EXPECT_GT(d.max_rise, 0.1);
}

TEST(ENERGY_SUITE, FrictionlessHertzGearConservesAtQuarterDt2D) {
  auto sim = dense_undamped<2>("2d-hertz", 300, 0.84, IntegratorKind::Gear, 0, 0.05, 0.25);
  const Drift d = measure(*sim, kSteps2D, 100);
  report("2d-hertz mu=0 gear dt=0.005", d);
  EXPECT_LT(d.max_rel, 5e-8 * static_cast<Real>(d.steps));
}

TEST(ENERGY_SUITE, FrictionlessLinearGearConserves2D) {
  auto sim = dense_undamped<2>("2d-linear", 300, 0.84, IntegratorKind::Gear, 0, 0.005);
  const Drift d = measure(*sim, kSteps2D, 100);
  report("2d-linear mu=0 gear dt=0.02", d);
  EXPECT_LT(d.max_rel, 2.5e-7 * static_cast<Real>(d.steps));
}

TEST(ENERGY_SUITE, FrictionalHertzVerletDoesNotGainEnergy2D) {
  auto sim = dense_undamped<2>("2d-hertz", 300, 0.84, IntegratorKind::Verlet, 0.5, 0.05);
  const Drift d = measure(*sim, kSteps2D, 100);
  report("2d-hertz mu=0.5 verlet dt=0.02", d);
  EXPECT_LT(d.max_rise, 5e-3);
  EXPECT_LT(d.final_rel, 0.0);  // sliding dissipated something
  EXPECT_GT(d.final_rel, -1.0);
}

TEST(ENERGY_SUITE, FrictionalLinearVerletDoesNotGainEnergy2D) {
  auto sim = dense_undamped<2>("2d-linear", 300, 0.84, IntegratorKind::Verlet, 0.5, 0.005);
  const Drift d = measure(*sim, kSteps2D, 100);
  report("2d-linear mu=0.5 verlet dt=0.02", d);
  EXPECT_LT(d.max_rise, 5e-3);
  EXPECT_GT(d.final_rel, -1.0);
}
