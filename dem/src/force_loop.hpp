// The force loop: every pair of the neighbour list, then the walls
// (internal to dem/src; included by dispatch_select.hpp, which compiles one copy per
// contact model). This is the hot loop of the DEM: each step spends most of
// its time here.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>
#include <tbb/partitioner.h>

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


namespace detail {

// The range of a threaded phase: static_partitioner gives each thread one
// contiguous piece, the same piece in every phase of a step (its particles
// and pairs stay in that core's cache). The pieces do not change the result
// (see threaded_forces).
inline tbb::blocked_range<std::size_t> thread_chunks(std::size_t n, unsigned) { return {0, n}; }

// What each chunk of a threaded phase reports: the largest overlap fraction
// and the damping-cap count. Both combine exactly in any order (a maximum, a
// sum of integers), so the totals do not depend on how TBB split the work.
struct ChunkTally {
  Real worst = 0;
  std::uint64_t limited = 0;
  Real moved2 = 0;  // the largest value finish() returned
  static ChunkTally join(const ChunkTally& a, const ChunkTally& b) {
    return {std::max(a.worst, b.worst), a.limited + b.limited, std::max(a.moved2, b.moved2)};
  }
};

}  // namespace detail

// A threaded step's forces, in two phases whose arithmetic is that of the
// one-thread loop above, contact by contact:
//   pairs      each list pair's force and torque factor into list_.pair_force /
//              list_.pair_torque (zero when apart), its spring updated or reset;
//   particles  each particle's force and torque summed over its list pairs
//              in list order (list_.part_start / list_.part_pairs), exactly the order
//              in which the one-thread loop adds them, then its walls, then
//              finish(p), the corrector of that particle alone.
// Adding a zero of an apart pair leaves a sum unchanged (a sum that starts
// at +0 is never -0), so each particle gets the same bits as with one thread,
// whatever the number of threads and however the ranges were split.
template <int D>
template <class Law, bool Friction, ZeroForceRule Rule, class Finish>
Real Simulation<D>::threaded_forces(Real xi_dt, const Finish& finish) {
  using detail::ChunkTally;
  const detail::ContactLaw<D, Law, Rule> law0(options_.model, options_.damping_limit, options_.dt, xi_dt);
  // The walls' (see compute_forces), used by the particle phase.
  const detail::ContactLaw<D, Law, Rule> wall_law0(wall_model(), options_.damping_limit, options_.dt, xi_dt);
  const std::size_t n_pairs = list_.pair_i.size(), n_particles = bodies_.radius.size();
  counters_.pair_checks += n_pairs;
  V* const f = motion_.f.data();
  S* const torque = motion_.torque.data();
  const detail::ParticleArrays<D> arrays{bodies_.radius.data(), bodies_.inv_mass.data(), bodies_.lever.data(),
                                         motion_.v.data(),      motion_.w.data(),        f,
                                         torque};
  const Real* const radius = bodies_.radius.data();
  const V* const x = motion_.x.data();
  const std::uint32_t* const pi = list_.pair_i.data();
  const std::uint32_t* const pj = list_.pair_j.data();
  const std::array<Real, 2>* const caps = list_.cap.data();
  V* const springs = list_.xi.data();
  V* const pf = list_.pair_force.data();
  S* const pt = list_.pair_torque.data();
  list_.touch_k.resize(n_pairs);
  std::uint32_t* const tk = list_.touch_k.data();

  const auto pair_body = [&](const tbb::blocked_range<std::size_t>& range, ChunkTally tally) {
        auto law = law0;
        Real worst = 0;
        const std::size_t b = range.begin(), e = range.end();
        // The two passes of the one-thread loop, on this range (its own part
        // of list_.touch_k).
        std::size_t m = b;
        for (std::size_t k = b; k < e; ++k) {
          const std::uint32_t i = pi[k], j = pj[k];
          const Real r2 = (x[i] - x[j]).squaredNorm();
          const Real dij = radius[i] + radius[j];
          tk[m] = static_cast<std::uint32_t>(k);
          m += r2 >= dij * dij ? 0 : 1;
          pf[k].setZero();
          if constexpr (Friction) pt[k].setZero();
        }
        std::size_t next = b;
        const detail::PairInputs<D> in{arrays, x, pi, pj, caps, springs};
        detail::contact_blocks<Law, Friction>(law, in, tk, b, m, worst,
                                              [&](std::uint32_t k, std::uint32_t, std::uint32_t, const V& force,
                                                  const S& tq) {
                                                if constexpr (Friction) {
                                                  for (; next < k; ++next) springs[next].setZero();
                                                  pt[k] = tq;
                                                }
                                                next = std::size_t{k} + 1;
                                                pf[k] = force;
                                              });
        if constexpr (Friction)
          for (; next < e; ++next) springs[next].setZero();
        return ChunkTally::join(tally, {worst, law.limited, 0});
      };
  const ChunkTally pairs = tbb::parallel_reduce(detail::thread_chunks(n_pairs, options_.threads), ChunkTally{},
                                                pair_body, ChunkTally::join, tbb::static_partitioner());

  const std::uint32_t* const start = list_.part_start.data();
  const std::uint32_t* const entries = list_.part_pairs.data();
  const std::int32_t* const slot = near_.slot.data();
  const auto particle_body = [&](const tbb::blocked_range<std::size_t>& range, ChunkTally tally) {
        auto law = wall_law0;
        Real worst = 0, moved2 = 0;
        for (std::size_t p = range.begin(); p != range.end(); ++p) {
          V fp = V::Zero();
          S tp = S::Zero();
          const Real rp = radius[p];
          for (std::uint32_t a = start[p], z = start[p + 1]; a < z; ++a) {
            const std::uint32_t entry = entries[a], k = entry >> 1;
            // x - y is x + (-y) exactly, so the sign may be a product.
            const Real sign = (entry & 1u) ? -1.0 : 1.0;
            fp += sign * pf[k];
            if constexpr (Friction) tp += rp * pt[k];
          }
          f[p] = fp;
          if constexpr (Friction) torque[p] = tp;
          if (slot[p] >= 0) {
            const auto q = static_cast<std::size_t>(slot[p]);
            wall_contacts<Law, Friction, false>(law, worst, q, q + 1);
          }
          moved2 = std::max(moved2, finish(p));
        }
        return ChunkTally::join(tally, {worst, law.limited, moved2});
      };
  const ChunkTally particles = tbb::parallel_reduce(detail::thread_chunks(n_particles, options_.threads),
                                                    ChunkTally{}, particle_body, ChunkTally::join,
                                                    tbb::static_partitioner());

  worst_overlap_ = std::max({worst_overlap_, pairs.worst, particles.worst});
  counters_.damping_limited += pairs.limited + particles.limited;
  return particles.moved2;
}

}  // namespace forcenet::dem
