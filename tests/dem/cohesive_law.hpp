// A contact law that only the tests know: the linear law with a constant
// cohesive pull. test_contact_laws.cpp runs it through the contact kernel,
// test_law_simulation.cpp through a whole Simulation; no library file names
// it (its id is none of NormalLaw's named values).
#pragma once

#include <cmath>
#include <numbers>
#include <string>

#include "contact_laws.hpp"
#include "forcenet/dem/types.hpp"
#include "forcenet/dem/units.hpp"

namespace demtest {

using forcenet::dem::NormalLaw;
using forcenet::dem::Real;

// The pull, in simulation units of force.
inline constexpr Real kCohesion = 0.3;

// k_n x - c while the bodies touch. Under the attractive rule the net force
// is clipped at zero, so the pull only lowers the repulsion: bodies meeting
// at speed v fly on, force-free, to x0 = c / k_n, swing half a period of the
// linear spring about x0 and fly back out.
struct CohesiveLinearLaw {
  static constexpr NormalLaw id = static_cast<NormalLaw>(100);  // no library law has it
  static constexpr const char* name = "cohesive-linear";
  static constexpr const char* delta_text = "1";
  static constexpr Real beta = 0.0;
  static Real root(Real) noexcept { return 1.0; }
  static Real elastic(Real k_n, Real x, Real root) noexcept { return k_n * x * root - kCohesion; }
  static Real energy(Real k_n, Real x) noexcept { return 0.5 * k_n * x * x - kCohesion * x; }
  static Real stiffness(Real k_n, Real root) noexcept { return k_n * root; }
  static Real collision_overlap(Real k_n, Real m, Real v) { return kCohesion / k_n + v * std::sqrt(m / k_n); }
  static Real collision_time(Real k_n, Real m, Real v) {
    return 2 * kCohesion / k_n / v + std::numbers::pi * std::sqrt(m / k_n);
  }
  static std::string step_reason(Real k_eff, Real, Real, Real reduced, Real dt) {
    return "cohesive linear stiffness " + std::to_string(k_eff) + ", reduced mass " + std::to_string(reduced) +
           ": dt <= " + std::to_string(dt);
  }
};
static_assert(forcenet::dem::detail::NormalForceLaw<CohesiveLinearLaw>);

}  // namespace demtest
