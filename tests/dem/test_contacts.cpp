// Walls, friction and many-particle invariants.
#include <gtest/gtest.h>

#include <cmath>

#include "dem_test_support.hpp"
#include "forcenet/dem/packing.hpp"
#include "forcenet/dem/units.hpp"
#include "forcenet/error.hpp"

using namespace demtest;

namespace {
constexpr unsigned kFloor = 1u << 2;  // the y- wall only

// A disk of radius 0.5, mass 1 settling on the floor under gravity g; returns the overlap.
Real settle(NormalLaw law, Real k_n, Real g, IntegratorKind kind) {
  const Real gamma = law == NormalLaw::Linear ? 2.0 : 40.0;  // strongly damped: settles fast
  auto o = options(model(law, k_n, gamma), 0.005, kind, kFloor);
  o.gravity = {0, -g, 0};
  Simulation<2> sim(o, {-5, 0, 0}, {5, 10, 0});
  sim.add_particle(Vec<2>(0, 0.5), Vec<2>(0, 0), 0.5, 1.0, 0.125);
  sim.run(100000);
  EXPECT_LT(sim.kinetic_energy(), 1e-25);
  return 0.5 - sim.position(0)[1];
}
}  // namespace

TEST(DemWall, RestingOverlapLinearAndHertz) {
  // Static equilibrium k x^delta = m g is exact in both integrators once the
  // motion has decayed (damping leaves no trace at rest): 1e-9 relative.
  for (auto kind : {IntegratorKind::Verlet, IntegratorKind::Gear}) {
    EXPECT_NEAR(settle(NormalLaw::Linear, 10.0, 0.05, kind) / (0.05 / 10.0), 1.0, 1e-9);
    EXPECT_NEAR(settle(NormalLaw::Hertz, 800.0, 0.05, kind) / std::pow(0.05 / 800.0, 2.0 / 3.0), 1.0, 1e-9);
  }
}

TEST(DemFriction, ObliqueImpactSliding) {
  // A disk hits the floor with v_t = 20 v_n: the contact slides throughout,
  // so |F_t| = mu F_n at every step and the tangential impulse is mu times
  // the normal one: dv_t = -mu (1 + e) v_n, and the spin gained is
  // m R |dv_t| / I. Both integrators update all velocities with the same
  // force sums, so the identity holds to round-off: 1e-9 relative.
  const Real k = 10.0, gamma = 1.0, mu = 0.5, vn = 1e-3, vt = 20 * vn;
  for (auto kind : {IntegratorKind::Verlet, IntegratorKind::Gear}) {
    auto o = options(model(NormalLaw::Linear, k, gamma, mu, gamma), 1e-3, kind, kFloor);
    Simulation<2> sim(o, {-50, 0, 0}, {50, 10, 0});
    const Real m = 1.0, r = 0.5, inertia = 0.5 * m * r * r;
    sim.add_particle(Vec<2>(0, 0.5), Vec<2>(vt, -vn), r, m, inertia);
    sim.run(1);
    while (sim.position(0)[1] < 0.5) sim.run(1);
    const Real e = sim.velocity(0)[1] / vn;
    const Real dvt = sim.velocity(0)[0] - vt;
    // The wall restitution (reduced mass m) from the fine-step solver: the
    // discretisation error of the damping term at dt = t_c / 1000 is ~1e-3.
    const Real e_wall = solve_collision(NormalLaw::Linear, ZeroForceRule::Attractive, k, gamma, m, vn).restitution;
    EXPECT_NEAR(e, e_wall, 3e-3);
    EXPECT_NEAR(dvt / (-mu * (1 + e) * vn), 1.0, 1e-9);
    // Friction at the bottom contact of a disk moving in +x spins it clockwise (negative z).
    EXPECT_NEAR(sim.spin(0)[0] / (-m * r * std::abs(dvt) / inertia), 1.0, 1e-9);
  }
}

TEST(DemFriction, SpringBelowCapStoresAndReturnsForce) {
  // A disk resting on the floor (gravity), nudged sideways with mu large and
  // no tangential damping: the Cundall-Strack spring sticks, stores energy
  // and gives it back. Kinetic + spring energy (|F_t|^2 / (2 k_t), linear
  // law) stays constant: 1e-4 at dt = T / 1200 (T the tangential period).
  // Rolling costs no spring energy, and the angular momentum about the
  // contact is conserved, so the disk oscillates about rolling at 2v/3:
  // the spring takes at most 1/3 of the energy, the kinetic energy swings
  // between 2/3 and all of it (1e-2: sampled every 10 steps).
  const Real k = 10.0, g = 0.05, v = 1e-4;
  auto o = options(model(NormalLaw::Linear, k, 2.0, 100.0, 0.0), 1e-3, IntegratorKind::Verlet, kFloor);
  o.gravity = {0, -g, 0};
  Simulation<2> sim(o, {-5, 0, 0}, {5, 10, 0});
  sim.add_particle(Vec<2>(0, 0.5 - g / k), Vec<2>(v, 0), 0.5, 1.0, 0.125);
  const Real e0 = sim.kinetic_energy();
  const Real kt = 6.0 / 7.0 * k;
  Real max_spring = 0, min_kinetic = e0, max_kinetic_after_min = 0;
  for (int i = 0; i < 400; ++i) {
    sim.run(10);
    const auto net = sim.snapshot();
    ASSERT_EQ(net.wall_contact_count(), 1u);
    const Real ft = net.wall_contact_tangential(0), fn = net.wall_contact_normal(0);
    EXPECT_LT(ft, 100.0 * fn);
    const Real spring = ft * ft / (2 * kt);
    const Real ke = sim.kinetic_energy();
    EXPECT_NEAR((ke + spring) / e0, 1.0, 1e-4) << "at step " << sim.step_count();
    max_spring = std::max(max_spring, spring);
    if (ke < min_kinetic) {
      min_kinetic = ke;
      max_kinetic_after_min = 0;
    }
    max_kinetic_after_min = std::max(max_kinetic_after_min, ke);
  }
  EXPECT_NEAR(max_spring / e0, 1.0 / 3.0, 1e-2);
  EXPECT_NEAR(min_kinetic / e0, 2.0 / 3.0, 1e-2);
  EXPECT_NEAR(max_kinetic_after_min / e0, 1.0, 1e-2);  // the force was given back
}

TEST(DemMany, MomentumConservedWithoutWalls) {
  // 200 bidisperse disks with friction, no walls, dense random start: every
  // pair force and torque is applied equal and opposite, so total momentum
  // is conserved to round-off (1e-13 of the total |p| scale).
  PackingSpec spec;
  spec.count = 200;
  spec.box_side = 0;
  spec.grid_gap = 0.01;
  spec.initial_speed = 0.05;
  spec.seed = 7;
  const Packing p = make_grid_packing(spec);
  const Units hz = make_units(MaterialParameters{}, NormalLaw::Hertz);
  ModelSpec ms;
  const ContactModel m = make_contact_model(ms, hz);
  for (auto kind : {IntegratorKind::Verlet, IntegratorKind::Gear}) {
    auto o = options(m, 0.002, kind, 0);
    o.initial_overlap_tolerance = 0.1;  // the squeezed start overlaps by up to 4 %
    Simulation<2> sim(o, p.lo, p.hi);
    Real scale = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      // Squeezed by 5 %: the start overlaps, so contacts act from step one.
      sim.add_particle(Vec<2>(0.95 * p.position[i][0], 0.95 * p.position[i][1]), Vec<2>(p.velocity[i][0], p.velocity[i][1]),
                       p.radius[i], p.mass[i], p.inertia[i]);
      scale += p.mass[i] * std::hypot(p.velocity[i][0], p.velocity[i][1]);
    }
    const Vec<2> p0 = sim.momentum();
    EXPECT_GT(sim.snapshot().contact_count(), 20u);  // the test exercises contacts
    sim.run(3000);
    EXPECT_LT((sim.momentum() - p0).norm(), 1e-13 * scale);
  }
}

TEST(DemValidation, RejectsBadParameters) {
  auto m = model(NormalLaw::Linear, 10.0, 1.0);
  auto o = options(m, 0.01);
  o.dt = -1;
  EXPECT_THROW((Simulation<2>(o, {0, 0, 0}, {1, 1, 0})), forcenet::InputError);
  o = options(m, 0.01);
  o.model.gamma_n = -1;
  EXPECT_THROW((Simulation<2>(o, {0, 0, 0}, {1, 1, 0})), forcenet::InputError);
  o = options(m, 0.01);
  EXPECT_THROW((Simulation<2>(o, {0, 0, 0}, {0, 1, 0})), forcenet::InputError);
  Simulation<2> sim(options(m, 0.01), {0, 0, 0}, {1, 1, 0});
  EXPECT_THROW(sim.add_particle(Vec<2>(0.5, 0.5), Vec<2>(0, 0), -0.1, 1, 1), forcenet::InputError);
  // A time step far too large for the stiffness is rejected before running.
  Simulation<2> stiff(options(model(NormalLaw::Linear, 1e6, 0.0), 0.01), {0, 0, 0}, {4, 4, 0});
  stiff.add_particle(Vec<2>(1, 1), Vec<2>(0, 0), 0.5, 1, 0.125);
  stiff.add_particle(Vec<2>(2.5, 1), Vec<2>(0, 0), 0.5, 1, 0.125);
  EXPECT_THROW(stiff.run(1), forcenet::InputError);
}

TEST(DemValidation, SqueezedAtRestIsAnOverloadNotABlowUp) {
  // One disk between two walls that close on it slowly: it stays at rest
  // while its overlaps grow, so tripping the overlap limit is an overload,
  // and the message must not send the user to a smaller dt.
  auto o = options(model(NormalLaw::Linear, 10.0, 1.0), 0.01, IntegratorKind::Verlet, kAllWalls);
  o.max_overlap_fraction = 0.01;
  Simulation<2> sim(o, {0, 0, 0}, {1.02, 3, 0});
  sim.add_particle(Vec<2>(0.51, 1.5), Vec<2>(0, 0), 0.5, 1, 0.125);
  sim.set_wall_speed(1e-3);
  try {
    sim.run(5000);
    FAIL() << "the overlap limit did not trip";
  } catch (const forcenet::Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("while the packing was at rest"), std::string::npos) << what;
    EXPECT_NE(what.find("a smaller dt will not help"), std::string::npos) << what;
    EXPECT_EQ(what.find("try dt"), std::string::npos) << what;
  }
}

TEST(DemValidation, DetectsBlowUp) {
  // Two disks driven into each other far faster than the contact can stop
  // them at this dt: the overlap check stops the run with a message.
  auto o = options(model(NormalLaw::Linear, 10.0, 0.0), 0.2);
  Simulation<2> sim(o, {-10, -10, 0}, {10, 10, 0});
  sim.add_particle(Vec<2>(-0.6, 0), Vec<2>(5, 0), 0.5, 1, 0.125);
  sim.add_particle(Vec<2>(0.6, 0), Vec<2>(-5, 0), 0.5, 1, 0.125);
  try {
    sim.run(100);
    FAIL() << "no blow-up detected";
  } catch (const forcenet::Error& e) {
    EXPECT_NE(std::string(e.what()).find("blew up"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("try dt"), std::string::npos) << e.what();
  }
}
