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

// One touching pair (r2 < (r_i + r_j)^2): Eq. (1) along the normal and,
// with friction, Cundall-Strack on the spring xi; forces added to both.
template <int D>
template <class Law, bool Friction, bool Record, class Contact>
inline void Simulation<D>::pair_contact(Contact& law, std::size_t k, std::uint32_t i, std::uint32_t j, const V& dx,
                                        Real r2, V& xi, Real& worst) {
  const Real ri = radius_[i], rj = radius_[j];
  const Real dij = ri + rj;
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
    const V ft = law.tangential(xi, n, vt, root, fn, inv_mass + lever_[i] + lever_[j]);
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
  if constexpr (Record) {
    // Snapshots: every list pair gets its force (zero when apart).
    for (std::size_t k = 0; k < n_pairs; ++k) {
      const std::uint32_t i = pair_i_[k], j = pair_j_[k];
      const V dx = x_[i] - x_[j];
      const Real r2 = dx.squaredNorm();
      const Real dij = radius_[i] + radius_[j];
      if (r2 >= dij * dij) {
        if constexpr (Friction) xi_[k].setZero();
        pair_fn_[k] = pair_ft_[k] = 0;
        continue;
      }
      pair_contact<Law, Friction, true>(law, k, i, j, dx, r2, xi_[k], worst);
    }
  } else {
    // Pass 1: which pairs touch. In a dense packing that is close to a coin
    // toss per pair, which a branch would mispredict half the time; here the
    // touching ones are compacted without a branch (each write goes to slot
    // m, which only advances for a touching pair), with their separation and
    // spring, and every spring is reset (the touching ones are written back
    // in pass 2), as a pair apart must have none.
    touch_k_.resize(n_pairs);
    touch_dx_.resize(n_pairs);
    touch_r2_.resize(n_pairs);
    if constexpr (Friction) touch_xi_.resize(n_pairs);
    std::size_t m = 0;
    for (std::size_t k = 0; k < n_pairs; ++k) {
      const std::uint32_t i = pair_i_[k], j = pair_j_[k];
      const V dx = x_[i] - x_[j];
      const Real r2 = dx.squaredNorm();
      const Real dij = radius_[i] + radius_[j];
      touch_k_[m] = static_cast<std::uint32_t>(k);
      touch_dx_[m] = dx;
      touch_r2_[m] = r2;
      if constexpr (Friction) {
        touch_xi_[m] = xi_[k];
        xi_[k].setZero();
      }
      m += r2 >= dij * dij ? 0 : 1;  // as the one-loop test: a NaN distance counts as touching
    }
    // Pass 2: the contacts, in list order, so every particle's force is
    // summed in the same order as by one loop over the list.
    for (std::size_t q = 0; q < m; ++q) {
      const std::uint32_t k = touch_k_[q];
      V& xi = Friction ? xi_[k] : touch_dx_[q];  // unused without friction
      if constexpr (Friction) xi = touch_xi_[q];
      pair_contact<Law, Friction, false>(law, k, pair_i_[k], pair_j_[k], touch_dx_[q], touch_r2_[q], xi, worst);
    }
  }

  wall_contacts<Law, Friction, Record>(law, worst);
  worst_overlap_ = worst;
  counters_.damping_limited += law.limited;
}

}  // namespace forcenet::dem
