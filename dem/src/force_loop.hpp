// The force loop: every pair of the neighbour list, then the walls
// (internal to dem/src; included by dispatch.cpp, which compiles one copy per
// contact model). This is the hot loop of the DEM: each step spends most of
// its time here.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

#include "contact_law.hpp"
#include "forcenet/dem/simulation.hpp"
#include "wall_contacts.hpp"

namespace forcenet::dem {

namespace detail {

// The per-particle arrays a contact reads and writes, as plain pointers held
// in registers: through the vectors' members the compiler reloaded every
// data pointer through `this` on each pair, as a store of a force could, for
// all it knew, have changed them.
template <int D>
struct ParticleArrays {
  const Real* radius;
  const Real* inv_mass;
  const Real* lever;
  const Vec<D>* v;
  const Spin<D>* w;
  Vec<D>* f;
  Spin<D>* torque;
};

// One touching pair (r2 < (r_i + r_j)^2): Eq. (1) along the normal and,
// with friction, Cundall-Strack on the spring xi; forces added to both.
// cap: the pair's damping caps (normal, tangential; damping_cap()). Returns
// the tangential force, for the snapshots.
template <class Law, bool Friction, int D, class Contact>
[[gnu::always_inline]] inline Vec<D> pair_contact(Contact& law, const ParticleArrays<D>& a, std::uint32_t i, std::uint32_t j,
                           const Vec<D>& dx, Real r2, Vec<D>& xi, const std::array<Real, 2>& cap, Real& worst,
                           Real& fn_out) {
  using V = Vec<D>;
  const Real ri = a.radius[i], rj = a.radius[j];
  const Real dij = ri + rj;
  const Real r = std::sqrt(r2);
  // In 3D one division and three products instead of three divisions (Eigen
  // does not vectorise a 3-vector; in 2D the division is one packed
  // instruction either way, so 2D keeps it and its bits). This changed the 3D
  // trajectories' last bits (docs/performance.md, "Issue 16, item 2, second
  // round").
  V n;
  if constexpr (D == 3) n = dx * (1.0 / r);
  else n = dx / r;
  const Real overlap = dij - r;
  worst = std::max(worst, overlap / dij);
  const Real root = Law::root(overlap);
  const V vrel = a.v[i] - a.v[j];
  const Real inv_mass = a.inv_mass[i] + a.inv_mass[j];
  const Real fn = law.normal(overlap, root, vrel.dot(n), inv_mass, cap[0]);
  fn_out = fn;
  V force = fn * n;
  V ft = V::Zero();
  if constexpr (Friction) {
    const V vc = vrel - spin_cross(ri * a.w[i] + rj * a.w[j], n);
    const V vt = vc - vc.dot(n) * n;
    ft = law.tangential(xi, n, vt, root, fn, inv_mass + a.lever[i] + a.lever[j], cap[1]);
    force += ft;
    const Spin<D> tq = -torque_of(n, ft);
    a.torque[i] += ri * tq;
    a.torque[j] += rj * tq;
  }
  a.f[i] += force;
  a.f[j] -= force;
  return ft;
}

}  // namespace detail

// Record: also keep each contact's normal and tangential force, for snapshot().
template <int D>
template <class Law, bool Friction, ZeroForceRule Rule, bool Record>
void Simulation<D>::compute_forces(Real xi_dt) {
  const std::size_t n_particles = radius_.size();
  V* const f = f_.data();
  S* const torque = torque_.data();
  for (std::size_t p = 0; p < n_particles; ++p) f[p].setZero();
  if constexpr (Friction)
    for (std::size_t p = 0; p < n_particles; ++p) torque[p].setZero();
  detail::ContactLaw<D, Rule> law(options_.model, options_.damping_limit, options_.dt, xi_dt);
  Real worst = worst_overlap_;
  const detail::ParticleArrays<D> arrays{radius_.data(), inv_mass_.data(), lever_.data(), v_.data(),
                                         w_.data(),      f,                torque};
  const Real* const radius = radius_.data();
  const V* const x = x_.data();
  const std::uint32_t* const pi = pair_i_.data();
  const std::uint32_t* const pj = pair_j_.data();
  const std::array<Real, 2>* const caps = pair_cap_.data();
  V* const springs = xi_.data();

  const std::size_t n_pairs = pair_i_.size();
  counters_.pair_checks += n_pairs;
  if constexpr (Record) {
    // Snapshots: every list pair gets its force (zero when apart).
    for (std::size_t k = 0; k < n_pairs; ++k) {
      const std::uint32_t i = pi[k], j = pj[k];
      const V dx = x[i] - x[j];
      const Real r2 = dx.squaredNorm();
      const Real dij = radius[i] + radius[j];
      if (r2 >= dij * dij) {
        if constexpr (Friction) springs[k].setZero();
        pair_fn_[k] = pair_ft_[k] = 0;
        continue;
      }
      Real fn = 0;
      const V ft = detail::pair_contact<Law, Friction>(law, arrays, i, j, dx, r2, springs[k], caps[k], worst, fn);
      pair_fn_[k] = fn;
      pair_ft_[k] = Friction ? ft.norm() : 0.0;
    }
  } else {
    // Pass 1: which pairs touch. In a dense packing that is close to a coin
    // toss per pair, which a branch would mispredict half the time; here the
    // touching ones are listed without a branch (each write goes to slot m,
    // which only advances for a touching pair). Only the index is stored:
    // storing the separation and spring of every list pair cost more than
    // pass 2 recomputing the separation of the touching ones.
    touch_k_.resize(n_pairs);
    std::uint32_t* const tk = touch_k_.data();
    std::size_t m = 0;
    for (std::size_t k = 0; k < n_pairs; ++k) {
      const std::uint32_t i = pi[k], j = pj[k];
      const Real r2 = (x[i] - x[j]).squaredNorm();
      const Real dij = radius[i] + radius[j];
      tk[m] = static_cast<std::uint32_t>(k);
      m += r2 >= dij * dij ? 0 : 1;  // as the one-loop test: a NaN distance counts as touching
    }
    // Pass 2: the contacts, in list order, so every particle's force is
    // summed in the same order as by one loop over the list. The springs of
    // the pairs apart (those between two touching ones) are reset on the way.
    std::size_t next = 0;  // the first list pair whose spring is not yet settled
    for (std::size_t q = 0; q < m; ++q) {
      const std::uint32_t k = tk[q];
      if constexpr (Friction)
        for (; next < k; ++next) springs[next].setZero();
      next = std::size_t{k} + 1;
      const std::uint32_t i = pi[k], j = pj[k];
      const V dx = x[i] - x[j];  // the same bits as in pass 1
      V unused;
      V& xi = Friction ? springs[k] : unused;
      Real fn;
      detail::pair_contact<Law, Friction>(law, arrays, i, j, dx, dx.squaredNorm(), xi, caps[k], worst, fn);
    }
    if constexpr (Friction)
      for (; next < n_pairs; ++next) springs[next].setZero();
  }

  wall_contacts<Law, Friction, Record>(law, worst);
  worst_overlap_ = worst;
  counters_.damping_limited += law.limited;
}

}  // namespace forcenet::dem
