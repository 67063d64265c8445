#include "forcenet/dem/units.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <optional>

#include "contact_laws.hpp"
#include "forcenet/error.hpp"

namespace forcenet::dem {

Real law_beta(NormalLaw law) noexcept {
  Real beta = std::numeric_limits<Real>::quiet_NaN();
  detail::with_law(law, [&](auto l) { beta = decltype(l)::beta; });
  return beta;
}

Real zeta(Real beta) {
  return std::sqrt(std::numbers::pi) * std::tgamma(1.0 / (2.0 + beta)) /
         ((1.0 + 0.5 * beta) * std::tgamma((4.0 + beta) / (4.0 + 2.0 * beta)));
}

namespace {
void require_positive(Real value, const char* name) {
  if (!std::isfinite(value) || !(value > 0))
    throw InputError(std::string(name) + " must be positive and finite, got " + std::to_string(value));
}
}  // namespace

Units make_units(const MaterialParameters& m, NormalLaw law) {
  detail::require_law(law, "units");
  require_positive(m.young_modulus, "Young's modulus");
  require_positive(m.mean_diameter, "mean diameter");
  require_positive(m.mean_mass, "mean mass");
  require_positive(m.compression_speed, "compression speed");
  if (!std::isfinite(m.poisson_ratio) || m.poisson_ratio <= -1.0 || m.poisson_ratio > 0.5)
    throw InputError("Poisson ratio must lie in (-1, 0.5], got " + std::to_string(m.poisson_ratio));
  const Real beta = law_beta(law);
  Units u;
  u.law = law;
  u.length = m.mean_diameter;
  u.mass = m.mean_mass;
  const Real stiffness = 2.0 * m.young_modulus / (3.0 * (1.0 - m.poisson_ratio * m.poisson_ratio));
  u.k_n_si = stiffness * std::pow(m.mean_diameter, 1.0 - beta);
  // Paper, Sec. II: tau_c = zeta (1 + beta/2)^(1/(2+beta)) (m_bar / k_n)^(1/(2+beta)) v0^(-beta/(2+beta)),
  // where m_bar 3(1-sigma^2) / (2 Y d^(1-beta)) = m_bar / k_n.
  const Real p = 1.0 / (2.0 + beta);
  u.time = zeta(beta) * std::pow(1.0 + 0.5 * beta, p) * std::pow(m.mean_mass / u.k_n_si, p) *
           std::pow(m.compression_speed, -beta * p);
  u.force = u.mass * u.length / (u.time * u.time);
  u.k_n = u.k_n_si * std::pow(u.length, beta) * u.time * u.time / u.mass;
  u.v0 = m.compression_speed * u.time / u.length;
  return u;
}

std::string Units::describe() const {
  const char* delta_text = "?";
  detail::with_law(law, [&](auto l) { delta_text = decltype(l)::delta_text; });
  char buf[768];
  std::snprintf(buf, sizeof buf,
                "units (%s law): length d_ave = %.6g m, mass m_bar = %.6g kg, time tau_c = %.6g s, "
                "force m_bar d_ave/tau_c^2 = %.6g N\n"
                "  k_n = %.6g N/m^%s = %.6g in simulation units; v0 = %.6g d_ave/tau_c\n",
                law_name(law).c_str(), length, mass, time, force, k_n_si, delta_text, k_n, v0);
  return buf;
}

std::string law_name(NormalLaw law) {
  std::string name = "law " + std::to_string(static_cast<int>(law));  // no law of the list has this id
  detail::with_law(law, [&](auto l) { name = decltype(l)::name; });
  return name;
}

NormalLaw parse_law(const std::string& name) {
  std::optional<NormalLaw> found;
  detail::for_each_law([&](auto l) {
    if (name == decltype(l)::name) found = decltype(l)::id;
  });
  if (found) return *found;
  throw InputError("unknown normal force law '" + name + "' (expected " + detail::law_names() + ")");
}

}  // namespace forcenet::dem
