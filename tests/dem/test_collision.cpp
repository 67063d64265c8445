// Binary collisions: the fine-step solver against the closed form, the
// calibration of gamma_n, and the DEM integrators against both.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dem_test_support.hpp"
#include "forcenet/dem/units.hpp"
#include "forcenet/error.hpp"

using namespace demtest;

namespace {
constexpr Real kPi = std::numbers::pi;
const Real kLinearK = kPi * kPi;  // k_n of the linear law in simulation units
}  // namespace

TEST(DemCollision, SolverMatchesDampedOscillator) {
  // Without clipping the linear collision is m x'' = -k x - gamma x' until x
  // returns to 0: duration pi / omega_d, e = exp(-c pi / (2 omega_d)), c = gamma / m.
  // RK4 with 20000 steps is accurate to ~1e-12; the end is interpolated
  // linearly (error ~h^2 ~ 1e-9), so 1e-7 is a safe tolerance.
  const Real m = 0.5, gamma = 0.9;
  const Real w0 = std::sqrt(kLinearK / m), c = gamma / m, wd = std::sqrt(w0 * w0 - c * c / 4);
  const auto r = solve_collision(NormalLaw::Linear, ZeroForceRule::None, kLinearK, gamma, m, 1e-4);
  EXPECT_NEAR(r.duration, kPi / wd, 1e-7 * r.duration);
  EXPECT_NEAR(r.restitution, std::exp(-c * kPi / (2 * wd)), 1e-7);
}

TEST(DemCollision, ZeroForceReadingsAtTextbookDamping) {
  // gamma from the textbook e = exp(-c t_c / 2) with the elastic t_c, e = 0.5.
  // Reference values from an independent Python RK4 script (h = t_c / 20000):
  // 0.4913 (no clipping), 0.5433 (attractive forces clipped), 0.6970 (literal rule).
  const Real m = 0.5, t_el = kPi * std::sqrt(m / kLinearK);
  const Real gamma = -2 * std::log(0.5) / t_el * m;
  auto e = [&](ZeroForceRule rule) {
    return solve_collision(NormalLaw::Linear, rule, kLinearK, gamma, m, 1e-4).restitution;
  };
  EXPECT_NEAR(e(ZeroForceRule::None), 0.49130, 1e-4);
  EXPECT_NEAR(e(ZeroForceRule::Attractive), 0.54334, 1e-4);
  EXPECT_NEAR(e(ZeroForceRule::Literal), 0.69697, 1e-4);
}

TEST(DemCollision, CalibrationHitsTarget) {
  const Units lin = make_units(MaterialParameters{}, NormalLaw::Linear);
  const Units hz = make_units(MaterialParameters{}, NormalLaw::Hertz);
  for (Real e : {0.3, 0.5, 0.9}) {
    const Real g = calibrate_gamma_n(NormalLaw::Linear, ZeroForceRule::Attractive, lin.k_n, e, 0.5, lin.v0);
    EXPECT_NEAR(solve_collision(NormalLaw::Linear, ZeroForceRule::Attractive, lin.k_n, g, 0.5, lin.v0).restitution, e, 1e-8);
    const Real gh = calibrate_gamma_n(NormalLaw::Hertz, ZeroForceRule::Attractive, hz.k_n, e, 0.5, hz.v0);
    EXPECT_NEAR(solve_collision(NormalLaw::Hertz, ZeroForceRule::Attractive, hz.k_n, gh, 0.5, hz.v0).restitution, e, 1e-8);
  }
  // Under the literal rule e(gamma) has a minimum near 0.69: 0.5 is unreachable.
  EXPECT_THROW(calibrate_gamma_n(NormalLaw::Linear, ZeroForceRule::Literal, lin.k_n, 0.5, 0.5, lin.v0),
               forcenet::InputError);
  EXPECT_THROW(calibrate_gamma_n(NormalLaw::Linear, ZeroForceRule::Attractive, lin.k_n, 1.5, 0.5, lin.v0),
               forcenet::InputError);
}

TEST(DemCollision, HertzRestitutionDependsOnSpeed) {
  // The x^(1/2) damping makes e fall with impact speed (documented in docs/dem.md).
  const Units hz = make_units(MaterialParameters{}, NormalLaw::Hertz);
  const Real g = calibrate_gamma_n(NormalLaw::Hertz, ZeroForceRule::Attractive, hz.k_n, 0.5, 0.5, hz.v0);
  const Real slow = solve_collision(NormalLaw::Hertz, ZeroForceRule::Attractive, hz.k_n, g, 0.5, 0.1 * hz.v0).restitution;
  const Real fast = solve_collision(NormalLaw::Hertz, ZeroForceRule::Attractive, hz.k_n, g, 0.5, 10 * hz.v0).restitution;
  EXPECT_GT(slow, 0.6);
  EXPECT_LT(fast, 0.4);
}

class DemHeadOn : public ::testing::TestWithParam<IntegratorKind> {};

TEST_P(DemHeadOn, LinearDampedMatchesSolver) {
  // Two unit masses (reduced mass 1/2), e = 0.5 calibrated under the attractive
  // rule. dt = t_c / 700: both integrators are first order in the damping
  // term, so the restitution error is ~c dt ~ 1e-3; tolerance 3e-3.
  const Units lin = make_units(MaterialParameters{}, NormalLaw::Linear);
  const Real g = calibrate_gamma_n(NormalLaw::Linear, ZeroForceRule::Attractive, lin.k_n, 0.5, 0.5, lin.v0);
  const auto exact = solve_collision(NormalLaw::Linear, ZeroForceRule::Attractive, lin.k_n, g, 0.5, lin.v0);
  const auto r = head_on(model(NormalLaw::Linear, lin.k_n, g), lin.v0, 1e-3, GetParam());
  EXPECT_NEAR(r.restitution, 0.5, 3e-3);
  EXPECT_NEAR(r.duration / exact.duration, 1.0, 3e-3);
}

TEST_P(DemHeadOn, HertzElasticDurationAndEnergy) {
  // No damping: duration zeta(0.5) x_max / v in closed form, energy conserved.
  // dt = t_c / 1500; the start and end are interpolated, the duration error
  // is a few dt^2 terms: 1e-3 relative. Energy: the contact is smooth enough
  // that the symplectic / 4th-order schemes keep it to 1e-5.
  const Units hz = make_units(MaterialParameters{}, NormalLaw::Hertz);
  const Real expected = elastic_duration(NormalLaw::Hertz, hz.k_n, 0.5, hz.v0);
  const auto r = head_on(model(NormalLaw::Hertz, hz.k_n, 0.0), hz.v0, expected / 1500, GetParam());
  EXPECT_NEAR(r.duration / expected, 1.0, 1e-3);
  EXPECT_NEAR(r.restitution, 1.0, 1e-5);
  EXPECT_NEAR(r.energy_ratio, 1.0, 1e-5);
}

TEST_P(DemHeadOn, HertzDampedMatchesCalibration) {
  const Units hz = make_units(MaterialParameters{}, NormalLaw::Hertz);
  const Real g = calibrate_gamma_n(NormalLaw::Hertz, ZeroForceRule::Attractive, hz.k_n, 0.5, 0.5, hz.v0);
  const auto exact = solve_collision(NormalLaw::Hertz, ZeroForceRule::Attractive, hz.k_n, g, 0.5, hz.v0);
  const auto r = head_on(model(NormalLaw::Hertz, hz.k_n, g), hz.v0, exact.duration / 1000, GetParam());
  EXPECT_NEAR(r.restitution, 0.5, 3e-3);
  EXPECT_NEAR(r.duration / exact.duration, 1.0, 3e-3);
}

INSTANTIATE_TEST_SUITE_P(Integrators, DemHeadOn, ::testing::Values(IntegratorKind::Verlet, IntegratorKind::Gear),
                         [](const auto& info) { return integrator_name(info.param); });
