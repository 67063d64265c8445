// Simulation::load_state refuses what it cannot run on and leaves the
// simulation as it was (issue 12, fuzz/fuzz_checkpoint.cpp): before, a short
// per-particle array was accepted and later read past its end, an empty one
// dereferenced the end of a vector, and a refusal half-way kept the part read.
#include <gtest/gtest.h>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>

#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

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

// The format field by field, read here independently of the library's
// reader: the header, then each state struct's part in the order of the
// format (walls, bodies, motion, neighbour springs, wall springs), to the
// last byte. Whatever struct a field lives in, its place in the file stays.
class Reader {
 public:
  explicit Reader(const std::string& bytes) : bytes_(bytes) {}
  template <class T>
  T pod() {
    T value;
    EXPECT_LE(at_ + sizeof(T), bytes_.size());
    if (at_ + sizeof(T) > bytes_.size()) return T{};
    std::memcpy(&value, bytes_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return value;
  }
  template <class T>
  std::vector<T> array() {
    const auto n = pod<std::uint64_t>();
    std::vector<T> v;
    for (std::uint64_t k = 0; k < n && at_ < bytes_.size(); ++k) v.push_back(pod<T>());
    return v;
  }
  std::size_t at() const { return at_; }

 private:
  const std::string& bytes_;
  std::size_t at_ = 0;
};

TEST(Checkpoint, TheLayoutIsTheFormatsFieldByField) {
  // Four spinning disks in a row on the floor, neighbours pushed together:
  // pair and wall contacts with springs when the state is saved.
  SimulationOptions o = options(model(NormalLaw::Hertz, 100.0, 1.0, 0.5, 0.5), 0.005, IntegratorKind::Gear, kAllWalls);
  o.gravity = {0, -0.1, 0};
  Simulation<2> sim(o, {0, 0, 0}, {4.2, 3, 0});
  for (int k = 0; k < 4; ++k)
    sim.add_particle(Vec<2>(0.6 + k, 0.5), Vec<2>(k % 2 ? -0.02 : 0.02, 0), 0.5, 1.0, 0.1, Spin<2>(0.05 * (k + 1)));
  sim.set_wall_speed(0.05);
  sim.run(100);
  const std::string saved = bytes_of(sim);
  Reader r(saved);
  EXPECT_EQ(saved.substr(0, 8), "FNDEMST1");
  r.pod<std::array<char, 8>>();
  EXPECT_EQ(r.pod<std::int32_t>(), 2);
  EXPECT_EQ(r.pod<std::uint64_t>(), 4u);
  EXPECT_EQ(r.pod<std::int32_t>(), static_cast<std::int32_t>(IntegratorKind::Gear));
  EXPECT_EQ(r.pod<Real>(), sim.options().dt);
  EXPECT_EQ(r.pod<Real>(), sim.options().model.k_n);
  EXPECT_EQ(r.pod<Real>(), sim.options().model.gamma_n);
  EXPECT_EQ(r.pod<Real>(), sim.options().model.mu);
  EXPECT_EQ(r.pod<std::uint64_t>(), sim.step_count());
  EXPECT_EQ(r.pod<std::uint8_t>(), 1u);  // started
  // Walls: speed, lo, hi.
  EXPECT_EQ(r.pod<Real>(), 0.05);
  EXPECT_EQ(r.pod<Vec<2>>(), sim.box_lo());
  EXPECT_EQ(r.pod<Vec<2>>(), sim.box_hi());
  EXPECT_EQ(r.at(), kRadiusArray);
  // Bodies: radius, mass, inverse inertia.
  const auto radius = r.array<Real>(), mass = r.array<Real>(), inv_inertia = r.array<Real>();
  ASSERT_EQ(radius.size(), 4u);
  ASSERT_EQ(mass.size(), 4u);
  ASSERT_EQ(inv_inertia.size(), 4u);
  for (std::size_t p = 0; p < 4; ++p) {
    EXPECT_EQ(radius[p], sim.radius(p));
    EXPECT_EQ(mass[p], sim.mass(p));
    EXPECT_EQ(inv_inertia[p], 1.0 / 0.1);
  }
  // Motion: x, v, acc, d1..d4, then w, wacc, s1..s4; Gear keeps d1 = v dt.
  std::vector<std::vector<Vec<2>>> translation;
  for (int k = 0; k < 7; ++k) translation.push_back(r.array<Vec<2>>());
  std::vector<std::vector<Spin<2>>> rotation;
  for (int k = 0; k < 6; ++k) rotation.push_back(r.array<Spin<2>>());
  for (const auto& a : translation) ASSERT_EQ(a.size(), 4u);
  for (const auto& a : rotation) ASSERT_EQ(a.size(), 4u);
  const Real dt = sim.options().dt;
  for (std::size_t p = 0; p < 4; ++p) {
    EXPECT_EQ(translation[0][p], sim.position(p));
    EXPECT_EQ(translation[1][p], sim.velocity(p));
    EXPECT_EQ(translation[3][p] * (1.0 / dt), sim.velocity(p));
    EXPECT_EQ(rotation[0][p], sim.spin(p));
    EXPECT_EQ(rotation[2][p] * (1.0 / dt), sim.spin(p));
  }
  // Neighbour springs: pairs i < j in order and their springs, as many as
  // touching pairs with a spring.
  const auto ti = r.array<std::uint32_t>(), tj = r.array<std::uint32_t>();
  const auto springs = r.array<Vec<2>>();
  ASSERT_EQ(ti.size(), tj.size());
  ASSERT_EQ(ti.size(), springs.size());
  EXPECT_GT(ti.size(), 0u) << "the scene should leave a pair in touch with a spring";
  for (std::size_t k = 0; k < ti.size(); ++k) {
    EXPECT_LT(ti[k], tj[k]);
    EXPECT_FALSE(springs[k].isZero(0.0));
    const Real gap = (sim.position(ti[k]) - sim.position(tj[k])).norm() - sim.radius(ti[k]) - sim.radius(tj[k]);
    EXPECT_LT(gap, 0.0);
  }
  // Wall springs: particle * 4 + wall.
  EXPECT_EQ(r.array<Vec<2>>().size(), 4u * 4u);
  EXPECT_EQ(r.at(), saved.size());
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

// Where the spring count starts: after the per-particle arrays (length and
// four entries each): 3 of doubles, 7 of 2D vectors, 6 of 2D spins (scalars).
constexpr std::size_t kSpringCount = kRadiusArray + 3 * (8 + 4 * 8) + 7 * (8 + 4 * 16) + 6 * (8 + 4 * 8);

std::string refusal_of(const std::string& checkpoint) {
  auto sim = four_disks();
  std::istringstream in(checkpoint);
  try {
    sim.load_state(in);
  } catch (const forcenet::InputError& e) {
    return e.what();
  }
  return "accepted";
}

// A length the rest of the checkpoint cannot hold is refused before anything
// is allocated (issue 27): checked with 1 GB of address space in a child.
// The per-particle lengths must equal the simulation's own count; the
// springs' length is bounded by the pairs and by the bytes left.
TEST(Checkpoint, AnArrayLongerThanTheFileIsRefusedBeforeAllocating) {
  auto sim = four_disks();
  sim.set_wall_speed(0.05);
  sim.run(50);
  const std::string saved = bytes_of(sim);
  std::uint64_t springs = 0;
  std::memcpy(&springs, saved.data() + kSpringCount, sizeof springs);
  ASSERT_LT(springs, 10u) << "kSpringCount does not point at the spring count";
  for (const std::uint64_t count : {std::uint64_t{1000000000000000000}, std::uint64_t{5000000000}}) {
    std::string bad = saved;
    std::memcpy(bad.data() + kSpringCount, &count, sizeof count);
    expect_refused_unchanged(bad, "a huge spring count");
    // Refused by the bound on springs (n(n-1)/2 for n particles) or by the
    // bytes left, whichever is smaller; either way before any allocation.
    EXPECT_NE(refusal_of(bad).find("checkpoint is corrupt (an array"), std::string::npos) << refusal_of(bad);
    const auto start = std::chrono::steady_clock::now();
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      rlimit limit{1000000000, 1000000000};
      setrlimit(RLIMIT_AS, &limit);
      const std::string what = refusal_of(bad);
      _exit(what.find("checkpoint is corrupt (an array") != std::string::npos ? 2 : 1);
    }
    int status = 0;
    waitpid(child, &status, 0);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2) << "status " << status;
    EXPECT_LT(seconds, 1.0);
  }
}

// The last array (wall springs, at most n * 2 * D = 16 entries here) with a
// length within that bound but beyond the bytes left: refused by the bytes.
TEST(Checkpoint, ALengthBeyondTheBytesLeftIsRefused) {
  const std::string saved = bytes_of(four_disks());
  // A fresh simulation has no springs and no wall springs: the file ends with
  // the three zero spring lengths and the zero wall-spring length.
  std::string bad = saved;
  const std::uint64_t sixteen = 16;
  std::memcpy(bad.data() + bad.size() - 8, &sixteen, sizeof sixteen);
  expect_refused_unchanged(bad, "wall springs beyond the end");
  EXPECT_EQ(refusal_of(bad), "checkpoint is corrupt (an array of 16 entries is longer than the 0 bytes left)");
}

}  // namespace
