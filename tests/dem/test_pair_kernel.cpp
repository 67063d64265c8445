// The block kernel of the pair loop (dem/src/pair_kernel.hpp) against the
// scalar kernel pair_contact, contact by contact: the same force, torque
// factor, spring, largest overlap fraction and damping-cap count, bit for
// bit, for every law, friction on and off, both zero-force rules, the damping
// cap on and off, in 2D and 3D, on random contacts that cover sliding and
// sticking springs, loading and unloading, capped and uncapped damping and a
// block tail shorter than kLanes. This file is compiled with the library's
// kernel flags (tests/dem/CMakeLists.txt), so its block loops are the
// vectorised ones.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <random>
#include <vector>

#include "contact_laws.hpp"
#include "force_loop.hpp"

namespace {

using namespace forcenet::dem;
namespace fd = forcenet::dem::detail;

bool same_bits(Real a, Real b) { return std::memcmp(&a, &b, sizeof a) == 0; }

template <int D>
struct Scene {
  std::vector<Real> radius, inv_mass, lever;
  std::vector<Vec<D>> x, v;
  std::vector<Spin<D>> w;
  std::vector<std::uint32_t> pi, pj;
  std::vector<std::array<Real, 2>> caps;
  std::vector<Vec<D>> springs;
  std::vector<std::uint32_t> touching;  // list indices of the touching pairs
};

// n_pairs pairs of fresh particles, each overlapping by up to 5 % of its
// contact distance, with random velocities and spins (half of the pairs fast
// enough for the damping to clip the normal force) and springs, half of them
// long enough to slide.
template <int D>
Scene<D> make_scene(std::mt19937_64& rng, std::size_t n_pairs, Real kappa_dt) {
  std::uniform_real_distribution<Real> u(0.0, 1.0), s(-1.0, 1.0);
  Scene<D> sc;
  for (std::size_t k = 0; k < n_pairs; ++k) {
    const Real ri = 0.4 + 0.3 * u(rng), rj = 0.4 + 0.3 * u(rng);
    const auto i = static_cast<std::uint32_t>(sc.radius.size());
    const Real speed = u(rng) < 0.5 ? 1e-3 : 30.0;  // slow, or fast enough for the damping to clip the force
    for (const Real r : {ri, rj}) {
      sc.radius.push_back(r);
      const Real m = r * r * (D == 3 ? r : 1.0);
      sc.inv_mass.push_back(1.0 / m);
      sc.lever.push_back(r * r / ((D == 3 ? 0.4 : 0.5) * m * r * r));
      Vec<D> vel;
      for (int d = 0; d < D; ++d) vel[d] = speed * s(rng);
      sc.v.push_back(vel);
      Spin<D> spin;
      for (int t = 0; t < spin.size(); ++t) spin[t] = speed * s(rng);
      sc.w.push_back(spin);
    }
    Vec<D> dir;
    for (int d = 0; d < D; ++d) dir[d] = s(rng);
    dir.normalize();
    const Real gap = (ri + rj) * (1.0 - 0.05 * u(rng));
    sc.x.push_back(Vec<D>::Constant(3.0 * static_cast<Real>(k)));
    sc.x.push_back(sc.x.back() - gap * dir);
    sc.pi.push_back(i);
    sc.pj.push_back(i + 1);
    const Real im = sc.inv_mass[i] + sc.inv_mass[i + 1];
    sc.caps.push_back({fd::damping_cap(kappa_dt, im), fd::damping_cap(kappa_dt, im + sc.lever[i] + sc.lever[i + 1])});
    Vec<D> xi;
    for (int d = 0; d < D; ++d) xi[d] = (u(rng) < 0.5 ? 1e-4 : 1e-1) * s(rng);
    sc.springs.push_back(xi);
    sc.touching.push_back(static_cast<std::uint32_t>(k));
  }
  return sc;
}

// The instruction sets this CPU can run the block kernel in.
std::vector<fd::KernelIsa> isas() {
  std::vector<fd::KernelIsa> out{fd::KernelIsa::Baseline};
#ifdef FORCENET_DEM_HAVE_AVX2_KERNEL
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx2")) out.push_back(fd::KernelIsa::Avx2);
#endif
  return out;
}

template <int D, class Law, bool Friction, ZeroForceRule Rule>
void expect_block_kernel_matches_scalar(Real damping_limit, std::uint64_t seed, fd::KernelIsa isa,
                                        SpringAtCap spring_at_cap = SpringAtCap::Rescale,
                                        SlipVelocity slip = SlipVelocity::Full) {
  std::mt19937_64 rng(seed);
  ContactModel m;
  m.spring_at_cap = spring_at_cap;
  m.slip = slip;
  m.k_n = 845.56;
  m.gamma_n = 139.0 * 5;  // large enough for the cap to act on some contacts
  m.k_t = m.k_n * 6.0 / 7.0;
  m.gamma_t = m.gamma_n;
  m.mu = Friction ? 0.5 : 0.0;
  const Real dt = 0.02;
  const std::size_t n = 3 * fd::kLanes + 5;  // full blocks and a tail
  Scene<D> a = make_scene<D>(rng, n, fd::damping_kappa_dt(damping_limit, dt));
  Scene<D> b = a;
  std::vector<Vec<D>> f_a(a.radius.size(), Vec<D>::Zero()), f_b = f_a;
  std::vector<Spin<D>> t_a(a.radius.size(), Spin<D>::Zero()), t_b = t_a;

  fd::ContactLaw<D, Law, Rule> law_a(m, damping_limit, dt, dt), law_b = law_a;
  Real worst_a = 0, worst_b = 0;
  // The scalar kernel, one contact after another.
  const fd::ParticleArrays<D> arr_a{a.radius.data(), a.inv_mass.data(), a.lever.data(), a.v.data(),
                                    a.w.data(),      f_a.data(),        t_a.data()};
  std::vector<Vec<D>> force_a(n);
  std::vector<Spin<D>> tq_a(n, Spin<D>::Zero());
  std::size_t sliding = 0, unloading = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t i = a.pi[k], j = a.pj[k];
    const Vec<D> dx = a.x[i] - a.x[j];
    Vec<D> unused = Vec<D>::Zero();
    Vec<D>& xi = Friction ? a.springs[k] : unused;
    Real fn;
    Vec<D> ft;
    force_a[k] = fd::pair_contact<Law, Friction>(law_a, arr_a, i, j, dx, dx.squaredNorm(), xi, a.caps[k], worst_a,
                                                 fn, tq_a[k], ft);
    // Coverage: contacts where the Coulomb cap acted, and where the
    // zero-force rule did.
    if (Friction && fn > 0 && ft.norm() >= m.mu * fn * (1 - 1e-12)) ++sliding;
    if (fn == 0) ++unloading;
  }
  // The block kernel.
  const fd::ParticleArrays<D> arr_b{b.radius.data(), b.inv_mass.data(), b.lever.data(), b.v.data(),
                                    b.w.data(),      f_b.data(),        t_b.data()};
  const fd::PairInputs<D> in{arr_b, b.x.data(), b.pi.data(), b.pj.data(), b.caps.data(), b.springs.data()};
  std::vector<Vec<D>> force_b(n);
  std::vector<Spin<D>> tq_b(n, Spin<D>::Zero());
  std::size_t expected_k = 0;
  fd::contact_blocks<Law, Friction>(law_b, in, b.touching.data(), 0, n, worst_b,
                                    [&](std::uint32_t k, std::uint32_t i, std::uint32_t j, const Vec<D>& force,
                                        const Spin<D>& tq) {
                                      EXPECT_EQ(k, expected_k++) << "contacts out of list order";
                                      EXPECT_EQ(i, b.pi[k]);
                                      EXPECT_EQ(j, b.pj[k]);
                                      force_b[k] = force;
                                      if (Friction) tq_b[k] = tq;
                                    },
                                    isa);
  ASSERT_EQ(expected_k, n);
  EXPECT_TRUE(same_bits(worst_a, worst_b)) << worst_a << " " << worst_b;
  EXPECT_EQ(law_a.limited, law_b.limited);
  if (damping_limit > 0) EXPECT_GT(law_a.limited, 0u) << "the cap never acted: the test does not cover it";
  for (std::size_t k = 0; k < n; ++k) {
    for (int d = 0; d < D; ++d) {
      EXPECT_TRUE(same_bits(force_a[k][d], force_b[k][d])) << "contact " << k << " force " << d;
      EXPECT_TRUE(same_bits(a.springs[k][d], b.springs[k][d])) << "contact " << k << " spring " << d;
    }
    for (int t = 0; t < tq_a[k].size(); ++t)
      EXPECT_TRUE(same_bits(tq_a[k][t], tq_b[k][t])) << "contact " << k << " torque " << t;
  }
  if (Friction) EXPECT_GT(sliding, 0u) << "no contact slid: the test does not cover the Coulomb cap";
  EXPECT_GT(unloading, 0u) << "no force was clipped: the test does not cover the zero-force rule";
}

template <int D>
void all_models(std::uint64_t seed, fd::KernelIsa isa) {
  using fd::HertzLaw;
  using fd::LinearLaw;
  constexpr auto A = ZeroForceRule::Attractive, L = ZeroForceRule::Literal;
  for (const Real limit : {0.2, 0.0}) {
    SCOPED_TRACE(limit);
    expect_block_kernel_matches_scalar<D, HertzLaw, true, A>(limit, seed, isa);
    expect_block_kernel_matches_scalar<D, HertzLaw, true, L>(limit, seed + 1, isa);
    expect_block_kernel_matches_scalar<D, HertzLaw, false, A>(limit, seed + 2, isa);
    expect_block_kernel_matches_scalar<D, HertzLaw, false, L>(limit, seed + 3, isa);
    expect_block_kernel_matches_scalar<D, LinearLaw, true, A>(limit, seed + 4, isa);
    expect_block_kernel_matches_scalar<D, LinearLaw, true, L>(limit, seed + 5, isa);
    expect_block_kernel_matches_scalar<D, LinearLaw, false, A>(limit, seed + 6, isa);
    expect_block_kernel_matches_scalar<D, LinearLaw, false, L>(limit, seed + 7, isa);
  }
}

TEST(PairKernel, BlocksGiveTheBitsOfTheScalarKernel2D) {
  for (const auto isa : isas()) {
    SCOPED_TRACE(isa == fd::KernelIsa::Avx2 ? "avx2" : "baseline");
    for (std::uint64_t seed = 1; seed <= 40; seed += 8) all_models<2>(seed, isa);
  }
}

TEST(PairKernel, BlocksGiveTheBitsOfTheScalarKernel3D) {
  for (const auto isa : isas()) {
    SCOPED_TRACE(isa == fd::KernelIsa::Avx2 ? "avx2" : "baseline");
    for (std::uint64_t seed = 1; seed <= 40; seed += 8) all_models<3>(seed, isa);
  }
}

// The readings of the friction law other than the default: the block pass
// hands them to the scalar kernel, so it still gives that kernel's bits.
TEST(PairKernel, ReadingsGiveTheBitsOfTheScalarKernel) {
  using fd::HertzLaw;
  constexpr auto A = ZeroForceRule::Attractive;
  for (const auto isa : isas()) {
    SCOPED_TRACE(isa == fd::KernelIsa::Avx2 ? "avx2" : "baseline");
    for (const auto rule : {SpringAtCap::None, SpringAtCap::Lammps}) {
      expect_block_kernel_matches_scalar<2, HertzLaw, true, A>(0.2, 11, isa, rule);
      expect_block_kernel_matches_scalar<3, HertzLaw, true, A>(0.2, 12, isa, rule);
    }
    expect_block_kernel_matches_scalar<2, HertzLaw, true, A>(0.2, 13, isa, SpringAtCap::Rescale,
                                                             SlipVelocity::Translational);
    expect_block_kernel_matches_scalar<3, HertzLaw, true, A>(0.2, 14, isa, SpringAtCap::Rescale,
                                                             SlipVelocity::Translational);
  }
}

// One sliding contact, worked by hand (linear law: x^beta = 1; no damping
// cap). n = (1, 0), spring 0, v_t = (0, 1) over xi_dt = 1: the spring is
// (0, 1), the test force -k_t xi - gamma_t v_t = (0, -1.25) with k_t = 1,
// gamma_t = 0.25, above the cap mu F_n = 0.5 (mu = 0.5, F_n = 1), so
// F_t = (0, -0.5) under every rule, and the spring is
//   rescale  0.4 (0, 1)                              = (0, 0.4)
//   none     (0, 1), as integrated
//   lammps   -(F_t + gamma_t v_t) / k_t = (0, 0.25)
TEST(ContactReadings, SpringAtTheCoulombCapByHand) {
  ContactModel m;
  m.k_n = 1;
  m.k_t = 1;
  m.gamma_t = 0.25;
  m.mu = 0.5;
  const Vec<2> n(1, 0), vt(0, 1);
  for (const auto [rule, spring] : {std::pair{SpringAtCap::Rescale, 0.4}, std::pair{SpringAtCap::None, 1.0},
                                    std::pair{SpringAtCap::Lammps, 0.25}}) {
    SCOPED_TRACE(spring_at_cap_name(rule));
    m.spring_at_cap = rule;
    fd::ContactLaw<2, fd::LinearLaw, ZeroForceRule::Attractive> law(m, 0.0, 1.0, 1.0);
    Vec<2> xi = Vec<2>::Zero();
    const Vec<2> ft = law.tangential(xi, n, vt, 1.0, 1.0, 1.0, 0.0);
    EXPECT_DOUBLE_EQ(ft[0], 0.0);
    EXPECT_DOUBLE_EQ(ft[1], -0.5);
    EXPECT_DOUBLE_EQ(xi[0], 0.0);
    EXPECT_DOUBLE_EQ(xi[1], spring);
    // A second step at the same slip: under 'none' the spring keeps growing
    // (2), the force stays at the cap; lammps sets it to 0.25 again, rescale
    // to (0.4 + 1) * 0.5 / (1.4 + 0.25).
    const Vec<2> ft2 = law.tangential(xi, n, vt, 1.0, 1.0, 1.0, 0.0);
    EXPECT_DOUBLE_EQ(ft2[1], -0.5);
    const Real second = rule == SpringAtCap::None ? 2.0 : rule == SpringAtCap::Lammps ? 0.25 : 1.4 * 0.5 / 1.65;
    EXPECT_DOUBLE_EQ(xi[1], second);
  }
  // Below the cap the three rules agree: the spring is as integrated.
  for (const auto rule : {SpringAtCap::Rescale, SpringAtCap::None, SpringAtCap::Lammps}) {
    m.spring_at_cap = rule;
    m.mu = 10;
    fd::ContactLaw<2, fd::LinearLaw, ZeroForceRule::Attractive> law(m, 0.0, 1.0, 1.0);
    Vec<2> xi = Vec<2>::Zero();
    const Vec<2> ft = law.tangential(xi, n, vt, 1.0, 1.0, 1.0, 0.0);
    EXPECT_DOUBLE_EQ(ft[1], -1.25);
    EXPECT_DOUBLE_EQ(xi[1], 1.0);
  }
}

// A disk spinning at w = 2 (radius 0.5) against a disk at rest, both
// translating at the same velocity: the contact points slide at
// r w = 1 across n under the full slip velocity, and not at all under the
// translational one, which sees v_i - v_j = 0. i at the origin, j at
// (0.9, 0): n = (-1, 0), r_i w_i x n = (0, -1), so v_t = (0, 1), the spring
// after one step of xi_dt = 0.01 is (0, 0.01), and the force -k_t x^beta xi
// - gamma_t x^beta v_t with x = 0.1.
TEST(ContactReadings, SlipVelocityWithAndWithoutTheSpins) {
  std::vector<Real> radius{0.5, 0.5}, inv_mass{1, 1}, lever{4, 4};
  std::vector<Vec<2>> v{Vec<2>(0.3, 0), Vec<2>(0.3, 0)}, f(2, Vec<2>::Zero());
  std::vector<Spin<2>> w{Spin<2>(2.0), Spin<2>(0.0)}, torque(2, Spin<2>::Zero());
  const fd::ParticleArrays<2> arr{radius.data(), inv_mass.data(), lever.data(), v.data(),
                                  w.data(),      f.data(),        torque.data()};
  ContactModel m;
  m.k_n = 100;
  m.k_t = 6;
  m.gamma_t = 2;
  m.mu = 100;  // no cap
  const Vec<2> dx(-0.9, 0);
  const std::array<Real, 2> caps{0, 0};
  for (const auto slip : {SlipVelocity::Full, SlipVelocity::Translational}) {
    SCOPED_TRACE(slip_velocity_name(slip));
    m.slip = slip;
    fd::ContactLaw<2, fd::HertzLaw, ZeroForceRule::Attractive> law(m, 0.0, 0.01, 0.01);
    Vec<2> xi = Vec<2>::Zero(), ft;
    Real worst = 0, fn = 0;
    Spin<2> tq;
    fd::pair_contact<fd::HertzLaw, true>(law, arr, 0, 1, dx, dx.squaredNorm(), xi, caps, worst, fn, tq, ft);
    const Real root = std::sqrt(0.1);
    const Real slide = slip == SlipVelocity::Full ? 1.0 : 0.0;
    EXPECT_NEAR(xi[0], 0.0, 1e-15);
    EXPECT_NEAR(xi[1], 0.01 * slide, 1e-15);
    EXPECT_NEAR(ft[1], -(6 * root * 0.01 + 2 * root) * slide, 1e-12);
    // The normal force does not depend on the reading.
    EXPECT_NEAR(fn, 100 * 0.1 * root, 1e-12);
    // The spin's part of the slip velocity, as the walls subtract it.
    const Vec<2> spin_part = law.slip_spin(Spin<2>(0.5 * 2.0), Vec<2>(-1, 0));
    EXPECT_EQ(spin_part, slide * Vec<2>(0, -1));
  }
}

// kernel_isa(): the best set this CPU has (the goldens, dem_golden_tests and
// dem_golden_baseline_tests, run the whole loop through each).
TEST(PairKernel, ProcessUsesTheBestInstructionSet) {
  // Documented: the process's choice is the CPU's best unless forced.
  const auto all = isas();
  if (std::getenv("FORCENET_DEM_KERNEL") == nullptr) EXPECT_EQ(fd::kernel_isa(), all.back());
}

}  // namespace
