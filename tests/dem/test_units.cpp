// Units and constants against the values worked out from the paper (FACTS).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "forcenet/dem/units.hpp"
#include "forcenet/error.hpp"

using namespace forcenet::dem;

TEST(DemUnits, ZetaMatchesPaper) {
  // zeta(0) = pi exactly (to round-off); the paper quotes zeta(0.5) = 2.94,
  // Gamma(0.4) = 2.218160, Gamma(0.9) = 1.068629 give 2.943275.
  EXPECT_NEAR(zeta(0.0), std::numbers::pi, 1e-12);
  EXPECT_NEAR(zeta(0.5), 2.943275, 2e-6);
}

TEST(DemUnits, StiffnessAndTimeScale) {
  // Independent hand calculation: k_n = 2Y/(3(1-s^2)) d^(1-beta); tau_c from
  // the zeta formula. Relative 1e-4: the reference values have 5 digits.
  const Units h = make_units(MaterialParameters{}, NormalLaw::Hertz);
  EXPECT_NEAR(h.k_n_si / 2745.6, 1.0, 1e-4);
  EXPECT_NEAR(h.time / 0.08375, 1.0, 1e-3);
  const Units l = make_units(MaterialParameters{}, NormalLaw::Linear);
  EXPECT_NEAR(l.k_n_si / 361.65, 1.0, 1e-4);
  EXPECT_NEAR(l.time / (std::numbers::pi * std::sqrt(3.0e-3 / l.k_n_si)), 1.0, 1e-12);
  // In simulation units the linear stiffness is pi^2 by construction.
  EXPECT_NEAR(l.k_n, std::numbers::pi * std::numbers::pi, 1e-9);
  // Hertz: a mass m_bar hitting a fixed Hertz spring at v0 lasts exactly tau_c.
  EXPECT_NEAR(zeta(0.5) * std::pow(1.25 * h.v0 * h.v0 / h.k_n, 0.4) / h.v0, 1.0, 1e-9);
}

TEST(DemUnits, RejectsNonPhysical) {
  MaterialParameters m;
  m.young_modulus = -1;
  EXPECT_THROW(make_units(m, NormalLaw::Hertz), forcenet::InputError);
  m = MaterialParameters{};
  m.poisson_ratio = 0.7;
  EXPECT_THROW(make_units(m, NormalLaw::Hertz), forcenet::InputError);
  EXPECT_THROW(parse_law("hooke"), forcenet::InputError);
}
