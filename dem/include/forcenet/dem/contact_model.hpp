// The contact law of the paper (Eq. 1 and the Cundall-Strack friction) in
// simulation units, and the calibration of the normal damping gamma_n from a
// coefficient of restitution by a fine-step solution of the binary collision.
#pragma once

#include <string>

#include "forcenet/dem/types.hpp"
#include "forcenet/dem/units.hpp"

namespace forcenet::dem {

// How "F_n = 0 when |damping| > |elastic|" (paper, Eq. 1) is read.
//   Attractive: the net normal force is clipped at zero, so a contact never
//     pulls; during loading (damping and elasticity both repulsive) nothing
//     is changed. forcenet's default (docs/dem.md says why).
//   Literal: the force is zero whenever the damping term is larger in
//     magnitude than the elastic one, during loading too.
//   None: no clipping (the textbook damped oscillator); only for the
//     collision solver below, to compare against the closed form.
enum class ZeroForceRule { Attractive, Literal, None };

std::string rule_name(ZeroForceRule rule);
ZeroForceRule parse_rule(const std::string& name);  // "attractive", "literal", "none"

// Everything a contact needs, in simulation units (units.hpp). Walls use the
// same law and constants (paper, Sec. II).
struct ContactModel {
  NormalLaw law = NormalLaw::Hertz;
  ZeroForceRule rule = ZeroForceRule::Attractive;
  Real k_n = 0;      // F_el = k_n x^delta
  Real gamma_n = 0;  // F_damp = gamma_n x^nu m_bar v_n (m_bar = 1 in these units)
  Real k_t = 0;      // Cundall-Strack spring: -k_t x^beta xi'
  Real gamma_t = 0;  // tangential damping: -gamma_t x^nu m_bar v_t
  Real mu = 0;       // Coulomb cap |F_t| <= mu |F_n|; 0 switches friction (and rotation) off

  bool friction() const noexcept { return mu > 0; }
};

// Throws InputError naming the bad field (negative stiffness or damping,
// non-finite values, the None rule, which the DEM does not run).
void validate(const ContactModel& model);

// One head-on collision of two bodies under the normal law alone, solved
// with fine steps (RK4, 20000 steps per elastic collision time): the
// restitution v_out / v_in, the contact duration and the largest overlap.
struct CollisionResult {
  Real restitution = 0;
  Real duration = 0;
  Real max_overlap = 0;
};
// reduced_mass: m_i m_j / (m_i + m_j) (1/2 for two mean particles, 1 for a
// mean particle on a wall); impact_speed > 0 is the approach speed.
CollisionResult solve_collision(NormalLaw law, ZeroForceRule rule, Real k_n, Real gamma_n,
                                Real reduced_mass, Real impact_speed);

// Elastic duration of that collision in closed form: pi sqrt(m/k) (linear),
// zeta(0.5) x_max / v with x_max = (5 m v^2 / (4 k))^(2/5) (Hertz).
Real elastic_duration(NormalLaw law, Real k_n, Real reduced_mass, Real impact_speed);

// gamma_n giving restitution e in that collision, found by bracketing and
// bisection on solve_collision (relative accuracy 1e-10 in gamma). Throws
// InputError if e is outside (0, 1] or not reachable under the rule.
Real calibrate_gamma_n(NormalLaw law, ZeroForceRule rule, Real k_n, Real restitution,
                       Real reduced_mass, Real impact_speed);

// Parameters that fix a paper model: law, units, e, mu. The restitution is
// calibrated for two mean particles (reduced mass 1/2) colliding at relative
// speed calibration_speed (in v0 units; matters for Hertz only).
struct ModelSpec {
  NormalLaw law = NormalLaw::Hertz;
  ZeroForceRule rule = ZeroForceRule::Attractive;
  Real restitution = 0.5;
  Real mu = 0.5;
  Real calibration_speed = 1.0;  // impact speed / v0
  Real kt_over_kn = 6.0 / 7.0;
  Real gammat_over_gamman = 1.0;
};
ContactModel make_contact_model(const ModelSpec& spec, const Units& units);

}  // namespace forcenet::dem
