// Small scenes for the DEM tests: two bodies, one body on a wall.
#pragma once

#include "forcenet/dem/contact_model.hpp"
#include "forcenet/dem/simulation.hpp"

namespace demtest {

using namespace forcenet::dem;

inline ContactModel model(NormalLaw law, Real k_n, Real gamma_n, Real mu = 0, Real gamma_t = 0) {
  ContactModel m;
  m.law = law;
  m.k_n = k_n;
  m.gamma_n = gamma_n;
  m.k_t = 6.0 / 7.0 * k_n;
  m.gamma_t = gamma_t;
  m.mu = mu;
  return m;
}

inline SimulationOptions options(const ContactModel& m, Real dt, IntegratorKind kind = IntegratorKind::Verlet,
                                 unsigned walls = 0) {
  SimulationOptions o;
  o.model = m;
  o.dt = dt;
  o.integrator = kind;
  o.walls = walls;
  o.skin = 0.1;
  return o;
}

// Result of a head-on collision of two unit-mass disks of diameter 1.
struct Measured {
  Real restitution = 0;
  Real duration = 0;
  Real energy_ratio = 0;
};

inline Measured head_on(const ContactModel& m, Real speed, Real dt, IntegratorKind kind) {
  Simulation<2> sim(options(m, dt, kind), {-10, -10, 0}, {10, 10, 0});
  // Start just touching (gap 0) so the duration is counted from first contact.
  sim.add_particle(Vec<2>(-0.5, 0), Vec<2>(0.5 * speed, 0), 0.5, 1.0, 0.125);
  sim.add_particle(Vec<2>(0.5, 0), Vec<2>(-0.5 * speed, 0), 0.5, 1.0, 0.125);
  const Real e0 = sim.kinetic_energy();
  std::uint64_t steps = 0;
  // Step until the centres are farther apart than the contact distance.
  do {
    sim.run(1);
    ++steps;
  } while ((sim.position(0) - sim.position(1)).norm() < 1.0 && steps < 100000000);
  // Interpolate the separation time inside the last step.
  const Real gap_now = (sim.position(0) - sim.position(1)).norm() - 1.0;
  const Real rel_speed = (sim.velocity(1) - sim.velocity(0))[0];
  Measured r;
  r.duration = static_cast<Real>(steps) * dt - gap_now / rel_speed;
  r.restitution = rel_speed / speed;
  r.energy_ratio = sim.kinetic_energy() / e0;
  return r;
}

}  // namespace demtest
