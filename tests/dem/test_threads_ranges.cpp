// The threaded step (dem/src/threaded_step.hpp) on dense packings: 2, 3 and
// 4 threads give the bits of one thread (the whole checkpoint, every
// snapshot, the counters) for both dimensions, both laws, friction on and
// off, Gear and Verlet, walls moving in (list rebuilds, every wall touched),
// with the particles numbered along the rows (few pairs cross from one
// thread's range to the next) and numbered at random (most pairs cross), and
// with a run cut into run() calls of uneven lengths and health checks
// every few steps (the threads' jobs end there).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include "dem_test_support.hpp"
#include "forcenet/dem/packing.hpp"
#include "forcenet/error.hpp"

namespace {

using namespace demtest;

struct Dense {
  int dim;
  NormalLaw law;
  bool friction;
  IntegratorKind kind;
  bool shuffled;  // particles numbered at random instead of along the rows
};

std::string name_of(const Dense& c) {
  return std::to_string(c.dim) + "d_" + (c.law == NormalLaw::Hertz ? "hertz" : "linear") + "_" +
         (c.friction ? "mu" : "mu0") + "_" + integrator_name(c.kind) + (c.shuffled ? "_shuffled" : "");
}

// A dense packing: bidisperse particles on a grid whose spacing is the large
// diameter less a little, so that most neighbours touch from the start, with
// random velocities and spins, walls moving in and gravity along -y.
template <int D>
Simulation<D> dense_scene(const Dense& c, unsigned threads, std::uint32_t check_interval) {
  ContactModel m = model(c.law, 400.0, 3.0, c.friction ? 0.5 : 0.0, c.friction ? 1.5 : 0.0);
  SimulationOptions o = options(m, 1.0, c.kind, kAllWalls);
  o.threads = threads;
  o.check_interval = check_interval;
  o.gravity = {0, -0.05, 0};
  const int side = D == 2 ? 16 : 6;
  const Real spacing = 0.996;
  std::array<Real, 3> lo{0, 0, 0}, hi{0, 0, 0};
  for (int a = 0; a < D; ++a) hi[a] = side * spacing;
  const int count = D == 2 ? side * side : side * side * side;
  std::vector<int> order(static_cast<std::size_t>(count));
  std::iota(order.begin(), order.end(), 0);
  SplitMix64 shuffle(5 + D);
  if (c.shuffled)
    for (std::size_t k = order.size(); k > 1; --k)
      std::swap(order[k - 1], order[static_cast<std::size_t>(shuffle.next() % k)]);
  auto build = [&](Real step) {
    SimulationOptions oo = o;
    oo.dt = step;
    Simulation<D> sim(oo, lo, hi);
    for (int k : order) {
      SplitMix64 rk(static_cast<std::uint64_t>(1000 + k));
      std::array<int, 3> g{k % side, (k / side) % side, k / (side * side)};
      const bool large = rk.uniform() < 0.8;
      const Real radius = large ? 0.5 : 0.47;
      Vec<D> x, v;
      for (int a = 0; a < D; ++a) {
        x[a] = spacing * (0.5 + g[a]);
        v[a] = 0.05 * (rk.uniform() - 0.5);
      }
      Spin<D> w;
      for (int a = 0; a < w.size(); ++a) w[a] = 0.2 * (rk.uniform() - 0.5);
      const Real mass = D == 2 ? radius * radius : radius * radius * radius;
      sim.add_particle(x, v, radius, mass, (D == 2 ? 0.5 : 0.4) * mass * radius * radius, w);
    }
    sim.set_wall_speed(0.4);
    return sim;
  };
  // Gear is stable at a smaller fraction of the bound than Verlet (simulation.cpp, blow_up).
  return build((c.kind == IntegratorKind::Gear ? 0.1 : 0.25) * build(1.0).time_step_bound().dt_max);
}

template <int D>
std::string state_of(const Simulation<D>& sim) {
  std::ostringstream out;
  sim.save_state(out);
  return out.str();
}

std::string snapshot_text(const forcenet::topology::ContactNetwork& net) {
  std::ostringstream out;
  out << std::hexfloat;
  for (std::size_t k = 0; k < net.contact_count(); ++k)
    out << net.contact_i(k) << ' ' << net.contact_j(k) << ' ' << net.force(k) << ' ' << net.normal_force(k) << ' '
        << net.tangential_force(k) << '\n';
  for (std::size_t k = 0; k < net.wall_contact_count(); ++k)
    out << net.wall_contact_particle(k) << " w" << static_cast<int>(net.wall_contact_wall(k)) << ' '
        << net.wall_contact_force(k) << ' ' << net.wall_contact_tangential(k) << '\n';
  return out.str();
}

template <int D>
std::string counters_of(const Simulation<D>& sim) {
  const auto& c = sim.counters();
  return std::to_string(c.steps) + " steps, " + std::to_string(c.neighbour_builds) + " builds, " +
         std::to_string(c.pair_checks) + " pair checks, " + std::to_string(c.damping_limited) + " capped";
}

// What a run leaves after each of its pieces: state, snapshot, counters.
template <int D>
std::vector<std::string> run_in_pieces(Simulation<D>& sim, const std::vector<std::uint64_t>& pieces) {
  std::vector<std::string> out;
  for (std::uint64_t steps : pieces) {
    sim.run(steps);
    out.push_back(state_of(sim) + "\n" + snapshot_text(sim.snapshot()) + counters_of(sim));
  }
  return out;
}

template <int D>
void expect_bits_of_one_thread(const Dense& c) {
  SCOPED_TRACE(name_of(c));
  const std::vector<std::uint64_t> pieces{120, 120, 120};
  auto one = dense_scene<D>(c, 1, 16);
  const auto reference = run_in_pieces(one, pieces);
  const auto net = one.snapshot();
  // The scene is what the test needs: dense, the list rebuilt several times,
  // particles on the walls.
  EXPECT_GT(2.0 * static_cast<double>(net.contact_count()) / static_cast<double>(one.size()), D == 2 ? 3.0 : 4.0);
  EXPECT_GE(one.counters().neighbour_builds, 4u);
  EXPECT_GT(net.wall_contact_count(), 10u);
  std::printf("%s: Z %.2f, %llu list builds\n", name_of(c).c_str(),
              2.0 * static_cast<double>(net.contact_count()) / static_cast<double>(one.size()),
              static_cast<unsigned long long>(one.counters().neighbour_builds));
  for (unsigned threads : {2u, 3u, 4u}) {
    auto many = dense_scene<D>(c, threads, 16);
    const auto got = run_in_pieces(many, pieces);
    ASSERT_EQ(got.size(), reference.size());
    for (std::size_t k = 0; k < got.size(); ++k)
      EXPECT_TRUE(got[k] == reference[k]) << threads << " threads differ from one after piece " << k + 1;
  }
  // The same steps in uneven run() calls on 3 threads (jobs that end at the
  // end of a call, at a health check, or at a list build, in every order).
  auto uneven = dense_scene<D>(c, 3, 16);
  for (std::uint64_t steps : {1u, 7u, 16u, 1u, 33u, 62u, 120u, 100u, 20u}) uneven.run(steps);
  EXPECT_TRUE(state_of(uneven) + "\n" + snapshot_text(uneven.snapshot()) + counters_of(uneven) == reference.back())
      << "uneven run() calls on 3 threads";
}

std::vector<Dense> dense_cases() {
  std::vector<Dense> cases;
  for (int dim : {2, 3})
    for (NormalLaw law : {NormalLaw::Hertz, NormalLaw::Linear})
      for (bool friction : {true, false})
        for (IntegratorKind kind : {IntegratorKind::Verlet, IntegratorKind::Gear})
          cases.push_back({dim, law, friction, kind, false});
  for (int dim : {2, 3})
    for (IntegratorKind kind : {IntegratorKind::Verlet, IntegratorKind::Gear})
      cases.push_back({dim, NormalLaw::Hertz, true, kind, true});
  return cases;
}

class DenseThreads : public ::testing::TestWithParam<Dense> {};

TEST_P(DenseThreads, TwoThreeAndFourThreadsGiveTheBitsOfOne) {
  const Dense& c = GetParam();
  if (c.dim == 2) expect_bits_of_one_thread<2>(c);
  else expect_bits_of_one_thread<3>(c);
}

INSTANTIATE_TEST_SUITE_P(ThreadsRanges, DenseThreads, ::testing::ValuesIn(dense_cases()),
                         [](const ::testing::TestParamInfo<Dense>& info) { return name_of(info.param); });

// More threads than particles: some threads own no particle at all.
TEST(ThreadsRangesSmall, MoreThreadsThanParticles) {
  const Dense c{2, NormalLaw::Hertz, true, IntegratorKind::Verlet, false};
  ContactModel m = model(c.law, 400.0, 3.0, 0.5, 1.5);
  std::vector<std::string> out;
  for (unsigned threads : {1u, 8u}) {
    SimulationOptions o = options(m, 0.01, c.kind, kAllWalls);
    o.threads = threads;
    Simulation<2> sim(o, {0, 0, 0}, {3, 1, 0});
    sim.add_particle(Vec<2>(0.5, 0.5), Vec<2>(0.3, 0), 0.5, 1, 0.125);
    sim.add_particle(Vec<2>(1.5, 0.5), Vec<2>(-0.3, 0), 0.5, 1, 0.125);
    sim.add_particle(Vec<2>(2.5, 0.5), Vec<2>(0, 0.1), 0.49, 1, 0.12);
    sim.run(300);
    out.push_back(state_of(sim) + counters_of(sim));
  }
  EXPECT_TRUE(out[0] == out[1]);
}

// Walls that meet stop the run with the same error at the same step, the
// state left as one thread leaves it (Verlet's fused predictor applied,
// Gear's not yet), whatever the number of threads.
TEST(ThreadsRangesSmall, WallsThatMeetStopAsOnOneThread) {
  for (IntegratorKind kind : {IntegratorKind::Verlet, IntegratorKind::Gear}) {
    std::vector<std::string> out;
    for (unsigned threads : {1u, 2u, 3u}) {
      SimulationOptions o = options(model(NormalLaw::Hertz, 400.0, 3.0, 0.5, 1.5), 0.01, kind, kAllWalls);
      o.threads = threads;
      o.max_overlap_fraction = 0.9;
      o.max_kinetic_energy_per_particle = 1e30;
      Simulation<2> sim(o, {0, 0, 0}, {8, 1.2, 0});
      for (int k = 0; k < 8; ++k)
        sim.add_particle(Vec<2>(0.5 + k, 0.6), Vec<2>(0, 0), k % 2 ? 0.45 : 0.4, 1, 0.1);
      sim.set_wall_speed(3.0);  // the box is 1.2 high: the walls meet in 20 steps
      std::string what;
      try {
        sim.run(1000);
      } catch (const forcenet::Error& e) {
        what = e.what();
      }
      out.push_back(what + "\n" + std::to_string(sim.step_count()) + "\n" + state_of(sim));
      EXPECT_NE(what.find("walls have met"), std::string::npos) << threads << " threads: " << what;
    }
    for (std::size_t k = 1; k < out.size(); ++k)
      EXPECT_TRUE(out[k] == out[0]) << integrator_name(kind) << ", " << k + 1 << " threads";
  }
}

}  // namespace
