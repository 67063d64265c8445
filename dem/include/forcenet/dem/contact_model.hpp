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

// What happens to the Cundall-Strack spring when the Coulomb cap acts on the
// tangential force (paper, Eq. 3: the force is capped; the spring is not
// mentioned). docs/dem.md, "Readings of the contact law".
//   Rescale: the spring is multiplied by the factor that brought the force
//     to the cap (forcenet's default).
//   None: the force is capped, the spring keeps the value it was integrated
//     to (the paper read literally; the spring can grow while sliding).
//   Lammps: the spring is set so that it alone gives the capped force once
//     the damping term is taken off, xi = -(F_t + c_t v_t) / (k_t x^beta),
//     the rule of LAMMPS's gran/hertz/history.
enum class SpringAtCap { Rescale, None, Lammps };
std::string spring_at_cap_name(SpringAtCap rule);
SpringAtCap parse_spring_at_cap(const std::string& name);  // "rescale", "none", "lammps"

// The relative velocity the tangential spring and damping see at a contact.
//   Full: v_i - v_j - (r_i w_i + r_j w_j) x n, the velocity of the contact
//     points (default).
//   Translational: v_i - v_j, the rotational term dropped (a reading of the
//     paper's v_t = v_ij - v_ij^n); the torques still turn the particles.
enum class SlipVelocity { Full, Translational };
std::string slip_velocity_name(SlipVelocity slip);
SlipVelocity parse_slip_velocity(const std::string& name);  // "full", "translational"

// Everything a contact needs, in simulation units (units.hpp). Walls use the
// same law and constants (paper, Sec. II) unless SimulationOptions::wall_model
// gives them their own.
struct ContactModel {
  NormalLaw law = NormalLaw::Hertz;
  ZeroForceRule rule = ZeroForceRule::Attractive;
  Real k_n = 0;      // F_el = k_n x^delta
  Real gamma_n = 0;  // F_damp = gamma_n x^nu m_bar v_n (m_bar = 1 in these units)
  Real k_t = 0;      // Cundall-Strack spring: -k_t x^beta xi'
  Real gamma_t = 0;  // tangential damping: -gamma_t x^nu m_bar v_t
  Real mu = 0;       // Coulomb cap |F_t| <= mu |F_n|; 0 switches friction (and rotation) off
  SpringAtCap spring_at_cap = SpringAtCap::Rescale;
  SlipVelocity slip = SlipVelocity::Full;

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

// The elastic constants of a wall material (SI).
struct WallMaterial {
  std::string name;
  Real young_modulus = 0;  // Y_w [Pa]
  Real poisson_ratio = 0;  // sigma_w
};
// The paper's walls (Sec. II: "material properties of a plexiglass"), PMMA:
// Y_w = 3.0 GPa, sigma_w = 0.37 (docs/dem.md, "Readings of the contact law",
// gives the sources and the range; the wall law hardly depends on them, as
// Y_w is 1e5 times the particles' Y).
WallMaterial plexiglass();
WallMaterial parse_wall_material(const std::string& name);  // "plexiglass"; InputError otherwise

// The contact law of a particle against a flat wall of `wall`, for
// SimulationOptions::wall_model: the paper's k_n scaled by the ratio of the
// particle-wall to the particle-particle Hertz constant, both for the mean
// diameter d,
//   k_w = k_n (E*_pw / E*_pp) (R_pw / R_pp)^beta,
//   E*_pp = Y / (2 (1 - sigma^2)),  E*_pw = 1 / ((1 - sigma^2) / Y + (1 - sigma_w^2) / Y_w),
//   R_pp = d / 4 (two spheres of diameter d),  R_pw = d / 2 (the wall's radius is infinite),
// so k_w = k_n 2^(1 + beta) / (1 + eps), eps = (1 - sigma_w^2) Y / ((1 - sigma^2) Y_w).
// gamma_n is calibrated so that a mean particle (reduced mass 1: the wall is
// infinitely heavy) hitting the wall at spec.calibration_speed v0 has
// restitution spec.restitution; k_t and gamma_t follow from spec's ratios,
// mu is spec's.
ContactModel make_wall_contact_model(const ModelSpec& spec, const Units& units, const MaterialParameters& particles,
                                     const WallMaterial& wall);

}  // namespace forcenet::dem
