// The force loop: every pair of the neighbour list, then the walls
// (internal to dem/src; included by dispatch_select.hpp, which compiles one copy per
// contact model). This is the hot loop of the DEM: each step spends most of
// its time here.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

#include "contact_law.hpp"
#include "forcenet/dem/simulation.hpp"
#include "pair_kernel.hpp"
#include "wall_contacts.hpp"

namespace forcenet::dem {

// Record: also keep each contact's normal and tangential force, for snapshot().
template <int D>
template <class Law, bool Friction, ZeroForceRule Rule, bool Record>
void Simulation<D>::compute_forces(Real xi_dt) {
  const std::size_t n_particles = bodies_.radius.size();
  V* const f = motion_.f.data();
  S* const torque = motion_.torque.data();
  for (std::size_t p = 0; p < n_particles; ++p) f[p].setZero();
  if constexpr (Friction)
    for (std::size_t p = 0; p < n_particles; ++p) torque[p].setZero();
  detail::ContactLaw<D, Law, Rule> law(options_.model, options_.damping_limit, options_.dt, xi_dt);
  Real worst = worst_overlap_;
  const detail::ParticleArrays<D> arrays{bodies_.radius.data(), bodies_.inv_mass.data(), bodies_.lever.data(),
                                         motion_.v.data(),      motion_.w.data(),        f,
                                         torque};
  const Real* const radius = bodies_.radius.data();
  const V* const x = motion_.x.data();
  const std::uint32_t* const pi = list_.pair_i.data();
  const std::uint32_t* const pj = list_.pair_j.data();
  const std::array<Real, 2>* const caps = list_.cap.data();
  V* const springs = list_.xi.data();

  const std::size_t n_pairs = list_.pair_i.size();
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
        list_.fn[k] = list_.ft[k] = 0;
        continue;
      }
      Real fn = 0;
      const V ft = detail::pair_contact_add<Law, Friction>(law, arrays, i, j, dx, r2, springs[k], caps[k], worst, fn);
      list_.fn[k] = fn;
      list_.ft[k] = Friction ? ft.norm() : 0.0;
    }
  } else {
    // Pass 1: which pairs touch. In a dense packing that is close to a coin
    // toss per pair, which a branch would mispredict half the time; here the
    // touching ones are listed without a branch (each write goes to slot m,
    // which only advances for a touching pair). Only the index is stored:
    // storing the separation and spring of every list pair cost more than
    // pass 2 recomputing the separation of the touching ones.
    list_.touch_k.resize(n_pairs);
    std::uint32_t* const tk = list_.touch_k.data();
    std::size_t m = 0;
    for (std::size_t k = 0; k < n_pairs; ++k) {
      const std::uint32_t i = pi[k], j = pj[k];
      const Real r2 = (x[i] - x[j]).squaredNorm();
      const Real dij = radius[i] + radius[j];
      tk[m] = static_cast<std::uint32_t>(k);
      m += r2 >= dij * dij ? 0 : 1;  // as the one-loop test: a NaN distance counts as touching
    }
    // Pass 2: the contacts, in blocks of detail::kLanes (pair_kernel.hpp),
    // their forces added in list order, so every particle's force is summed
    // in the same order as by one loop over the list. The springs of the
    // pairs apart (those between two touching ones) are reset on the way.
    std::size_t next = 0;  // the first list pair whose spring is not yet settled
    const detail::PairInputs<D> in{arrays, x, pi, pj, caps, springs};
    detail::contact_blocks<Law, Friction>(law, in, tk, 0, m, worst,
                                          [&](std::uint32_t k, std::uint32_t i, std::uint32_t j, const V& force,
                                              const S& tq) {
                                            if constexpr (Friction) {
                                              for (; next < k; ++next) springs[next].setZero();
                                              torque[i] += radius[i] * tq;
                                              torque[j] += radius[j] * tq;
                                            }
                                            next = std::size_t{k} + 1;
                                            f[i] += force;
                                            f[j] -= force;
                                          });
    if constexpr (Friction)
      for (; next < n_pairs; ++next) springs[next].setZero();
  }

  // The walls' own instance, of their own model when they have one
  // (SimulationOptions::wall_model), else of the particles'.
  detail::ContactLaw<D, Law, Rule> wall_law(wall_model(), options_.damping_limit, options_.dt, xi_dt);
  wall_contacts<Law, Friction, Record>(wall_law, worst, 0, near_.particle.size());
  worst_overlap_ = worst;
  counters_.damping_limited += law.limited + wall_law.limited;
}


}  // namespace forcenet::dem
