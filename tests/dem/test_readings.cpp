// The readings of the contact law through whole simulations (docs/dem.md,
// "Readings of the contact law"): the wall law of its own (plexiglass), the
// slip velocity at a wall, and the checkpoint's refusal of another reading.
// The kernels' hand-worked cases are in test_pair_kernel.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <string>

#include "dem_test_support.hpp"
#include "forcenet/dem/run_setup.hpp"
#include "forcenet/dem/units.hpp"
#include "forcenet/error.hpp"

using namespace demtest;

namespace {

constexpr unsigned kFloor = 1u << 2;  // the y- wall only

// The particle-wall constant against the pair's: 2^(1 + beta) / (1 + eps),
// eps = (1 - sigma_w^2) Y / ((1 - sigma^2) Y_w), for the paper's hydrogel
// (Y = 23.45 kPa, sigma = 0.5) on PMMA (3.0 GPa, 0.37).
TEST(WallMaterial, PlexiglassConstantsFromTheEffectiveModulus) {
  const WallMaterial w = plexiglass();
  EXPECT_EQ(w.name, "plexiglass");
  EXPECT_EQ(parse_wall_material("plexiglass").young_modulus, 3.0e9);
  EXPECT_THROW(parse_wall_material("steel"), forcenet::InputError);
  const Real eps = (1 - 0.37 * 0.37) * 23.45e3 / ((1 - 0.25) * 3.0e9);
  EXPECT_NEAR(eps, 8.995e-6, 1e-9);
  for (const auto law : {NormalLaw::Hertz, NormalLaw::Linear}) {
    SCOPED_TRACE(law_name(law));
    ModelSpec spec;
    spec.law = law;
    const Units u = make_units(MaterialParameters{}, law);
    const ContactModel pair = make_contact_model(spec, u);
    const ContactModel wall = make_wall_contact_model(spec, u, MaterialParameters{}, w);
    const Real expected = (law == NormalLaw::Hertz ? std::pow(2.0, 1.5) : 2.0) / (1 + eps);
    EXPECT_NEAR(wall.k_n / pair.k_n, expected, 1e-12 * expected);
    EXPECT_DOUBLE_EQ(wall.k_t, spec.kt_over_kn * wall.k_n);
    EXPECT_DOUBLE_EQ(wall.gamma_t, spec.gammat_over_gamman * wall.gamma_n);
    EXPECT_EQ(wall.mu, pair.mu);
    EXPECT_EQ(wall.law, law);
    // gamma_n: restitution e = 0.5 for a mean particle (reduced mass 1) on the wall at v0.
    const CollisionResult c = solve_collision(law, spec.rule, wall.k_n, wall.gamma_n, 1.0, u.v0);
    EXPECT_NEAR(c.restitution, 0.5, 1e-6);
  }
  WallMaterial bad = w;
  bad.young_modulus = -1;
  ModelSpec spec;
  EXPECT_THROW(make_wall_contact_model(spec, make_units(MaterialParameters{}, NormalLaw::Hertz), MaterialParameters{},
                                       bad),
               forcenet::InputError);
}

// A Hertz disk (radius 0.5, mass 1) settled on a floor of its own, stiffer
// law: the static overlap is (m g / k_wall)^(2/3), not (m g / k_n)^(2/3).
TEST(WallMaterial, DiskAtRestOnAStifferWall) {
  const Real k = 800, k_wall = 800 * std::pow(2.0, 1.5), g = 0.05;
  auto o = options(model(NormalLaw::Hertz, k, 40.0), 0.005, IntegratorKind::Verlet, kFloor);
  o.wall_model = model(NormalLaw::Hertz, k_wall, 60.0);
  o.gravity = {0, -g, 0};
  Simulation<2> sim(o, {-5, 0, 0}, {5, 10, 0});
  sim.add_particle(Vec<2>(0, 0.5), Vec<2>(0, 0), 0.5, 1.0, 0.125);
  sim.run(100000);
  EXPECT_LT(sim.kinetic_energy(), 1e-25);
  const Real overlap = 0.5 - sim.position(0)[1];
  EXPECT_NEAR(overlap / std::pow(g / k_wall, 2.0 / 3.0), 1.0, 1e-9);
  // The elastic energy is the wall's: 2/5 k_wall x^(5/2).
  EXPECT_NEAR(sim.potential_energy() / (0.4 * k_wall * std::pow(overlap, 2.5)), 1.0, 1e-9);
}

TEST(WallMaterial, WallLawMustShareTheCompiledLawAndRule) {
  auto o = options(model(NormalLaw::Hertz, 800, 40.0), 0.005, IntegratorKind::Verlet, kFloor);
  o.wall_model = model(NormalLaw::Linear, 800, 40.0);
  EXPECT_THROW(Simulation<2>(o, {-5, 0, 0}, {5, 10, 0}), forcenet::InputError);
  o.wall_model = model(NormalLaw::Hertz, 800, 40.0);
  o.wall_model->rule = ZeroForceRule::Literal;
  EXPECT_THROW(Simulation<2>(o, {-5, 0, 0}, {5, 10, 0}), forcenet::InputError);
  o.wall_model = model(NormalLaw::Hertz, -1, 40.0);
  try {
    Simulation<2> sim(o, {-5, 0, 0}, {5, 10, 0});
    ADD_FAILURE() << "a negative wall k_n was accepted";
  } catch (const forcenet::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("wall contact model: k_n"), std::string::npos) << e.what();
  }
}

// A disk spinning in place on the floor (gravity holds it on the wall, no
// translation): under the full slip velocity the contact point slides at
// r w and friction brakes the spin; under the translational one the slip is
// v = 0, no tangential force acts, and the spin stays exactly w.
// NOTE: the walls' half needs dem/src/wall_contacts.hpp to subtract
// law.slip_spin(ri * spin[i], n) (ContactLaw) instead of spin_cross(...):
// the line the lead changes at the merge with the wall rewrite.
TEST(SlipVelocity, TranslationalReadingAtAWall) {
  const Real k = 800, g = 0.05;
  for (const auto slip : {SlipVelocity::Full, SlipVelocity::Translational}) {
    SCOPED_TRACE(slip_velocity_name(slip));
    auto m = model(NormalLaw::Hertz, k, 40.0, 0.5, 40.0);
    m.slip = slip;
    auto o = options(m, 0.005, IntegratorKind::Verlet, kFloor);
    o.gravity = {0, -g, 0};
    Simulation<2> sim(o, {-5, 0, 0}, {5, 10, 0});
    sim.add_particle(Vec<2>(0, 0.5 - std::pow(g / k, 2.0 / 3.0)), Vec<2>(0, 0), 0.5, 1.0, 0.125, Spin<2>(0.1));
    sim.run(200);
    if (slip == SlipVelocity::Full) {
      EXPECT_LT(sim.spin(0)[0], 0.099);
      EXPECT_GT(std::abs(sim.velocity(0)[0]), 1e-6);
    } else {
      EXPECT_EQ(sim.spin(0)[0], 0.1);
      EXPECT_EQ(sim.velocity(0)[0], 0.0);
    }
  }
}

// The same between two particles, through the whole force loop: a disk
// spinning in contact with one at rest, no gravity, no walls.
TEST(SlipVelocity, TranslationalReadingBetweenParticles) {
  for (const auto slip : {SlipVelocity::Full, SlipVelocity::Translational}) {
    SCOPED_TRACE(slip_velocity_name(slip));
    auto m = model(NormalLaw::Hertz, 800, 0.0, 0.5, 40.0);
    m.slip = slip;
    Simulation<2> sim(options(m, 0.005), {-5, -5, 0}, {5, 5, 0});
    sim.add_particle(Vec<2>(-0.499, 0), Vec<2>(0, 0), 0.5, 1.0, 0.125, Spin<2>(0.1));
    sim.add_particle(Vec<2>(0.499, 0), Vec<2>(0, 0), 0.5, 1.0, 0.125);
    sim.run(50);
    if (slip == SlipVelocity::Full) {
      EXPECT_LT(sim.spin(0)[0], 0.0999);
      EXPECT_NE(sim.spin(1)[0], 0.0);
    } else {
      EXPECT_EQ(sim.spin(0)[0], 0.1);
      EXPECT_EQ(sim.spin(1)[0], 0.0);
      EXPECT_EQ(sim.velocity(0)[1], 0.0);
    }
  }
}

// Four disks in a box, one reading or another.
Simulation<2> four_disks(SpringAtCap cap, SlipVelocity slip, bool own_walls) {
  auto m = model(NormalLaw::Hertz, 1.0, 0.1, 0.5, 0.05);
  m.spring_at_cap = cap;
  m.slip = slip;
  auto o = options(m, 0.02, IntegratorKind::Gear, kAllWalls);
  if (own_walls) o.wall_model = model(NormalLaw::Hertz, 2.0, 0.1, 0.5, 0.05);
  Simulation<2> sim(o, {0, 0, 0}, {3.2, 3.2, 0});
  for (int k = 0; k < 4; ++k)
    sim.add_particle(Vec<2>(1.0 + (k % 2), 1.0 + (k / 2)), Vec<2>(0.01 * (k - 1), 0), 0.5, 1.0, 0.1);
  return sim;
}

// A checkpoint names its reading (in the header's integrator word, 0 for the
// defaults: a default checkpoint is the bytes it always was); a simulation
// of another reading refuses it with one line and stays as it was.
TEST(Readings, CheckpointRefusesAnotherReading) {
  const SpringAtCap R = SpringAtCap::Rescale;
  const SlipVelocity F = SlipVelocity::Full;
  const Simulation<2> kinds[] = {four_disks(R, F, false), four_disks(SpringAtCap::None, F, false),
                                 four_disks(SpringAtCap::Lammps, F, false),
                                 four_disks(R, SlipVelocity::Translational, false), four_disks(R, F, true)};
  std::string bytes[5];
  for (int a = 0; a < 5; ++a) {
    Simulation<2> s = kinds[a];
    s.run(10);
    std::ostringstream out;
    s.save_state(out);
    bytes[a] = out.str();
  }
  // The default's word: the integrator alone (Gear = 0).
  std::int32_t word = -1;
  std::memcpy(&word, bytes[0].data() + 8 + 4 + 8, sizeof word);
  EXPECT_EQ(word, static_cast<std::int32_t>(IntegratorKind::Gear));
  for (int a = 0; a < 5; ++a)
    for (int b = 0; b < 5; ++b) {
      Simulation<2> s = kinds[b];
      std::istringstream in(bytes[a]);
      if (a == b) {
        EXPECT_NO_THROW(s.load_state(in)) << a;
      } else {
        try {
          s.load_state(in);
          ADD_FAILURE() << "checkpoint of reading " << a << " loaded into reading " << b;
        } catch (const forcenet::InputError& e) {
          EXPECT_STREQ(e.what(), "checkpoint was written by a simulation with different parameters");
        }
        EXPECT_EQ(s.step_count(), 0u);
      }
    }
}

// Run options: the names, the defaults and the refusals.
TEST(Readings, RunOptionsNamesAndRefusals) {
  RunOptions o;
  o.spring_at_cap = "lammps";
  o.slip_velocity = "translational";
  o.wall_material = "plexiglass";
  const RunSetup s = make_run_setup(o, 1);
  EXPECT_EQ(s.sim.model.spring_at_cap, SpringAtCap::Lammps);
  EXPECT_EQ(s.sim.model.slip, SlipVelocity::Translational);
  ASSERT_TRUE(s.sim.wall_model.has_value());
  EXPECT_EQ(s.sim.wall_model->spring_at_cap, SpringAtCap::Lammps);
  EXPECT_EQ(s.sim.wall_model->slip, SlipVelocity::Translational);
  EXPECT_NEAR(s.sim.wall_model->k_n / s.sim.model.k_n, std::pow(2.0, 1.5), 1e-4);
  const std::string print = run_fingerprint(s.preset, s.sim);
  for (const char* line : {"\nspring_at_cap = lammps\n", "\nslip_velocity = translational\n", "\nwall_model = own\n"})
    EXPECT_NE(print.find(line), std::string::npos) << line << print;
  for (const auto& [field, value, word] :
       {std::tuple{&RunOptions::spring_at_cap, "sticky", "spring-at-cap"},
        std::tuple{&RunOptions::slip_velocity, "rolling", "slip velocity"},
        std::tuple{&RunOptions::wall_material, "steel", "wall material"}}) {
    RunOptions bad;
    bad.*field = value;
    try {
      make_run_setup(bad, 1);
      ADD_FAILURE() << value << " accepted";
    } catch (const forcenet::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(parse_spring_at_cap("none"), SpringAtCap::None);
  EXPECT_EQ(spring_at_cap_name(SpringAtCap::Rescale), "rescale");
  EXPECT_EQ(parse_slip_velocity("full"), SlipVelocity::Full);
}

}  // namespace
