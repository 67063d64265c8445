// The contact laws as types (dem/src/contact_laws.hpp). A law defined in the
// tests only (cohesive_law.hpp), a linear law with a constant cohesive pull,
// goes through the library's contact kernel (ContactLaw and pair_contact,
// the body of the force loop) without any change to the library; the laws
// of the library are checked for the consistency of their members.
// test_law_simulation.cpp runs the same law through a whole Simulation.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>

#include "cohesive_law.hpp"
#include "contact_law.hpp"
#include "contact_laws.hpp"
#include "force_loop.hpp"
#include "forcenet/dem/contact_model.hpp"
#include "forcenet/dem/units.hpp"
#include "forcenet/error.hpp"

namespace {

using namespace forcenet::dem;
namespace fd = forcenet::dem::detail;
using demtest::CohesiveLinearLaw;
using demtest::kCohesion;

using TestLaws = fd::LawList<fd::LinearLaw, fd::HertzLaw, CohesiveLinearLaw>;

ContactModel model(Real k_n, Real gamma_n) {
  ContactModel m;
  m.law = NormalLaw::Linear;  // what the kernel reads is k_n, gamma_n, ... : the law is the type
  m.k_n = k_n;
  m.gamma_n = gamma_n;
  return m;
}

// Two bodies on the x axis, radius 0.5 each, unit masses.
struct TwoBodies {
  std::array<Real, 2> radius{0.5, 0.5}, inv_mass{1.0, 1.0}, lever{0.0, 0.0};
  std::array<Vec<2>, 2> x{Vec<2>(-0.6, 0.0), Vec<2>(0.6, 0.0)};
  std::array<Vec<2>, 2> v{Vec<2>::Zero(), Vec<2>::Zero()}, f{Vec<2>::Zero(), Vec<2>::Zero()};
  std::array<Spin<2>, 2> w{Spin<2>::Zero(), Spin<2>::Zero()}, torque{Spin<2>::Zero(), Spin<2>::Zero()};
  fd::ParticleArrays<2> arrays() {
    return {radius.data(), inv_mass.data(), lever.data(), v.data(), w.data(), f.data(), torque.data()};
  }
};

// The normal force pair_contact gives on body 0 at this overlap and closing speed.
template <class Law, ZeroForceRule Rule>
Real kernel_normal(Real k_n, Real gamma_n, Real overlap, Real closing) {
  TwoBodies b;
  b.x[0] = Vec<2>(-0.5 + 0.5 * overlap, 0.0);
  b.x[1] = Vec<2>(0.5 - 0.5 * overlap, 0.0);
  b.v[0] = Vec<2>(0.5 * closing, 0.0);
  b.v[1] = Vec<2>(-0.5 * closing, 0.0);
  fd::ContactLaw<2, Law, Rule> law(model(k_n, gamma_n), 0.0, 1e-3, 1e-3);
  const Vec<2> dx = b.x[0] - b.x[1];
  Vec<2> xi = Vec<2>::Zero(), ft;
  Spin<2> tq;
  Real worst = 0, fn = -1;
  const Vec<2> force =
      fd::pair_contact<Law, false>(law, b.arrays(), 0, 1, dx, dx.squaredNorm(), xi, {0.0, 0.0}, worst, fn, tq, ft);
  EXPECT_DOUBLE_EQ(force[0], -fn);  // n points from body 1 to body 0, which is on the left
  EXPECT_EQ(force[1], 0.0);
  return fn;
}

TEST(DemLaws, TestLawForceThroughTheContactKernel) {
  const Real k = 10.0, g = 0.5;
  for (const Real overlap : {0.05, 0.1, 0.2})
    for (const Real closing : {0.0, 0.2, -0.2}) {
      // vn = (v_0 - v_1) . n = -closing; damping -gamma vn.
      const Real expected = std::max(0.0, (k * overlap - kCohesion) + g * closing);
      const Real got = kernel_normal<CohesiveLinearLaw, ZeroForceRule::Attractive>(k, g, overlap, closing);
      EXPECT_NEAR(got, expected, 1e-12)
          << overlap << " " << closing;
      const Real linear = kernel_normal<fd::LinearLaw, ZeroForceRule::Attractive>(k, g, overlap, closing);
      if (expected > 0) EXPECT_NEAR(linear - expected, kCohesion, 1e-12);
    }
  // Below x0 = c / k_n = 0.03 the pull exceeds the spring: no force under
  // either rule, where the linear law pushes.
  EXPECT_EQ((kernel_normal<CohesiveLinearLaw, ZeroForceRule::Attractive>(k, 0.0, 0.02, 0.0)), 0.0);
  EXPECT_EQ((kernel_normal<CohesiveLinearLaw, ZeroForceRule::Literal>(k, 0.0, 0.02, 0.0)), 0.0);
  EXPECT_GT((kernel_normal<fd::LinearLaw, ZeroForceRule::Literal>(k, 0.0, 0.02, 0.0)), 0.0);
  // Literal rule: damping larger than the (reduced) elastic force zeroes it.
  EXPECT_EQ((kernel_normal<CohesiveLinearLaw, ZeroForceRule::Literal>(k, g, 0.05, 1.0)), 0.0);
  EXPECT_GT((kernel_normal<CohesiveLinearLaw, ZeroForceRule::Attractive>(k, g, 0.05, 1.0)), 0.0);
}

// A head-on collision stepped with velocity Verlet through pair_contact_add
// (the one-thread loop's kernel): its duration, largest overlap and exit
// speed are the test law's closed form.
TEST(DemLaws, TestLawCollisionThroughTheContactKernel) {
  const Real k = 50.0, speed = 0.4, reduced = 0.5;
  const Real t_el = CohesiveLinearLaw::collision_time(k, reduced, speed);
  const Real dt = t_el / 20000.0;
  TwoBodies b;
  b.x[0] = Vec<2>(-0.5, 0.0);  // just touching
  b.x[1] = Vec<2>(0.5, 0.0);
  b.v[0] = Vec<2>(0.5 * speed, 0.0);
  b.v[1] = Vec<2>(-0.5 * speed, 0.0);
  fd::ContactLaw<2, CohesiveLinearLaw, ZeroForceRule::Attractive> law(model(k, 0.0), 0.0, dt, dt);
  auto forces = [&] {
    b.f = {Vec<2>::Zero(), Vec<2>::Zero()};
    const Vec<2> dx = b.x[0] - b.x[1];
    const Real r2 = dx.squaredNorm();
    if (r2 >= 1.0) return;
    Vec<2> xi = Vec<2>::Zero();
    Real worst = 0, fn = 0;
    fd::pair_contact_add<CohesiveLinearLaw, false>(law, b.arrays(), 0, 1, dx, r2, xi, {0.0, 0.0}, worst, fn);
  };
  forces();
  Real t = 0, max_overlap = 0;
  for (long step = 0; step < 200000; ++step) {
    for (int p = 0; p < 2; ++p) {
      b.v[p] += 0.5 * dt * b.f[p];
      b.x[p] += dt * b.v[p];
    }
    forces();
    for (int p = 0; p < 2; ++p) b.v[p] += 0.5 * dt * b.f[p];
    t += dt;
    const Real gap = (b.x[1] - b.x[0]).norm();
    max_overlap = std::max(max_overlap, 1.0 - gap);
    if (gap >= 1.0) break;
  }
  EXPECT_NEAR(t / t_el, 1.0, 1e-3);
  EXPECT_NEAR(max_overlap / CohesiveLinearLaw::collision_overlap(k, reduced, speed), 1.0, 1e-4);
  EXPECT_NEAR((b.v[0] - b.v[1])[0] / -speed, 1.0, 1e-4);  // undamped: the bodies leave at the speed they met
}

// The choice generated from a list picks a law by its id: from a list with
// the test law, and not from the library's, which refuses it by name.
TEST(DemLaws, ChoiceGeneratedFromTheList) {
  std::string picked;
  EXPECT_TRUE(fd::with_law_in(CohesiveLinearLaw::id, [&](auto law) { picked = decltype(law)::name; }, TestLaws{}));
  EXPECT_EQ(picked, "cohesive-linear");
  EXPECT_TRUE(fd::with_law_in(NormalLaw::Hertz, [&](auto law) { picked = decltype(law)::name; }, TestLaws{}));
  EXPECT_EQ(picked, "hertz");
  int calls = 0;
  EXPECT_FALSE(fd::with_law(CohesiveLinearLaw::id, [&](auto) { ++calls; }));
  EXPECT_EQ(calls, 0);
  ContactModel m = model(1.0, 0.0);
  m.law = CohesiveLinearLaw::id;
  try {
    validate(m);
    ADD_FAILURE() << "a law outside the list was accepted";
  } catch (const forcenet::InputError& e) {
    EXPECT_EQ(std::string(e.what()), "contact model: law = 100 is not linear or hertz");
  }
  EXPECT_EQ(law_name(CohesiveLinearLaw::id), "law 100");
  EXPECT_THROW(make_units(MaterialParameters{}, CohesiveLinearLaw::id), forcenet::InputError);
  EXPECT_EQ(fd::law_names(), "linear or hertz");
}

// Every law of the library: the energy is the integral of the force, the
// time-step stiffness its derivative, the name parses back, and the public
// functions read the same members.
template <class Law>
void check_members(Real k_n) {
  SCOPED_TRACE(Law::name);
  for (const Real x : {0.01, 0.05, 0.2}) {
    const Real h = 1e-6 * x;
    const Real force = Law::elastic(k_n, x, Law::root(x));
    EXPECT_NEAR((Law::energy(k_n, x + h) - Law::energy(k_n, x - h)) / (2 * h) / force, 1.0, 1e-7);
    const Real slope = (Law::elastic(k_n, x + h, Law::root(x + h)) - Law::elastic(k_n, x - h, Law::root(x - h))) /
                       (2 * h);
    EXPECT_NEAR(Law::stiffness(k_n, Law::root(x)) / slope, 1.0, 1e-7);
    EXPECT_NEAR(Law::root(x) / std::pow(x, Law::beta), 1.0, 1e-14);
  }
}

template <class Law>
void check_law(Real k_n) {
  check_members<Law>(k_n);
  SCOPED_TRACE(Law::name);
  EXPECT_EQ(parse_law(Law::name), Law::id);
  EXPECT_EQ(law_name(Law::id), Law::name);
  EXPECT_EQ(law_beta(Law::id), Law::beta);
  EXPECT_EQ(elastic_duration(Law::id, k_n, 0.5, 0.1), Law::collision_time(k_n, 0.5, 0.1));
  // The undamped collision of the closed form against the fine-step solver.
  const CollisionResult r = solve_collision(Law::id, ZeroForceRule::None, k_n, 0.0, 0.5, 0.1);
  EXPECT_NEAR(r.duration / Law::collision_time(k_n, 0.5, 0.1), 1.0, 1e-6);
  EXPECT_NEAR(r.max_overlap / Law::collision_overlap(k_n, 0.5, 0.1), 1.0, 1e-6);
}

TEST(DemLaws, LibraryLawsAreConsistent) {
  int count = 0;
  fd::for_each_law([&](auto law) {
    check_law<decltype(law)>(100.0);
    ++count;
  });
  EXPECT_EQ(count, 2);
  check_members<CohesiveLinearLaw>(100.0);
}

}  // namespace
