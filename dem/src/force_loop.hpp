// The force loop: every pair of the neighbour list, then the walls
// (internal to dem/src; included by dispatch.cpp, which compiles one copy per
// contact model). This is the hot loop of the DEM: each step spends most of
// its time here.
#pragma once

#include <algorithm>
#include <cmath>

#include "contact_law.hpp"
#include "forcenet/dem/simulation.hpp"
#include "wall_contacts.hpp"

namespace forcenet::dem {

// Record: also keep each contact's normal and tangential force, for snapshot().
template <int D>
template <class Law, bool Friction, ZeroForceRule Rule, bool Record>
void Simulation<D>::compute_forces(Real xi_dt) {
  const std::size_t n_particles = radius_.size();
  for (std::size_t p = 0; p < n_particles; ++p) f_[p].setZero();
  if constexpr (Friction)
    for (std::size_t p = 0; p < n_particles; ++p) torque_[p].setZero();
  detail::ContactLaw<D, Rule> law(options_.model, options_.damping_limit, options_.dt, xi_dt);
  Real worst = worst_overlap_;

  const std::size_t n_pairs = pair_i_.size();
  counters_.pair_checks += n_pairs;
  for (std::size_t k = 0; k < n_pairs; ++k) {
    const std::uint32_t i = pair_i_[k], j = pair_j_[k];
    const V dx = x_[i] - x_[j];
    const Real r2 = dx.squaredNorm();
    const Real ri = radius_[i], rj = radius_[j];
    const Real dij = ri + rj;
    if (r2 >= dij * dij) {
      if constexpr (Friction) xi_[k].setZero();
      if constexpr (Record) pair_fn_[k] = pair_ft_[k] = 0;
      continue;
    }
    const Real r = std::sqrt(r2);
    const V n = dx / r;
    const Real overlap = dij - r;
    worst = std::max(worst, overlap / dij);
    const Real root = Law::root(overlap);
    const V vrel = v_[i] - v_[j];
    const Real inv_mass = inv_mass_[i] + inv_mass_[j];
    const Real fn = law.normal(overlap, root, vrel.dot(n), inv_mass);
    V force = fn * n;
    if constexpr (Friction) {
      const V vc = vrel - detail::spin_cross(ri * w_[i] + rj * w_[j], n);
      const V vt = vc - vc.dot(n) * n;
      const V ft = law.tangential(xi_[k], n, vt, root, fn, inv_mass + lever_[i] + lever_[j]);
      force += ft;
      const S tq = -detail::torque_of(n, ft);
      torque_[i] += ri * tq;
      torque_[j] += rj * tq;
      if constexpr (Record) pair_ft_[k] = ft.norm();
    } else if constexpr (Record) {
      pair_ft_[k] = 0;
    }
    if constexpr (Record) pair_fn_[k] = fn;
    f_[i] += force;
    f_[j] -= force;
  }

  wall_contacts<Law, Friction, Record>(law, worst);
  worst_overlap_ = worst;
  counters_.damping_limited += law.limited;
}

}  // namespace forcenet::dem
