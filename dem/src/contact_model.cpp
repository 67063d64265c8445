#include "forcenet/dem/contact_model.hpp"

#include "contact_laws.hpp"
#include "message_format.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>

#include "forcenet/error.hpp"

namespace forcenet::dem {

std::string rule_name(ZeroForceRule rule) {
  switch (rule) {
    case ZeroForceRule::Attractive: return "attractive";
    case ZeroForceRule::Literal: return "literal";
    case ZeroForceRule::None: return "none";
  }
  return "?";
}

ZeroForceRule parse_rule(const std::string& name) {
  if (name == "attractive") return ZeroForceRule::Attractive;
  if (name == "literal") return ZeroForceRule::Literal;
  if (name == "none") return ZeroForceRule::None;
  throw InputError("unknown zero-force rule '" + name + "' (expected attractive, literal or none)");
}

std::string spring_at_cap_name(SpringAtCap rule) {
  switch (rule) {
    case SpringAtCap::Rescale: return "rescale";
    case SpringAtCap::None: return "none";
    case SpringAtCap::Lammps: return "lammps";
  }
  return "?";
}

SpringAtCap parse_spring_at_cap(const std::string& name) {
  if (name == "rescale") return SpringAtCap::Rescale;
  if (name == "none") return SpringAtCap::None;
  if (name == "lammps") return SpringAtCap::Lammps;
  throw InputError("unknown spring-at-cap rule '" + name + "' (expected rescale, none or lammps)");
}

std::string slip_velocity_name(SlipVelocity slip) {
  switch (slip) {
    case SlipVelocity::Full: return "full";
    case SlipVelocity::Translational: return "translational";
  }
  return "?";
}

SlipVelocity parse_slip_velocity(const std::string& name) {
  if (name == "full") return SlipVelocity::Full;
  if (name == "translational") return SlipVelocity::Translational;
  throw InputError("unknown slip velocity '" + name + "' (expected full or translational)");
}

namespace {
using detail::number;
void check_non_negative(Real v, const char* name) {
  if (!std::isfinite(v) || v < 0)
    throw InputError(std::string("contact model: ") + name + " = " + number(v) + " must be finite and >= 0");
}
}  // namespace

void validate(const ContactModel& m) {
  detail::require_law(m.law, "contact model");
  detail::validate_parameters(m);
}

void detail::validate_parameters(const ContactModel& m) {
  if (m.rule != ZeroForceRule::Attractive && m.rule != ZeroForceRule::Literal && m.rule != ZeroForceRule::None)
    throw InputError("contact model: zero-force rule = " + std::to_string(static_cast<int>(m.rule)) +
                     " is not attractive, literal or none");
  if (!std::isfinite(m.k_n) || !(m.k_n > 0))
    throw InputError("contact model: k_n = " + number(m.k_n) + " must be finite and > 0");
  check_non_negative(m.gamma_n, "gamma_n");
  check_non_negative(m.k_t, "k_t");
  check_non_negative(m.gamma_t, "gamma_t");
  check_non_negative(m.mu, "mu");
  if (m.spring_at_cap != SpringAtCap::Rescale && m.spring_at_cap != SpringAtCap::None &&
      m.spring_at_cap != SpringAtCap::Lammps)
    throw InputError("contact model: spring-at-cap rule = " + std::to_string(static_cast<int>(m.spring_at_cap)) +
                     " is not rescale, none or lammps");
  if (m.slip != SlipVelocity::Full && m.slip != SlipVelocity::Translational)
    throw InputError("contact model: slip velocity = " + std::to_string(static_cast<int>(m.slip)) +
                     " is not full or translational");
  if (m.rule == ZeroForceRule::None)
    throw InputError("contact model: the zero-force rule 'none' lets contacts attract; the DEM runs "
                     "'attractive' or 'literal'");
}

namespace {
// The law of that id, or InputError naming the caller.
template <class F>
void with_known_law(const char* who, NormalLaw law, F&& f) {
  detail::require_law(law, who);
  detail::with_law(law, f);
}
}  // namespace

Real elastic_duration(NormalLaw law, Real k_n, Real m, Real v) {
  Real t = 0;
  with_known_law("elastic_duration", law, [&](auto l) { t = decltype(l)::collision_time(k_n, m, v); });
  return t;
}

namespace {
// Empty when the bodies do not separate within 100 elastic durations
// (overdamped: they come to rest in contact).
template <class Law>
std::optional<CollisionResult> try_collision(ZeroForceRule rule, Real k_n, Real gamma_n, Real m, Real v) {
  // Overlap x and closing speed u = dx/dt; repulsive force f = k x^delta + gamma x^nu u.
  auto accel = [&](Real x, Real u) {
    const Real xp = x > 0 ? x : 0;
    const Real root = Law::root(xp);
    const Real elastic = Law::elastic(k_n, xp, root);
    const Real damping = gamma_n * root * u;
    Real f = elastic + damping;
    if (rule == ZeroForceRule::Attractive) f = f > 0 ? f : 0;
    else if (rule == ZeroForceRule::Literal && elastic < std::abs(damping)) f = 0;
    return -f / m;
  };
  const Real t_el = Law::collision_time(k_n, m, v);
  const Real h = t_el / 20000.0;
  Real x = 0, u = v, t = 0;
  CollisionResult r;
  for (long step = 0; step < 2000000; ++step) {
    const Real k1x = u, k1u = accel(x, u);
    const Real k2x = u + 0.5 * h * k1u, k2u = accel(x + 0.5 * h * k1x, u + 0.5 * h * k1u);
    const Real k3x = u + 0.5 * h * k2u, k3u = accel(x + 0.5 * h * k2x, u + 0.5 * h * k2u);
    const Real k4x = u + h * k3u, k4u = accel(x + h * k3x, u + h * k3u);
    const Real xn = x + h / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x);
    const Real un = u + h / 6.0 * (k1u + 2 * k2u + 2 * k3u + k4u);
    if (xn > r.max_overlap) r.max_overlap = xn;
    if (step > 0 && xn <= 0) {
      // Interpolate linearly to the crossing x = 0.
      const Real frac = x / (x - xn);
      r.duration = t + frac * h;
      r.restitution = -(u + frac * (un - u)) / v;
      return r;
    }
    x = xn;
    u = un;
    t += h;
  }
  return std::nullopt;
}
}  // namespace

namespace {
void check_collision(const char* who, Real k_n, Real m, Real v) {
  const Real values[3] = {k_n, m, v};
  const char* names[3] = {"k_n", "reduced mass", "impact speed"};
  for (int k = 0; k < 3; ++k)
    if (!(values[k] > 0) || !std::isfinite(values[k]))
      throw InputError(std::string(who) + ": " + names[k] + " = " + number(values[k]) + " must be finite and > 0");
}
}  // namespace

CollisionResult solve_collision(NormalLaw law, ZeroForceRule rule, Real k_n, Real gamma_n, Real m, Real v) {
  check_collision("solve_collision", k_n, m, v);
  if (!(gamma_n >= 0) || !std::isfinite(gamma_n))
    throw InputError("solve_collision: gamma_n = " + number(gamma_n) + " must be finite and >= 0");
  std::optional<CollisionResult> r;
  with_known_law("solve_collision", law, [&](auto l) { r = try_collision<decltype(l)>(rule, k_n, gamma_n, m, v); });
  if (r) return *r;
  throw Error("solve_collision: the bodies did not separate within 100 elastic collision times (overdamped)");
}

namespace {
template <class Law>
Real calibrate(ZeroForceRule rule, Real k_n, Real e, Real m, Real v) {
  auto rest = [&](Real g) {
    const auto r = try_collision<Law>(rule, k_n, g, m, v);
    return r ? r->restitution : 0.0;
  };
  // Natural damping scale: the rate that makes the damping force comparable
  // to the elastic one over one elastic duration.
  const Real t_el = Law::collision_time(k_n, m, v);
  const Real g0 = m / (t_el * Law::root(Law::collision_overlap(k_n, m, v)));
  // Scan upward on a geometric grid for the first gamma with e(gamma) <= e.
  // Under the literal rule e(gamma) is not monotone: it has a minimum (about
  // 0.69 for the linear law) and rises again, so stop once past it.
  Real lo = 0, hi = g0 * 1e-3;
  Real smallest = 1;
  for (int scans = 0;; ++scans) {
    const Real r = rest(hi);
    if (r <= e) break;
    smallest = std::min(smallest, r);
    if (r > smallest + 0.02 || scans > 80) {
      char buf[256];
      std::snprintf(buf, sizeof buf,
                    "restitution %.4g is not reachable under the '%s' zero-force rule (the smallest is about %.3g)",
                    e, rule_name(rule).c_str(), smallest);
      throw InputError(buf);
    }
    lo = hi;
    hi *= 1.5;
  }
  for (int it = 0; it < 200 && hi - lo > 1e-10 * hi; ++it) {
    const Real mid = 0.5 * (lo + hi);
    if (rest(mid) > e) lo = mid;
    else hi = mid;
  }
  return 0.5 * (lo + hi);
}
}  // namespace

Real calibrate_gamma_n(NormalLaw law, ZeroForceRule rule, Real k_n, Real e, Real m, Real v) {
  if (!(e > 0) || !(e <= 1))
    throw InputError("coefficient of restitution e = " + number(e) + " must lie in (0, 1]");
  if (e == 1) return 0;
  check_collision("calibrate_gamma_n", k_n, m, v);
  Real gamma = 0;
  with_known_law("calibrate_gamma_n", law, [&](auto l) { gamma = calibrate<decltype(l)>(rule, k_n, e, m, v); });
  return gamma;
}

ContactModel make_contact_model(const ModelSpec& spec, const Units& units) {
  detail::require_law(spec.law, "model");
  if (spec.law != units.law)
    throw InputError("model: law " + law_name(spec.law) + " does not match the units, made for " + law_name(units.law));
  if (!std::isfinite(spec.mu) || spec.mu < 0)
    throw InputError("friction coefficient mu = " + number(spec.mu) + " must be finite and >= 0");
  if (!(spec.restitution > 0) || !(spec.restitution <= 1))
    throw InputError("coefficient of restitution e = " + number(spec.restitution) + " must lie in (0, 1]");
  if (!(spec.calibration_speed > 0) || !std::isfinite(spec.calibration_speed))
    throw InputError("calibration speed = " + number(spec.calibration_speed) + " (in v0) must be finite and > 0");
  if (!(spec.kt_over_kn >= 0) || !std::isfinite(spec.kt_over_kn))
    throw InputError("k_t/k_n = " + number(spec.kt_over_kn) + " must be finite and >= 0");
  if (!(spec.gammat_over_gamman >= 0) || !std::isfinite(spec.gammat_over_gamman))
    throw InputError("gamma_t/gamma_n = " + number(spec.gammat_over_gamman) + " must be finite and >= 0");
  if (!std::isfinite(units.k_n) || !(units.k_n > 0) || !std::isfinite(units.v0) || !(units.v0 > 0))
    throw InputError("model: the units have k_n = " + number(units.k_n) + " and v0 = " + number(units.v0) +
                     "; both must be finite and > 0 (use make_units)");
  ContactModel m;
  m.law = spec.law;
  m.rule = spec.rule;
  m.k_n = units.k_n;
  m.gamma_n = calibrate_gamma_n(spec.law, spec.rule, units.k_n, spec.restitution, 0.5,
                                spec.calibration_speed * units.v0);
  m.k_t = spec.kt_over_kn * m.k_n;
  m.gamma_t = spec.gammat_over_gamman * m.gamma_n;
  m.mu = spec.mu;
  validate(m);
  return m;
}

WallMaterial plexiglass() { return {"plexiglass", 3.0e9, 0.37}; }

WallMaterial parse_wall_material(const std::string& name) {
  if (name == "plexiglass") return plexiglass();
  throw InputError("unknown wall material '" + name + "' (expected plexiglass)");
}

ContactModel make_wall_contact_model(const ModelSpec& spec, const Units& units, const MaterialParameters& particles,
                                     const WallMaterial& wall) {
  const ContactModel pair = make_contact_model(spec, units);  // checks spec and units
  const Real y = particles.young_modulus, s = particles.poisson_ratio;
  const Real yw = wall.young_modulus, sw = wall.poisson_ratio;
  if (!std::isfinite(yw) || !(yw > 0))
    throw InputError("wall material " + wall.name + ": Young's modulus = " + number(yw) + " Pa must be finite and > 0");
  if (!std::isfinite(sw) || !(sw > -1) || !(sw <= 0.5))
    throw InputError("wall material " + wall.name + ": Poisson ratio = " + number(sw) + " must lie in (-1, 0.5]");
  if (!std::isfinite(y) || !(y > 0) || !std::isfinite(s) || !(s > -1) || !(s <= 0.5))
    throw InputError("wall contact model: the particles' Y = " + number(y) + " Pa and sigma = " + number(s) +
                     " must be finite, Y > 0 and sigma in (-1, 0.5]");
  // Effective moduli: two particles, and a particle on the wall.
  const Real e_pp = y / (2 * (1 - s * s));
  const Real e_pw = 1 / ((1 - s * s) / y + (1 - sw * sw) / yw);
  // Radii of curvature at the contact, in d: two mean spheres, a sphere on a plane.
  const Real r_pp = 0.25, r_pw = 0.5;
  const Real beta = law_beta(spec.law);
  ContactModel m = pair;
  m.k_n = pair.k_n * (e_pw / e_pp) * std::pow(r_pw / r_pp, beta);
  m.gamma_n = calibrate_gamma_n(spec.law, spec.rule, m.k_n, spec.restitution, 1.0, spec.calibration_speed * units.v0);
  m.k_t = spec.kt_over_kn * m.k_n;
  m.gamma_t = spec.gammat_over_gamman * m.gamma_n;
  validate(m);
  return m;
}

}  // namespace forcenet::dem
