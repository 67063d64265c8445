// A whole Simulation under a contact law that only the tests define
// (cohesive_law.hpp: linear with a constant cohesive pull c), built through
// the internal hook of dem/src/dispatch_select.hpp (LawDispatch) with no
// library file naming the law. Every law-dependent part of the run comes
// from the test's type: the pair and wall forces of the stepping loops (one
// thread and threaded), the recording loop of snapshot(), the elastic
// energy, the time-step bound; checkpoints carry its state like any other.
// Each check has an analytic value that the plain linear law misses, so
// dropping the cohesive term fails them.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

#include "cohesive_law.hpp"
#include "dispatch_select.hpp"
#include "forcenet/dem/simulation.hpp"
#include "forcenet/error.hpp"

namespace {

using namespace forcenet::dem;
namespace fd = forcenet::dem::detail;
using demtest::CohesiveLinearLaw;
using demtest::kCohesion;

using CohesiveOnly = fd::LawList<CohesiveLinearLaw>;

constexpr Real kStiffness = 100.0;

SimulationOptions cohesive_options(Real dt, IntegratorKind kind, Real gamma_n, unsigned walls) {
  SimulationOptions o;
  o.model.law = CohesiveLinearLaw::id;
  o.model.k_n = kStiffness;
  o.model.gamma_n = gamma_n;
  o.model.mu = 0;
  o.integrator = kind;
  o.dt = dt;
  o.walls = walls;
  return o;
}

template <int D>
Simulation<D> make(const SimulationOptions& o) {
  return fd::LawDispatch<D, CohesiveOnly>::make(o, {-5, -5, -5}, {5, 5, 5});
}

template <int D>
Real inertia() {
  return D == 2 ? 0.125 : 0.1;  // a disk / sphere of unit mass and radius 1/2
}

// Two unit masses of radius 1/2 meet head on at relative speed v, undamped.
// Under the attractive rule the pull only lowers the repulsion: force-free
// to x0 = c / k_n, half a period of the spring about x0, force-free out. So
// the contact lasts 2 x0 / v + pi sqrt(m / k_n) (0.2341 here, the plain
// linear law 0.2221), the overlap peaks at x0 + v sqrt(m / k_n) (0.03836
// against 0.03536), and they leave at the speed they met.
struct Collision {
  Real duration = 0, max_overlap = 0, exit_speed = 0;
  std::array<Real, 3> final_x{};
};

template <int D>
Collision collide(IntegratorKind kind, unsigned threads) {
  const Real speed = 0.5, reduced = 0.5;
  const Real dt = CohesiveLinearLaw::collision_time(kStiffness, reduced, speed) / 2000;
  SimulationOptions o = cohesive_options(dt, kind, 0.0, 0);
  o.threads = threads;
  Simulation<D> sim = make<D>(o);
  Vec<D> x0 = Vec<D>::Zero(), x1 = Vec<D>::Zero(), v0 = Vec<D>::Zero(), v1 = Vec<D>::Zero();
  x0[0] = -0.5;
  x1[0] = 0.5;
  v0[0] = 0.5 * speed;
  v1[0] = -0.5 * speed;
  sim.add_particle(x0, v0, 0.5, 1.0, inertia<D>());
  sim.add_particle(x1, v1, 0.5, 1.0, inertia<D>());
  Collision c;
  std::uint64_t steps = 0;
  Real gap = 0;
  do {
    sim.run(1);
    ++steps;
    gap = (sim.position(0) - sim.position(1)).norm() - 1.0;
    c.max_overlap = std::max(c.max_overlap, -gap);
  } while (gap < 0 && steps < 100000);
  c.exit_speed = (sim.velocity(1) - sim.velocity(0))[0];
  c.duration = static_cast<Real>(steps) * dt - gap / c.exit_speed;  // back to the crossing inside the last step
  for (int a = 0; a < D; ++a) c.final_x[static_cast<std::size_t>(a)] = sim.position(1)[a];
  return c;
}

template <int D>
void check_collision(IntegratorKind kind) {
  SCOPED_TRACE(std::to_string(D) + "D " + integrator_name(kind));
  const Real speed = 0.5, reduced = 0.5;
  const Collision c = collide<D>(kind, 1);
  EXPECT_NEAR(c.duration / CohesiveLinearLaw::collision_time(kStiffness, reduced, speed), 1.0, 2e-3);
  EXPECT_NEAR(c.max_overlap / CohesiveLinearLaw::collision_overlap(kStiffness, reduced, speed), 1.0, 2e-3);
  EXPECT_NEAR(c.exit_speed / speed, 1.0, 2e-3);
  // The closed form is the law's own; the numbers it must differ from:
  const Real linear_duration = std::numbers::pi * std::sqrt(reduced / kStiffness);
  EXPECT_GT(c.duration / linear_duration, 1.04);
}

TEST(DemLawSimulation, CollisionFollowsTheTestLaw2D) {
  check_collision<2>(IntegratorKind::Verlet);
  check_collision<2>(IntegratorKind::Gear);
}

TEST(DemLawSimulation, CollisionFollowsTheTestLaw3D) {
  check_collision<3>(IntegratorKind::Verlet);
  check_collision<3>(IntegratorKind::Gear);
}

// The threaded loops are compiled for the test law too, with the bits of one thread.
TEST(DemLawSimulation, TwoThreadsGiveTheBitsOfOne) {
  for (const auto kind : {IntegratorKind::Verlet, IntegratorKind::Gear}) {
    const Collision one = collide<2>(kind, 1), two = collide<2>(kind, 2);
    EXPECT_EQ(one.final_x, two.final_x);
    EXPECT_EQ(one.duration, two.duration);
  }
}

// One unit mass at rest on the lower y wall under gravity g = 1, damped:
// it settles where k_n x - c = m g, x = (m g + c) / k_n = 0.013 (linear:
// 0.010). There the wall pushes with m g, the stored energy is
// k_n x^2 / 2 - c x, and the time-step bound reads the law's stiffness.
template <int D>
void check_rest_on_wall(IntegratorKind kind) {
  SCOPED_TRACE(std::to_string(D) + "D " + integrator_name(kind));
  const Real g = 1.0, r = 0.5;
  SimulationOptions o = cohesive_options(0.005, kind, 10.0, 1u << 2);
  o.gravity = {0, -g, 0};
  Simulation<D> sim = make<D>(o);
  Vec<D> x = Vec<D>::Zero();
  x[1] = -5 + r;  // touching the wall
  sim.add_particle(x, Vec<D>::Zero(), r, 1.0, inertia<D>());
  sim.run(4000);  // 20 tau_c: the damped spring has decayed by e^-100
  const Real expected = (1.0 * g + kCohesion) / kStiffness;
  const Real overlap = r - (sim.position(0)[1] - sim.box_lo()[1]);
  EXPECT_NEAR(overlap / expected, 1.0, 1e-9);
  EXPECT_NEAR(sim.potential_energy(), 0.5 * kStiffness * overlap * overlap - kCohesion * overlap, 1e-12);
  const auto net = sim.snapshot();
  ASSERT_EQ(net.wall_contact_count(), 1u);
  EXPECT_NEAR(net.wall_contact_normal(0), 1.0 * g, 1e-9);
  EXPECT_NEAR(sim.wall_forces()[2], 1.0 * g, 1e-9);
  const TimeStepBound b = sim.time_step_bound();
  EXPECT_EQ(b.reason.rfind("cohesive linear stiffness", 0), 0u) << b.reason;
  EXPECT_NEAR(b.omega, std::sqrt(kStiffness / 1.0), 1e-12);  // one particle: reduced mass m
}

TEST(DemLawSimulation, RestsOnAWallWhereTheCohesiveForceBalancesGravity) {
  check_rest_on_wall<2>(IntegratorKind::Verlet);
  check_rest_on_wall<2>(IntegratorKind::Gear);
  check_rest_on_wall<3>(IntegratorKind::Verlet);
  check_rest_on_wall<3>(IntegratorKind::Gear);
}

// A checkpoint of a run under the test law resumes to the same bits.
TEST(DemLawSimulation, CheckpointResumesToTheSameBits) {
  SimulationOptions o = cohesive_options(0.005, IntegratorKind::Gear, 5.0, 1u << 2);
  o.gravity = {0, -1, 0};
  o.model.mu = 0.5;
  o.model.k_t = 6.0 / 7.0 * kStiffness;
  auto build = [&] {
    Simulation<2> sim = make<2>(o);
    for (int k = 0; k < 4; ++k)
      sim.add_particle(Vec<2>(-1.5 + k, -4.5 + 0.1 * k), Vec<2>(0.05 * k, 0), 0.5, 1.0, 0.125);
    return sim;
  };
  Simulation<2> whole = build();
  whole.run(300);
  std::stringstream state;
  whole.save_state(state);
  whole.run(300);
  Simulation<2> resumed = build();
  resumed.load_state(state);
  resumed.run(300);
  for (std::size_t p = 0; p < whole.size(); ++p) {
    EXPECT_EQ(whole.position(p), resumed.position(p));
    EXPECT_EQ(whole.spin(p), resumed.spin(p));
  }
}

// The hook checks the law against its own list; the public constructor
// against the library's, which does not have the test law.
TEST(DemLawSimulation, EachListRefusesTheLawsItDoesNotHave) {
  SimulationOptions o = cohesive_options(0.005, IntegratorKind::Verlet, 0.0, 0);
  try {
    Simulation<2> sim(o, {-5, -5, 0}, {5, 5, 0});
    ADD_FAILURE() << "the library's list accepted the test law";
  } catch (const forcenet::InputError& e) {
    EXPECT_EQ(std::string(e.what()), "contact model: law = 100 is not linear or hertz");
  }
  o.model.law = NormalLaw::Linear;
  try {
    make<2>(o);
    ADD_FAILURE() << "a list without the linear law accepted it";
  } catch (const forcenet::InputError& e) {
    EXPECT_EQ(std::string(e.what()), "contact model: law = 0 is not cohesive-linear");
  }
  // Every other check of the public constructor still applies.
  o.model.law = CohesiveLinearLaw::id;
  o.dt = -1;
  try {
    make<2>(o);
    ADD_FAILURE() << "a negative time step was accepted";
  } catch (const forcenet::InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("time step dt = ", 0), 0u) << e.what();
  }
  o.dt = 0.005;
  o.model.k_n = -1;
  EXPECT_THROW(make<2>(o), forcenet::InputError);
}

}  // namespace
