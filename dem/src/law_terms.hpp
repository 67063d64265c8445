// The law-dependent quantities outside the stepping loops (internal to
// dem/src): the elastic energy stored in the contacts and the time-step
// bound. Templates on the law, like the loops, so that a law's choice
// (dispatch_select.hpp) takes them along: potential_energy() and
// time_step_bound() call the copy of the simulation's law.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "contact_laws.hpp"
#include "forcenet/dem/simulation.hpp"
#include "pair_sweep.hpp"

namespace forcenet::dem {

template <int D>
template <class Law>
Real Simulation<D>::potential_energy_of() const {
  const auto& m = options_.model;
  const auto& mw = wall_model();
  auto normal = [&](Real x) { return Law::energy(m.k_n, x); };
  Real e = 0;
  detail::for_touching_pairs<D>(motion_.x, bodies_.radius, [&](std::uint32_t i, std::uint32_t j, Real d2) {
    e += normal(bodies_.radius[i] + bodies_.radius[j] - std::sqrt(d2));
  });
  const std::size_t n = bodies_.radius.size();
  for (std::size_t p = 0; p < n; ++p)
    for (int w = 0; w < 2 * D; ++w) {
      if (!wall_enabled(w)) continue;
      const int a = w / 2;
      const Real dist = (w & 1) ? walls_.hi[a] - motion_.x[p][a] : motion_.x[p][a] - walls_.lo[a];
      const Real overlap = bodies_.radius[p] - dist;
      if (overlap <= 0) continue;
      e += Law::energy(mw.k_n, overlap);
      if (m.friction() && !near_.xi.empty()) {
        const V& xi = near_.xi[p * 2 * D + static_cast<std::size_t>(w)];
        e += 0.5 * mw.k_t * Law::root(overlap) * xi.squaredNorm();
      }
    }
  if (m.friction())
    for (std::size_t k = 0; k < list_.pair_i.size(); ++k) {
      const std::uint32_t i = list_.pair_i[k], j = list_.pair_j[k];
      const Real dij = bodies_.radius[i] + bodies_.radius[j];
      const Real r2 = (motion_.x[i] - motion_.x[j]).squaredNorm();
      if (r2 >= dij * dij) continue;
      const Real overlap = dij - std::sqrt(r2);
      e += 0.5 * m.k_t * Law::root(overlap) * list_.xi[k].squaredNorm();
    }
  return e;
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
      for (std::size_t p = 0; p < bodies_.size(); ++p) worst = std::max(worst, bodies_.inv_mass[p] + bodies_.lever[p]);
      rate = std::max(rate, m.gamma_t * root * (bodies_.radius.size() > 1 ? 2 * worst : worst));
    }
    b.damping_rate = rate;
    if (rate > 0) b.damping = 2.0 / rate;
  }
  // A wall law of its own (SimulationOptions::wall_model): the lightest
  // particle on a wall (reduced mass m_min) at the same reference overlap,
  // when that is stiffer than the pair.
  bool wall_decides = false;
  if (o.wall_model) {
    const ContactModel& w = *o.wall_model;
    const Real omega_wall = std::sqrt(Law::stiffness(w.k_n, root) / m_min);
    if (omega_wall > b.omega) {
      b.omega = omega_wall;
      b.elastic = 1.0 / omega_wall;
      wall_decides = true;
    }
    if (o.damping_limit == 0) {
      Real rate = w.gamma_n * root / m_min;
      if (w.friction() && w.gamma_t > 0) {
        Real worst = 0;
        for (std::size_t p = 0; p < bodies_.size(); ++p) worst = std::max(worst, bodies_.inv_mass[p] + bodies_.lever[p]);
        rate = std::max(rate, w.gamma_t * root * worst);
      }
      if (rate > b.damping_rate) {
        b.damping_rate = rate;
        b.damping = 2.0 / rate;
      }
    }
  }
  b.dt_max = std::min(b.elastic, b.damping);
  if (b.damping < b.elastic) {
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "damping_limit = 0 leaves the damping uncapped: rate gamma x^nu / m_eff = %.4g at overlap %.4g, "
                  "rate dt <= 2 needs dt <= %.4g",
                  b.damping_rate, x_ref, b.damping);
    b.reason = buf;
  } else if (wall_decides) {
    b.reason = "the wall law (SimulationOptions::wall_model): " +
               Law::step_reason(Law::stiffness(o.wall_model->k_n, root), x_ref, o.max_overlap_fraction, m_min,
                                b.elastic);
  } else {
    b.reason = Law::step_reason(k_eff, x_ref, o.max_overlap_fraction, reduced, b.elastic);
  }
  return b;
}

}  // namespace forcenet::dem
