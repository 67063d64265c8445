// Start-up checks (docs/dem.md, "Input validation"): the time-step bound of
// the contact model and the initial state a run may start from.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "forcenet/dem/simulation.hpp"
#include "forcenet/error.hpp"
#include "contact_laws.hpp"
#include "message_format.hpp"
#include "pair_sweep.hpp"

namespace forcenet::dem {

using detail::number;
using detail::point;
using detail::wall_name;

template <int D>
TimeStepBound Simulation<D>::time_step_bound() const {
  if (bodies_.radius.empty()) throw InputError("the simulation has no particles");
  TimeStepBound b;
  detail::with_law(options_.model.law, [&](auto law) { b = time_step_bound_of<decltype(law)>(); });
  return b;
}

template <int D>
template <class Law>
TimeStepBound Simulation<D>::time_step_bound_of() const {
  const auto& m = options_.model;
  const auto& o = options_;
  TimeStepBound b;
  // The stiffest contact at the largest overlap the run tolerates (the
  // blow-up limit), between the two lightest particles: a harmonic
  // oscillator of frequency omega, which velocity Verlet integrates stably
  // for omega dt < 2. We ask omega dt <= 1, a factor 2 for the several
  // contacts a particle has in a packing (their stiffnesses add).
  const Real m_min = *std::min_element(bodies_.mass.begin(), bodies_.mass.end());
  const Real r_min = *std::min_element(bodies_.radius.begin(), bodies_.radius.end());
  const Real reduced = bodies_.radius.size() > 1 ? 0.5 * m_min : m_min;
  const Real x_ref = o.max_overlap_fraction * 2 * r_min;
  const Real root = Law::root(x_ref);
  const Real k_eff = Law::stiffness(m.k_n, root);  // dF/dx of the elastic force
  b.reference_overlap = x_ref;
  b.omega = std::sqrt(k_eff / reduced);
  b.elastic = 1.0 / b.omega;
  b.damping = std::numeric_limits<Real>::infinity();
  // Viscous damping: with damping_limit > 0 every contact's rate c / m_eff
  // is capped at damping_limit / dt, so it cannot destabilise the step. With
  // the cap off the rate at the reference overlap must satisfy rate dt <= 2,
  // the bound of velocity Verlet for x' = -rate x (the half-step velocity
  // is multiplied by 1 - rate dt per step); the tangential rate includes
  // rotation (1/m + R^2/I per body).
  if (o.damping_limit == 0) {
    Real rate = m.gamma_n * root / reduced;
    if (m.friction() && m.gamma_t > 0) {
      Real worst = 0;
      for (std::size_t p = 0; p < bodies_.radius.size(); ++p) worst = std::max(worst, bodies_.inv_mass[p] + bodies_.lever[p]);
      rate = std::max(rate, m.gamma_t * root * (bodies_.radius.size() > 1 ? 2 * worst : worst));
    }
    b.damping_rate = rate;
    if (rate > 0) b.damping = 2.0 / rate;
  }
  b.dt_max = std::min(b.elastic, b.damping);
  if (b.damping < b.elastic) {
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "damping_limit = 0 leaves the damping uncapped: rate gamma x^nu / m_eff = %.4g at overlap %.4g, "
                  "rate dt <= 2 needs dt <= %.4g",
                  b.damping_rate, x_ref, b.damping);
    b.reason = buf;
  } else {
    b.reason = Law::step_reason(k_eff, x_ref, o.max_overlap_fraction, reduced, b.elastic);
  }
  return b;
}

template <int D>
void Simulation<D>::validate_initial_state() const {
  if (bodies_.radius.empty()) throw InputError("the simulation has no particles");
  const auto& o = options_;
  const TimeStepBound b = time_step_bound();
  if (b.omega * o.dt > 1.0 || b.damping_rate * o.dt > 2.0) {
    char buf[768];
    std::snprintf(buf, sizeof buf, "dt = %.4g tau_c is above the stability bound %.4g tau_c of this contact model (%s)",
                  o.dt, b.dt_max, b.reason.c_str());
    throw InputError(buf);
  }
  const Real tol = o.initial_overlap_tolerance;
  const std::size_t n = bodies_.radius.size();
  for (std::size_t p = 0; p < n; ++p)
    for (int w = 0; w < 2 * D; ++w) {
      if (!wall_enabled(w)) continue;
      const int a = w / 2;
      const bool upper = w & 1;
      const Real dist = upper ? walls_.hi[a] - motion_.x[p][a] : motion_.x[p][a] - walls_.lo[a];
      const std::string who = "particle " + std::to_string(p) + " at " + point<D>(motion_.x[p]);
      if (!(dist > 0))
        throw InputError(who + " is outside the box: its centre is beyond the wall " + wall_name(w) + " at " +
                         number(upper ? walls_.hi[a] : walls_.lo[a]));
      const Real overlap = bodies_.radius[p] - dist;
      if (overlap > tol * 2 * bodies_.radius[p])
        throw InputError(who + " crosses the wall " + wall_name(w) + ": overlap " + number(overlap) + " is " +
                         number(overlap / (2 * bodies_.radius[p])) + " of its diameter, above initial_overlap_tolerance " +
                         number(tol));
    }
  std::size_t bad = 0;
  std::uint32_t bi = 0, bj = 0;
  Real worst = -1;
  detail::for_touching_pairs<D>(motion_.x, bodies_.radius, [&](std::uint32_t i, std::uint32_t j, Real d2) {
    const Real dij = bodies_.radius[i] + bodies_.radius[j];
    const Real fraction = (dij - std::sqrt(d2)) / dij;
    if (!(fraction > tol)) return;
    ++bad;
    if (fraction > worst || (fraction == worst && (i < bi || (i == bi && j < bj)))) {
      worst = fraction;
      bi = i;
      bj = j;
    }
  });
  if (bad > 0) {
    const Real dij = bodies_.radius[bi] + bodies_.radius[bj];
    throw InputError("particles " + std::to_string(bi) + " and " + std::to_string(bj) + " overlap by " +
                     number(worst * dij) + " = " + number(worst) + " of their contact distance " + number(dij) +
                     ", above initial_overlap_tolerance " + number(tol) +
                     (bad > 1 ? " (the worst of " + std::to_string(bad) + " such pairs)" : std::string()));
  }
}

template TimeStepBound Simulation<2>::time_step_bound() const;
template TimeStepBound Simulation<3>::time_step_bound() const;
template void Simulation<2>::validate_initial_state() const;
template void Simulation<3>::validate_initial_state() const;

}  // namespace forcenet::dem
