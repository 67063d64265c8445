// Simulation::load_state refuses what it cannot run on and leaves the
// simulation as it was (issue 12, fuzz/fuzz_checkpoint.cpp): before, a short
// per-particle array was accepted and later read past its end, an empty one
// dereferenced the end of a vector, and a refusal half-way kept the part read.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <string>

#include "dem_test_support.hpp"
#include "forcenet/error.hpp"

namespace {

using namespace demtest;

Simulation<2> four_disks() {
  Simulation<2> sim(options(model(NormalLaw::Hertz, 1.0, 0.1, 0.5, 0.05), 0.02, IntegratorKind::Gear, kAllWalls),
                    {0, 0, 0}, {3.2, 3.2, 0});
  for (int k = 0; k < 4; ++k)
    sim.add_particle(Vec<2>(1.0 + (k % 2), 1.0 + (k / 2)), Vec<2>(0.01 * (k - 1), 0), 0.5, 1.0, 0.1);
  return sim;
}

std::string bytes_of(const Simulation<2>& sim) {
  std::ostringstream out;
  sim.save_state(out);
  return out.str();
}

// Where the radius array starts: magic, dim, count, integrator, 4 parameters,
// step, started flag, wall speed, box corners.
constexpr std::size_t kRadiusArray = 8 + 4 + 8 + 4 + 4 * 8 + 8 + 1 + 8 + 2 * 2 * 8;

void expect_refused_unchanged(const std::string& checkpoint, const char* what) {
  auto sim = four_disks();
  sim.set_wall_speed(0.05);
  sim.run(50);
  const std::string before = bytes_of(sim);
  std::istringstream in(checkpoint);
  EXPECT_THROW(sim.load_state(in), forcenet::InputError) << what;
  EXPECT_EQ(bytes_of(sim), before) << what << ": the refused checkpoint changed the simulation";
}

TEST(Checkpoint, RoundTripGivesTheSameBytes) {
  auto sim = four_disks();
  sim.set_wall_speed(0.05);
  sim.run(300);
  const std::string saved = bytes_of(sim);
  auto other = four_disks();
  std::istringstream in(saved);
  other.load_state(in);
  EXPECT_EQ(bytes_of(other), saved);
}

TEST(Checkpoint, EveryTruncationIsRefusedAndChangesNothing) {
  auto sim = four_disks();
  sim.run(20);
  const std::string saved = bytes_of(sim);
  for (std::size_t cut = 0; cut < saved.size(); cut += 7) expect_refused_unchanged(saved.substr(0, cut), "truncated");
}

TEST(Checkpoint, AShortPerParticleArrayIsRefused) {
  auto sim = four_disks();
  const std::string saved = bytes_of(sim);
  // Three radii instead of four, the rest of the file shifted up: the old
  // reader took it and later indexed the fourth radius.
  std::string bad = saved;
  const std::uint64_t three = 3;
  std::memcpy(bad.data() + kRadiusArray, &three, sizeof three);
  bad.erase(kRadiusArray + 8 + 3 * 8, 8);
  expect_refused_unchanged(bad, "three radii");
  // No radii at all.
  bad = saved;
  const std::uint64_t none = 0;
  std::memcpy(bad.data() + kRadiusArray, &none, sizeof none);
  bad.erase(kRadiusArray + 8, 4 * 8);
  expect_refused_unchanged(bad, "no radii");
}

TEST(Checkpoint, BadNumbersAreRefused) {
  const std::string saved = bytes_of(four_disks());
  auto put = [&](std::size_t at, double value) {
    std::string bad = saved;
    std::memcpy(bad.data() + at, &value, sizeof value);
    return bad;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  expect_refused_unchanged(put(kRadiusArray + 8, 0.0), "zero radius");
  expect_refused_unchanged(put(kRadiusArray + 8, nan), "NaN radius");
  expect_refused_unchanged(put(kRadiusArray + 8 + 4 * 8 + 8, -1.0), "negative mass");
  // The first position, after the radii, masses and inverse inertias.
  expect_refused_unchanged(put(kRadiusArray + 3 * (8 + 4 * 8) + 8, std::numeric_limits<double>::infinity()),
                           "infinite position");
  // The box: lower corner x above the upper one.
  expect_refused_unchanged(put(kRadiusArray - 4 * 8, 10.0), "inverted box");
}

}  // namespace
