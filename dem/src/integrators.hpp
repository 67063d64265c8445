// The stepping loop with its two integrators (internal to dem/src; included
// by dispatch.cpp): Gear's 5-value predictor-corrector and velocity Verlet,
// on positions and, with friction, on the rotation. Each step: move the
// walls, predict, rebuild the neighbour list if the skin is used up, compute
// the forces (force_loop.hpp), correct.
#pragma once

#include <algorithm>

#include "forcenet/dem/simulation.hpp"

namespace forcenet::dem {

template <int D>
template <class Law, bool Friction, ZeroForceRule Rule, IntegratorKind Kind>
void Simulation<D>::run_impl(std::uint64_t steps) {
  const std::size_t n = radius_.size();
  const Real dt = options_.dt, inv_dt = 1.0 / dt, h2 = 0.5 * dt * dt;
  const V g = Eigen::Map<const Eigen::Matrix<Real, 3, 1>>(options_.gravity.data()).template head<D>();
  const bool gravity = !g.isZero(0.0);
  const std::uint32_t interval = options_.check_interval;
  for (std::uint64_t s = 0; s < steps; ++s) {
    move_walls();
    // One pass per particle (each particle's arithmetic is the same as in
    // separate passes, so the bits are too), measuring the displacement since
    // the last list build on the way: the state is read from memory once.
    // Plain pointers, taken each step (a list build may reallocate x_build_),
    // so that the passes do not reload them through `this`.
    V* const x = x_.data();
    V* const v = v_.data();
    S* const w = w_.data();
    const V* const f = f_.data();
    const S* const torque = torque_.data();
    const V* const xb = x_build_.data();
    const Real* const inv_mass = inv_mass_.data();
    const Real* const inv_inertia = inv_inertia_.data();
    Real worst2 = 0;
    if constexpr (Kind == IntegratorKind::Gear) {
      // Predictor: Taylor (Pascal triangle) on the scaled derivatives.
      for (std::size_t p = 0; p < n; ++p) {
        x[p] += d1_[p] + d2_[p] + d3_[p] + d4_[p];
        d1_[p] += 2 * d2_[p] + 3 * d3_[p] + 4 * d4_[p];
        d2_[p] += 3 * d3_[p] + 6 * d4_[p];
        d3_[p] += 4 * d4_[p];
        v[p] = d1_[p] * inv_dt;
        if constexpr (Friction) {
          s1_[p] += 2 * s2_[p] + 3 * s3_[p] + 4 * s4_[p];
          s2_[p] += 3 * s3_[p] + 6 * s4_[p];
          s3_[p] += 4 * s4_[p];
          w[p] = s1_[p] * inv_dt;
        }
        worst2 = std::max(worst2, (x[p] - xb[p]).squaredNorm());
      }
    } else {
      const V* const acc = acc_.data();
      const S* const wacc = wacc_.data();
      for (std::size_t p = 0; p < n; ++p) {
        x[p] += v[p] * dt + acc[p] * h2;
        v[p] += acc[p] * (0.5 * dt);
        if constexpr (Friction) w[p] += wacc[p] * (0.5 * dt);
        worst2 = std::max(worst2, (x[p] - xb[p]).squaredNorm());
      }
    }
    if (needs_rebuild(worst2)) build_neighbours();
    compute_forces<Law, Friction, Rule, false>(dt);
    if constexpr (Kind == IntegratorKind::Gear) {
      constexpr Real c0 = kGearCorrector[0], c1 = kGearCorrector[1], c3 = kGearCorrector[3], c4 = kGearCorrector[4];
      for (std::size_t p = 0; p < n; ++p) {
        V a = f[p] * inv_mass[p];
        if (gravity) a += g;
        const V corr = a * h2 - d2_[p];
        x[p] += c0 * corr;
        d1_[p] += c1 * corr;
        d2_[p] += corr;
        d3_[p] += c3 * corr;
        d4_[p] += c4 * corr;
        v[p] = d1_[p] * inv_dt;
        if constexpr (Friction) {
          const S scorr = torque[p] * (inv_inertia[p] * h2) - s2_[p];
          s1_[p] += c1 * scorr;
          s2_[p] += scorr;
          s3_[p] += c3 * scorr;
          s4_[p] += c4 * scorr;
          w[p] = s1_[p] * inv_dt;
        }
      }
    } else {
      V* const acc = acc_.data();
      S* const wacc = wacc_.data();
      for (std::size_t p = 0; p < n; ++p) {
        V a = f[p] * inv_mass[p];
        if (gravity) a += g;
        acc[p] = a;
        v[p] += a * (0.5 * dt);
        if constexpr (Friction) {
          const S alpha = torque[p] * inv_inertia[p];
          wacc[p] = alpha;
          w[p] += alpha * (0.5 * dt);
        }
      }
    }
    ++step_;
    ++counters_.steps;
    if (step_ % interval == 0) check_health("step");
  }
}

}  // namespace forcenet::dem
