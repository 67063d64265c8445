// Randomized input validation of the DEM (issue 6, item 6). Thousands of
// parameter sets, drawn with fixed seeds from a mix of valid and invalid
// values; each set corrupts at most a few parameters, and the test knows
// which. Every invalid set must be refused with an InputError whose message
// names the offending parameter, before a single step runs; every valid set
// must construct, run a few steps and keep a finite state. Any other
// exception fails the test.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include "forcenet/dem/packing.hpp"
#include "forcenet/dem/protocol.hpp"
#include "forcenet/dem/simulation.hpp"
#include "forcenet/error.hpp"

using namespace forcenet::dem;

namespace {

constexpr Real kNaN = std::numeric_limits<Real>::quiet_NaN();
constexpr Real kInf = std::numeric_limits<Real>::infinity();

// Picks one of the values with the generator.
template <class T>
T pick(SplitMix64& rng, std::initializer_list<T> values) {
  return *(values.begin() + rng.below(values.size()));
}

// What a trial corrupted and the words the error must contain (any one of
// the listed alternatives when several parameters are corrupted).
struct Expectation {
  std::vector<std::string> keys;  // empty: valid
  void add(const std::string& key) { keys.push_back(key); }
  bool valid() const { return keys.empty(); }
};

::testing::AssertionResult names_one_of(const std::string& message, const Expectation& want) {
  if (message.find('\n') != std::string::npos)
    return ::testing::AssertionFailure() << "the message is not one line: " << message;
  for (const auto& key : want.keys)
    if (message.find(key) != std::string::npos) return ::testing::AssertionSuccess();
  auto f = ::testing::AssertionFailure() << "the message '" << message << "' names none of:";
  for (const auto& key : want.keys) f << " '" << key << "'";
  return f;
}

struct Tally {
  int valid = 0, invalid = 0;
};

// One trial: attempt() must succeed exactly when want is valid, and otherwise
// throw InputError with one line naming one of want's keys.
template <class F>
void judge(const Expectation& want, Tally& t, F&& attempt) {
  try {
    attempt();
    EXPECT_TRUE(want.valid()) << "accepted an invalid set; expected an error naming '" << want.keys.front() << "'";
    ++t.valid;
  } catch (const forcenet::InputError& e) {
    EXPECT_FALSE(want.valid()) << "refused a valid set: " << e.what();
    if (!want.valid()) EXPECT_TRUE(names_one_of(e.what(), want));
    if (std::getenv("FORCENET_DEM_VALIDATION_VERBOSE")) std::printf("%s\n", e.what());
    ++t.invalid;
  }
}

// Enough trials of both kinds ran, and how many (on stdout).
void expect_both_kinds(const Tally& t, int min_valid, int min_invalid, const char* what) {
  EXPECT_GT(t.valid, min_valid);
  EXPECT_GT(t.invalid, min_invalid);
  std::printf("%s: %d valid sets ran, %d invalid sets refused\n", what, t.valid, t.invalid);
}

// --- Simulation<D>: model, options, box, particles -------------------------------

template <int D>
struct Scene {
  SimulationOptions options;
  std::array<Real, 3> lo{0, 0, 0}, hi{0, 0, 0};
  struct Particle {
    Vec<D> x, v;
    Real r, m, inertia;
  };
  std::vector<Particle> particles;
};

// A valid scene: n particles on a grid with gaps, inside all walls, slow
// random velocities, a model of either law with or without friction.
template <int D>
Scene<D> valid_scene(SplitMix64& rng) {
  Scene<D> s;
  auto& m = s.options.model;
  m.law = rng.below(2) ? NormalLaw::Hertz : NormalLaw::Linear;
  m.k_n = m.law == NormalLaw::Hertz ? pick(rng, {845.56, 100.0, 5000.0}) : pick(rng, {9.8696, 1.0, 200.0});
  m.gamma_n = pick(rng, {0.0, 0.5, 1.13, 139.0});
  m.mu = pick(rng, {0.0, 0.0, 0.5, 1.0});
  m.k_t = 6.0 / 7.0 * m.k_n;
  m.gamma_t = m.gamma_n;
  m.rule = rng.below(4) == 0 ? ZeroForceRule::Literal : ZeroForceRule::Attractive;
  s.options.integrator = rng.below(2) ? IntegratorKind::Verlet : IntegratorKind::Gear;
  s.options.walls = rng.below(4) == 0 ? static_cast<unsigned>(rng.below(64)) : kAllWalls;
  s.options.dt = 1e-4;  // replaced by a fraction of the bound below
  const int side = 2 + static_cast<int>(rng.below(3));  // 2..4 sites per axis
  const Real spacing = 1.5;
  for (int a = 0; a < D; ++a) s.hi[static_cast<std::size_t>(a)] = side * spacing;
  int sites = 1;
  for (int a = 0; a < D; ++a) sites *= side;
  for (int k = 0; k < sites; ++k) {
    if (rng.below(5) == 0 && !s.particles.empty()) continue;  // some sites empty
    typename Scene<D>::Particle p;
    int rest = k;
    for (int a = 0; a < D; ++a) {
      p.x[a] = (rest % side + 0.5) * spacing + 0.1 * (rng.uniform() - 0.5);
      rest /= side;
    }
    for (int a = 0; a < D; ++a) p.v[a] = 1e-3 * (2 * rng.uniform() - 1);
    p.r = 0.4 + 0.2 * rng.uniform();
    p.m = 0.5 + rng.uniform();
    p.inertia = (D == 2 ? 0.5 : 0.4) * p.m * p.r * p.r;
    s.particles.push_back(p);
  }
  return s;
}

// Builds the scene, adds the particles and runs a few steps; InputError escapes.
template <int D>
void build_and_run(const Scene<D>& s, std::uint64_t steps) {
  Simulation<D> sim(s.options, s.lo, s.hi);
  for (const auto& p : s.particles) sim.add_particle(p.x, p.v, p.r, p.m, p.inertia);
  sim.run(steps);
  EXPECT_TRUE(std::isfinite(sim.kinetic_energy()));
  EXPECT_TRUE(std::isfinite(sim.potential_energy()));
  for (std::size_t p = 0; p < sim.size(); ++p) EXPECT_TRUE(sim.position(p).allFinite());
}

// The dt bound of a valid scene, from a simulation built with a tiny dt.
template <int D>
Real bound_of(const Scene<D>& s) {
  Simulation<D> sim(s.options, s.lo, s.hi);
  for (const auto& p : s.particles) sim.add_particle(p.x, p.v, p.r, p.m, p.inertia);
  return sim.time_step_bound().dt_max;
}

// Corrupts one aspect of a valid scene and says what the error must name.
template <int D>
void corrupt(Scene<D>& s, SplitMix64& rng, Expectation& want, Real bound) {
  auto& o = s.options;
  auto& m = o.model;
  const Real bad = pick(rng, {-1.0, 0.0, -0.3, kNaN, kInf, -kInf});
  const bool none = s.particles.empty();  // an earlier corruption removed them all
  const auto who = none ? 0 : rng.below(s.particles.size());
  const std::string particle = "particle " + std::to_string(who) + ": ";
  auto choice = rng.below(17);
  if (none && choice >= 6 && choice <= 12) choice = 0;  // the particle cases need a particle
  switch (choice) {
    case 0:
      m.k_n = bad;
      want.add("k_n");
      break;
    case 1:
      m.gamma_n = pick(rng, {-1.0, kNaN, kInf});
      want.add("gamma_n");
      break;
    case 2:
      m.mu = pick(rng, {-0.1, -1.0, kNaN, kInf});
      want.add("mu");
      break;
    case 3:
      m.k_t = pick(rng, {-1.0, kNaN, kInf});
      want.add("k_t");
      break;
    case 4:
      o.dt = pick(rng, {0.0, -0.01, -1.0, kNaN, kInf});
      want.add("dt");
      break;
    case 5:  // above the stability bound, by a factor 1.01 .. 100
      o.dt = bound * (1.01 + 99 * rng.uniform() * rng.uniform());
      want.add("stability bound");
      break;
    case 6:
      s.particles[who].r = bad;
      want.add(particle + "radius");
      break;
    case 7:
      s.particles[who].m = bad;
      want.add(particle + "mass");
      break;
    case 8:
      s.particles[who].inertia = bad;
      want.add(particle + "moment of inertia");
      break;
    case 9:
      s.particles[who].v[static_cast<int>(rng.below(D))] = pick(rng, {kNaN, kInf, -kInf});
      want.add(particle + "velocity");
      break;
    case 10:
      s.particles[who].x[static_cast<int>(rng.below(D))] = pick(rng, {kNaN, kInf, -kInf});
      want.add(particle + "position");
      break;
    case 11: {  // a second particle on top of another (more than 1 % of the contact distance)
      auto copy = s.particles[who];
      for (int a = 0; a < D; ++a) copy.x[a] += 0.05 * (rng.uniform() - 0.5);
      s.particles.push_back(copy);
      want.add("overlap by");
      break;
    }
    case 12: {  // a particle outside or crossing an enabled wall
      o.walls = kAllWalls;
      const int axis = static_cast<int>(rng.below(D));
      auto& p = s.particles[who];
      if (rng.below(2)) {
        p.x[axis] = s.lo[static_cast<std::size_t>(axis)] - 0.1 - rng.uniform();
        want.add("outside the box");
      } else {
        p.x[axis] = s.hi[static_cast<std::size_t>(axis)] - 0.5 * p.r;  // overlap r / 2 = 25 % of the diameter
        want.add("crosses the wall");
        want.add("overlap by");  // it may also reach into a neighbour
      }
      break;
    }
    case 13: {
      const auto a = static_cast<std::size_t>(rng.below(D));
      if (rng.below(2)) s.hi[a] = s.lo[a] - rng.uniform();
      else s.lo[a] = pick(rng, {kNaN, -kInf});
      want.add("box: axis");
      break;
    }
    case 14:
      o.skin = pick(rng, {0.0, -0.3, kNaN, kInf});
      want.add("skin");
      break;
    case 15:
      s.particles.clear();
      want.add("no particles");
      break;
    default:
      o.max_overlap_fraction = pick(rng, {0.0, 1.0, 1.5, kNaN});
      want.add("max_overlap_fraction");
      break;
  }
}

template <int D>
Tally simulation_trials(std::uint64_t seed, int trials) {
  Tally t;
  SplitMix64 rng(seed);
  for (int trial = 0; trial < trials; ++trial) {
    Scene<D> s = valid_scene<D>(rng);
    const Real bound = bound_of(s);
    // Valid sets run at 5 % .. 95 % of the bound; Gear is unstable well below
    // it in dense states, but a few steps of a dilute scene are fine.
    s.options.dt = bound * (0.05 + 0.9 * rng.uniform());
    Expectation want;
    const int corruptions = rng.below(3) == 0 ? 0 : 1 + static_cast<int>(rng.below(3) == 0);
    for (int c = 0; c < corruptions; ++c) corrupt(s, rng, want, bound);
    SCOPED_TRACE("seed " + std::to_string(seed) + " trial " + std::to_string(trial));
    judge(want, t, [&] {
      build_and_run(s, 1 + rng.below(8));
    });
    if (::testing::Test::HasFailure()) break;  // one report, not thousands
  }
  return t;
}

TEST(DemValidationRandom, Simulation2D) {
  const Tally t = simulation_trials<2>(20261212, 3000);
  expect_both_kinds(t, 500, 1500, "2D");
}

TEST(DemValidationRandom, Simulation3D) {
  const Tally t = simulation_trials<3>(777, 1500);
  expect_both_kinds(t, 250, 750, "3D");
}

// --- make_grid_packing ----------------------------------------------------------------

TEST(DemValidationRandom, PackingSpecs) {
  SplitMix64 rng(42);
  Tally t;
  for (int trial = 0; trial < 2000; ++trial) {
    PackingSpec s;
    s.dim = 2 + static_cast<int>(rng.below(2));
    s.count = 1 + rng.below(60);
    s.box_side = pick(rng, {0.0, 5.0, 25.0});
    s.initial_speed = pick(rng, {0.0, 1e-4});
    s.seed = rng.next();
    Expectation want;
    if (rng.below(3) != 0) {
      switch (rng.below(7)) {
        case 0:
          s.dim = pick(rng, {0, 1, 4, -2});
          want.add("dimension");
          break;
        case 1:
          s.count = pick<std::size_t>(rng, {0, kMaxPackingCount + 1, std::size_t{1} << 40});
          want.add("count");
          break;
        case 2:
          s.size_ratio = pick(rng, {0.99, 0.0, -1.4, kNaN, kInf});
          want.add("size ratio");
          break;
        case 3:
          s.small_per_large = pick(rng, {-1.0, kNaN, kInf});
          want.add("number ratio");
          break;
        case 4:
          s.box_side = pick(rng, {-1.0, -50.0, kNaN, kInf});
          want.add("box side");
          break;
        case 5:
          s.grid_gap = pick(rng, {-0.01, kNaN, kInf});
          want.add("grid gap");
          break;
        default:
          s.initial_speed = pick(rng, {-1e-4, kNaN, kInf});
          want.add("initial speed");
          break;
      }
    }
    SCOPED_TRACE("trial " + std::to_string(trial));
    judge(want, t, [&] {
      const Packing p = make_grid_packing(s);
      ASSERT_EQ(p.size(), s.count);
      for (std::size_t i = 0; i < p.size(); ++i) {
        EXPECT_GT(p.radius[i], 0);
        EXPECT_TRUE(std::isfinite(p.mass[i]) && p.mass[i] > 0);
      }
    });
    if (HasFailure()) break;
  }
  expect_both_kinds(t, 400, 1000, "packing specs");
}

// --- make_contact_model ------------------------------------------------------------------

TEST(DemValidationRandom, ModelSpecs) {
  // Calibrating gamma_n solves collisions (milliseconds), so fewer trials;
  // valid restitutions are 1 (no calibration) or one of two calibrated values.
  SplitMix64 rng(5);
  const Units units[2] = {make_units(MaterialParameters{}, NormalLaw::Linear),
                          make_units(MaterialParameters{}, NormalLaw::Hertz)};
  Tally t;
  for (int trial = 0; trial < 400; ++trial) {
    ModelSpec s;
    const int law = static_cast<int>(rng.below(2));
    s.law = law ? NormalLaw::Hertz : NormalLaw::Linear;
    s.restitution = rng.below(8) == 0 ? 0.5 : 1.0;
    s.mu = pick(rng, {0.0, 0.5});
    Expectation want;
    switch (rng.below(7)) {
      case 0:
        s.restitution = pick(rng, {0.0, -0.5, 1.0000001, 2.0, kNaN, kInf});
        want.add("restitution");
        break;
      case 1:
        s.mu = pick(rng, {-1.0, -1e-9, kNaN, kInf});
        want.add("mu");
        break;
      case 2:
        s.calibration_speed = pick(rng, {0.0, -1.0, kNaN, kInf});
        want.add("calibration speed");
        break;
      case 3:
        s.kt_over_kn = pick(rng, {-1.0, kNaN, kInf});
        want.add("k_t/k_n");
        break;
      case 4:
        s.gammat_over_gamman = pick(rng, {-1.0, kNaN, kInf});
        want.add("gamma_t/gamma_n");
        break;
      case 5:
        s.rule = ZeroForceRule::None;
        want.add("zero-force rule");
        break;
      default:
        break;
    }
    SCOPED_TRACE("trial " + std::to_string(trial));
    judge(want, t, [&] {
      const ContactModel m = make_contact_model(s, units[law]);
      EXPECT_TRUE(std::isfinite(m.gamma_n) && m.gamma_n >= 0);
    });
    if (HasFailure()) break;
  }
  expect_both_kinds(t, 30, 250, "model specs");
}

// --- CompressionProtocol ------------------------------------------------------------------

TEST(DemValidationRandom, ProtocolOptions) {
  // A 40-disk packing; the options are corrupted one at a time. Valid sets
  // build the protocol (which runs every start-up check) and a few steps.
  PackingSpec ps;
  ps.count = 40;
  ps.box_side = 0;
  ps.initial_speed = 1e-4;
  const Packing packing = make_grid_packing(ps);
  SimulationOptions so;
  so.model.law = NormalLaw::Hertz;
  so.model.k_n = 845.56;
  so.model.gamma_n = 139;
  so.model.k_t = 724.8;
  so.model.gamma_t = 139;
  so.model.mu = 0.5;
  so.integrator = IntegratorKind::Verlet;
  so.dt = 0.02;
  SplitMix64 rng(9);
  Tally t;
  for (int trial = 0; trial < 1500; ++trial) {
    ProtocolOptions o;
    o.wall_speed = 4.8e-4;
    o.relax_window = 1000;
    o.rho_max = 0.85;
    Packing p = packing;
    SimulationOptions sim = so;
    Expectation want;
    switch (rng.below(14)) {
      case 0:
        o.delta_rho = pick(rng, {0.0, -0.02, 1.0, kNaN});
        want.add("delta_rho");
        break;
      case 1:
        o.rho_max = pick(rng, {0.0, 1.0, 1.2, -0.5, kNaN});
        want.add("rho_max");
        break;
      case 2:  // targets out of order: rho_max at or below the start
        o.rho_max = pick(rng, {0.1, 0.3, 0.35});  // the grid starts at 0.42
        want.add("rho_max");
        break;
      case 3:
        o.wall_speed = pick(rng, {0.0, -1e-4, kNaN, kInf});
        want.add("wall speed");
        break;
      case 4:
        o.relax_window = 0;
        want.add("relax_window");
        break;
      case 5:
        o.ke_sample_interval = pick<std::uint32_t>(rng, {0, 1001, 5000});
        want.add("ke_sample_interval");
        break;
      case 6:
        o.ke_fluctuation = pick(rng, {0.0, -0.1, kNaN, kInf});
        want.add("ke_fluctuation");
        break;
      case 7:
        o.ke_floor = pick(rng, {-1e-24, kNaN, kInf});
        want.add("ke_floor");
        break;
      case 8:
        o.max_relax_windows = 0;
        want.add("max_relax_windows");
        break;
      case 9:
        o.mean_force_cap = pick(rng, {0.0, -1.0, kNaN});
        want.add("mean_force_cap");
        break;
      case 10:  // inconsistent packing arrays
        if (rng.below(2)) p.mass.pop_back();
        else p.velocity.push_back({0, 0, 0});
        want.add("packing:");
        break;
      case 11:
        sim.dt = pick(rng, {0.05, 0.1, 1.0});
        want.add("stability bound");
        break;
      case 12:
        p.dim = 3;
        want.add("dimension");
        break;
      default:
        break;
    }
    SCOPED_TRACE("trial " + std::to_string(trial));
    judge(want, t, [&] {
      CompressionProtocol<2> proto(sim, p, o);
      // Refusals come from the constructor's checks, not from the steps.
      ASSERT_TRUE(want.valid()) << "accepted; expected an error naming '" << want.keys.front() << "'";
      proto.simulation().run(3);
      EXPECT_TRUE(std::isfinite(proto.simulation().kinetic_energy()));
    });
    if (HasFailure()) break;
  }
  expect_both_kinds(t, 50, 1200, "protocol options");
}

// --- messages of the brief's examples, and the preset time steps ---------------------------

TEST(DemValidation, MessagesNameParameterValueAndRule) {
  SimulationOptions o;
  o.model.law = NormalLaw::Linear;
  o.model.k_n = 9.8696;
  o.dt = 0.01;
  Simulation<2> sim(o, {0, 0, 0}, {10, 10, 0});
  for (int k = 0; k < 17; ++k) sim.add_particle(Vec<2>(0.6 + 0.55 * k, 1), Vec<2>(0, 0), 0.25, 1, 0.03);
  try {
    sim.add_particle(Vec<2>(5, 5), Vec<2>(0, 0), -0.3, 1, 0.1);
    FAIL();
  } catch (const forcenet::InputError& e) {
    EXPECT_STREQ(e.what(), "particle 17: radius -0.3 must be finite and > 0");
  }
  o.dt = 0.5;
  Simulation<2> fast(o, {0, 0, 0}, {10, 10, 0});
  fast.add_particle(Vec<2>(2, 2), Vec<2>(0, 0), 0.5, 1, 0.125);
  fast.add_particle(Vec<2>(4, 2), Vec<2>(0, 0), 0.5, 1, 0.125);
  try {
    fast.run(1);
    FAIL();
  } catch (const forcenet::InputError& e) {
    // k_n = 9.8696, reduced mass 1/2: 1 / omega = sqrt(0.5 / 9.8696) = 0.2251.
    EXPECT_EQ(std::string(e.what()).rfind("dt = 0.5 tau_c is above the stability bound 0.2251 tau_c of this contact model (", 0),
              0u)
        << e.what();
  }
  EXPECT_EQ(fast.step_count(), 0u);
}

TEST(DemValidation, PresetTimeStepsPassWithMargin) {
  // The paper's dt at both sizes of every preset: at most 80 % of the bound.
  for (const char* name : {"2d-hertz", "2d-linear", "3d-hertz"})
    for (const char* size : {"small", "paper"}) {
      const Preset p = make_preset(name, size, 1);
      SimulationOptions so;
      so.model = make_contact_model(p.model, make_units(MaterialParameters{}, p.law));
      so.integrator = p.integrator;
      so.dt = p.dt;
      const Packing packing = make_grid_packing(p.packing);
      TimeStepBound b;
      if (p.dim == 2) b = CompressionProtocol<2>(so, packing, p.protocol).simulation().time_step_bound();
      else b = CompressionProtocol<3>(so, packing, p.protocol).simulation().time_step_bound();
      EXPECT_LT(p.dt, 0.8 * b.dt_max) << name << " " << size;
      std::printf("%s %s: dt = %g, bound %.4g (%.0f %%); %s\n", name, size, p.dt, b.dt_max, 100 * p.dt / b.dt_max,
                  b.reason.c_str());
      // With the damping cap off, the damping bound of the Hertz presets is below the paper's dt.
      SimulationOptions uncapped = so;
      uncapped.damping_limit = 0;
      TimeStepBound u;
      if (p.dim == 2) {
        Simulation<2> sim(uncapped, packing.lo, packing.hi);
        for (std::size_t i = 0; i < packing.size(); ++i)
          sim.add_particle(Vec<2>(packing.position[i][0], packing.position[i][1]), Vec<2>::Zero(), packing.radius[i],
                           packing.mass[i], packing.inertia[i]);
        u = sim.time_step_bound();
      } else {
        Simulation<3> sim(uncapped, packing.lo, packing.hi);
        for (std::size_t i = 0; i < packing.size(); ++i)
          sim.add_particle(Vec<3>(packing.position[i][0], packing.position[i][1], packing.position[i][2]),
                           Vec<3>::Zero(), packing.radius[i], packing.mass[i], packing.inertia[i]);
        u = sim.time_step_bound();
      }
      std::printf("    damping_limit = 0: bound %.4g\n", u.dt_max);
      EXPECT_LE(u.dt_max, b.dt_max);
    }
}

TEST(DemValidation, OverlapNamesTheWorstPair) {
  SimulationOptions o;
  o.model.law = NormalLaw::Hertz;
  o.model.k_n = 845.56;
  o.dt = 0.001;
  Simulation<2> sim(o, {0, 0, 0}, {10, 10, 0});
  sim.add_particle(Vec<2>(2, 2), Vec<2>(0, 0), 0.5, 1, 0.125);
  sim.add_particle(Vec<2>(2.995, 2), Vec<2>(0, 0), 0.5, 1, 0.125);  // 0.5 % of 1: tolerated
  sim.add_particle(Vec<2>(6, 6), Vec<2>(0, 0), 0.5, 1, 0.125);
  sim.add_particle(Vec<2>(6.9, 6), Vec<2>(0, 0), 0.5, 1, 0.125);  // 10 %
  sim.add_particle(Vec<2>(6, 7.95), Vec<2>(0, 0), 0.5, 1, 0.125);  // apart from all
  try {
    sim.validate_initial_state();
    FAIL();
  } catch (const forcenet::InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("particles 2 and 3 overlap by 0.1 = 0.1 of their contact distance 1", 0), 0u)
        << e.what();
  }
  // A larger tolerance accepts the same start.
  o.initial_overlap_tolerance = 0.15;
  Simulation<2> loose(o, {0, 0, 0}, {10, 10, 0});
  loose.add_particle(Vec<2>(6, 6), Vec<2>(0, 0), 0.5, 1, 0.125);
  loose.add_particle(Vec<2>(6.9, 6), Vec<2>(0, 0), 0.5, 1, 0.125);
  EXPECT_NO_THROW(loose.run(10));
}

}  // namespace
