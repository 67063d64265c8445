// SimulationOptions::threads: a run on 2 or 3 threads has the bits of the
// run on one thread (positions, velocities, springs: the whole checkpoint,
// and every snapshot on the way), for both dimensions, both laws, with and
// without friction, walls and both integrators; and a checkpoint written on
// two threads resumes on one as if never stopped.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "dem_test_support.hpp"
#include "forcenet/dem/packing.hpp"
#include "forcenet/error.hpp"

namespace {

using namespace demtest;

struct Case {
  int dim;
  NormalLaw law;
  bool friction;
  IntegratorKind kind;
  ZeroForceRule rule;
  bool wall_friction;
};

std::string name_of(const Case& c) {
  return std::to_string(c.dim) + "d-" + (c.law == NormalLaw::Hertz ? "hertz" : "linear") + "-" +
         (c.friction ? "mu" : "mu0") + "-" + integrator_name(c.kind) + "-" + rule_name(c.rule) +
         (c.wall_friction ? "" : "-smoothwalls");
}

// A box of bidisperse particles on a jittered grid, a few touching, with
// random velocities and spins, whose walls move in: within the run most
// particles gain contacts, the list is rebuilt many times, and particles
// reach every wall.
template <int D>
Simulation<D> make_scene(const Case& c, unsigned threads, Real dt = 0) {
  ContactModel m = model(c.law, 200.0, 2.0, c.friction ? 0.5 : 0.0, c.friction ? 1.0 : 0.0);
  m.rule = c.rule;
  SimulationOptions o = options(m, 1.0, c.kind, kAllWalls);
  o.wall_friction = c.wall_friction;
  o.threads = threads;
  const int side = D == 2 ? 18 : 7;
  std::array<Real, 3> lo{0, 0, 0}, hi{0, 0, 0};
  for (int a = 0; a < D; ++a) hi[a] = side * 1.0;
  // The step: 0.3 of the start-up bound of the scene (computed once, below).
  SplitMix64 rng(11 + D);
  auto build = [&](Real step) {
    SimulationOptions oo = o;
    oo.dt = step;
    Simulation<D> sim(oo, lo, hi);
    SplitMix64 r = rng;
    std::array<int, 3> g{0, 0, 0};
    const int count = D == 2 ? side * side : side * side * side;
    for (int k = 0; k < count; ++k) {
      g[0] = k % side;
      g[1] = (k / side) % side;
      g[2] = k / (side * side);
      const bool large = r.uniform() < 0.6;
      const Real radius = large ? 0.5 : 0.37;
      Vec<D> x, v;
      for (int a = 0; a < D; ++a) {
        x[a] = 0.5 + 1.0 * g[a] + (large ? 0.0 : 0.1 * (r.uniform() - 0.5));
        v[a] = 0.5 * (r.uniform() - 0.5);
      }
      Spin<D> w;
      for (int a = 0; a < w.size(); ++a) w[a] = 0.5 * (r.uniform() - 0.5);
      const Real mass = D == 2 ? radius * radius : radius * radius * radius;
      sim.add_particle(x, v, radius, mass, (D == 2 ? 0.5 : 0.4) * mass * radius * radius, w);
    }
    sim.set_wall_speed(0.1);
    return sim;
  };
  if (dt == 0) dt = 0.3 * build(1.0).time_step_bound().dt_max;
  return build(dt);
}

template <int D>
std::string state_of(const Simulation<D>& sim) {
  std::ostringstream out;
  sim.save_state(out);
  return out.str();
}

// Everything a snapshot holds, as text with every bit of every number.
std::string snapshot_text(const forcenet::topology::ContactNetwork& net) {
  std::ostringstream out;
  out.precision(17);
  out << std::hexfloat;
  for (std::size_t k = 0; k < net.contact_count(); ++k)
    out << net.contact_i(k) << ' ' << net.contact_j(k) << ' ' << net.force(k) << ' ' << net.normal_force(k)
        << ' ' << net.tangential_force(k) << '\n';
  for (std::size_t k = 0; k < net.wall_contact_count(); ++k)
    out << net.wall_contact_particle(k) << " w" << static_cast<int>(net.wall_contact_wall(k)) << ' '
        << net.wall_contact_force(k) << ' ' << net.wall_contact_normal(k) << ' ' << net.wall_contact_tangential(k)
        << '\n';
  return out.str();
}

// The run on `threads` threads: the state and the snapshot after each of
// `chunks` runs of `steps` steps.
template <int D>
std::vector<std::string> trajectory(const Case& c, unsigned threads, int chunks, std::uint64_t steps,
                                    std::size_t* contacts = nullptr, std::size_t* walls = nullptr) {
  auto sim = make_scene<D>(c, threads);
  std::vector<std::string> out;
  for (int k = 0; k < chunks; ++k) {
    sim.run(steps);
    const auto net = sim.snapshot();
    out.push_back(state_of(sim));
    out.push_back(snapshot_text(net));
    if (contacts) *contacts = net.contact_count();
    if (walls) *walls = net.wall_contact_count();
  }
  return out;
}

template <int D>
void expect_same_on_every_thread_count(const Case& c) {
  SCOPED_TRACE(name_of(c));
  std::size_t contacts = 0, walls = 0;
  const auto one = trajectory<D>(c, 1, 4, 150, &contacts, &walls);
  // The scene does what the test needs: contacts (between particles and with walls).
  EXPECT_GT(contacts, 40u);
  EXPECT_GT(walls, 4u);
  std::printf("%s: %zu contacts, %zu wall contacts at the end\n", name_of(c).c_str(), contacts, walls);
  for (unsigned threads : {2u, 3u}) {
    const auto many = trajectory<D>(c, threads, 4, 150);
    ASSERT_EQ(many.size(), one.size());
    for (std::size_t k = 0; k < one.size(); ++k)
      EXPECT_TRUE(many[k] == one[k]) << threads << " threads: " << (k % 2 ? "snapshot" : "state") << " after chunk "
                                     << k / 2 + 1 << " differs from one thread";
  }
}

std::vector<Case> all_cases() {
  std::vector<Case> cases;
  for (int dim : {2, 3})
    for (NormalLaw law : {NormalLaw::Hertz, NormalLaw::Linear})
      for (bool friction : {true, false})
        for (IntegratorKind kind : {IntegratorKind::Verlet, IntegratorKind::Gear})
          cases.push_back({dim, law, friction, kind, ZeroForceRule::Attractive, true});
  cases.push_back({2, NormalLaw::Hertz, true, IntegratorKind::Verlet, ZeroForceRule::Literal, true});
  cases.push_back({2, NormalLaw::Hertz, true, IntegratorKind::Verlet, ZeroForceRule::Attractive, false});
  cases.push_back({3, NormalLaw::Linear, true, IntegratorKind::Gear, ZeroForceRule::Literal, false});
  return cases;
}

class ThreadCount : public ::testing::TestWithParam<Case> {};

TEST_P(ThreadCount, TwoAndThreeThreadsGiveTheBitsOfOne) {
  const Case& c = GetParam();
  if (c.dim == 2) expect_same_on_every_thread_count<2>(c);
  else expect_same_on_every_thread_count<3>(c);
}

INSTANTIATE_TEST_SUITE_P(Threads, ThreadCount, ::testing::ValuesIn(all_cases()),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           std::string n = name_of(info.param);
                           for (char& ch : n)
                             if (ch == '-' || ch == '.') ch = '_';
                           return n;
                         });

// A checkpoint written by a two-thread run resumes on one thread (and the
// other way round) with the bits of the run never stopped.
template <int D>
void expect_resume_across_thread_counts(unsigned before, unsigned after) {
  const Case c{D, NormalLaw::Hertz, true, IntegratorKind::Verlet, ZeroForceRule::Attractive, true};
  auto whole = make_scene<D>(c, before);
  whole.run(500);
  auto first = make_scene<D>(c, before);
  first.run(200);
  std::stringstream checkpoint;
  first.save_state(checkpoint);
  auto second = make_scene<D>(c, after);
  second.load_state(checkpoint);
  second.run(300);
  EXPECT_TRUE(state_of(second) == state_of(whole)) << before << " -> " << after << " threads";
  EXPECT_TRUE(snapshot_text(second.snapshot()) == snapshot_text(whole.snapshot())) << before << " -> " << after;
}

TEST(ThreadsCheckpoint, TwoThreadsResumeOnOne2D) { expect_resume_across_thread_counts<2>(2, 1); }
TEST(ThreadsCheckpoint, TwoThreadsResumeOnOne3D) { expect_resume_across_thread_counts<3>(2, 1); }
TEST(ThreadsCheckpoint, OneThreadResumesOnTwo2D) { expect_resume_across_thread_counts<2>(1, 2); }

// A copy (as snapshot() and the protocol make) keeps stepping on its threads.
TEST(ThreadsCheckpoint, CopiesRunOnTheirThreads) {
  const Case c{2, NormalLaw::Hertz, true, IntegratorKind::Gear, ZeroForceRule::Attractive, true};
  auto a = make_scene<2>(c, 2);
  a.run(100);
  Simulation<2> b = a;
  a.run(100);
  b.run(100);
  EXPECT_TRUE(state_of(a) == state_of(b));
  EXPECT_EQ(b.options().threads, 2u);
}

TEST(ThreadsOptions, CountOutsideTheRangeIsRefused) {
  for (unsigned bad : {0u, kMaxThreads + 1}) {
    SimulationOptions o = options(model(NormalLaw::Hertz, 1.0, 0.1), 0.01);
    o.threads = bad;
    try {
      Simulation<2> sim(o, {0, 0, 0}, {1, 1, 0});
      FAIL() << "threads = " << bad << " was accepted";
    } catch (const forcenet::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("threads = " + std::to_string(bad)), std::string::npos) << e.what();
    }
  }
}


// A run that stops with an error (here an overlap beyond a low limit, found
// by a health check inside the threaded loop) stops at the same step with the
// same message on two threads as on one.
TEST(ThreadsErrors, BlowUpIsTheSameOnTwoThreads) {
  const Case c{2, NormalLaw::Hertz, true, IntegratorKind::Verlet, ZeroForceRule::Attractive, true};
  std::string message[2];
  for (unsigned t = 1; t <= 2; ++t) {
    auto sim = make_scene<2>(c, t);
    auto o = sim.options();
    ASSERT_EQ(o.threads, t);
    // The same scene with a tight overlap limit: rebuild it with that option.
    o.max_overlap_fraction = 0.02;
    o.initial_overlap_tolerance = 0.01;
    Simulation<2> tight(o, {0, 0, 0}, {sim.box_hi()[0], sim.box_hi()[1], 0});
    for (std::size_t p = 0; p < sim.size(); ++p)
      tight.add_particle(sim.position(p), sim.velocity(p), sim.radius(p), sim.mass(p),
                         0.5 * sim.mass(p) * sim.radius(p) * sim.radius(p), sim.spin(p));
    tight.set_wall_speed(0.1);
    try {
      tight.run(2000);
      ADD_FAILURE() << t << " threads: no error";
    } catch (const forcenet::Error& e) {
      message[t - 1] = e.what();
    }
  }
  EXPECT_NE(message[0].find("overlap"), std::string::npos) << message[0];
  EXPECT_EQ(message[0], message[1]);
}

}  // namespace
