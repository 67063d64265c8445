// The stepping loop with its two integrators (internal to dem/src; included
// by dispatch_select.hpp): Gear's 5-value predictor-corrector and velocity Verlet,
// on positions and, with friction, on the rotation. Each step: move the
// walls, predict, rebuild the neighbour list if the skin is used up, compute
// the forces (force_loop.hpp), correct.
//
// Verlet: the predictor is a half-kick, v += a dt/2, and a drift with the
// half-step velocity, x += v dt; the corrector the second half-kick from the
// new force. Between two steps of one run() call, unless a health check
// comes first, the corrector and the next predictor run as one pass per
// particle (on one thread and on many): v += a dt/2 twice, then x += v dt.
// The two half-kicks are kept as two additions (not v += a dt), so that the
// state every observer sees between steps (x, the full-step v, the stored
// acceleration) continues to the same bits whether or not a run is split
// into run() calls, stopped at a health check, or saved and resumed.
#pragma once

#include <algorithm>

#include "forcenet/dem/simulation.hpp"

namespace forcenet::dem {

template <int D>
template <class Law, bool Friction, ZeroForceRule Rule, IntegratorKind Kind>
void Simulation<D>::run_impl(std::uint64_t steps) {
  const std::size_t n = bodies_.radius.size();
  const Real dt = options_.dt, inv_dt = 1.0 / dt, h2 = 0.5 * dt * dt;
  const V g = Eigen::Map<const Eigen::Matrix<Real, 3, 1>>(options_.gravity.data()).template head<D>();
  const bool gravity = !g.isZero(0.0);
  const std::uint32_t interval = options_.check_interval;
  if (options_.threads > 1) {
    // Several threads: their own loop (threaded_step.hpp), with these bits.
    run_threaded<Law, Friction, Rule, Kind>(steps);
    return;
  }
  // Verlet: whether this step's predictor already ran, fused into the
  // previous step's corrector, and the largest displacement it measured.
  bool predicted = false;
  Real predicted_worst2 = 0;
  for (std::uint64_t s = 0; s < steps; ++s) {
    move_walls();
    // One pass per particle (each particle's arithmetic is the same as in
    // separate passes, so the bits are too), measuring the displacement since
    // the last list build on the way: the state is read from memory once.
    // Plain pointers, taken each step (a list build may reallocate list_.x_build),
    // so that the passes do not reload them through `this`.
    V* const x = motion_.x.data();
    V* const v = motion_.v.data();
    S* const w = motion_.w.data();
    const V* const f = motion_.f.data();
    const S* const torque = motion_.torque.data();
    const V* xb = list_.x_build.data();  // refreshed after a list build (which may move it)
    const Real* const inv_mass = bodies_.inv_mass.data();
    const Real* const inv_inertia = bodies_.inv_inertia.data();
    V* const acc = motion_.acc.data();
    S* const wacc = motion_.wacc.data();
    // The loops written out, not through per-particle lambdas (the same
    // arithmetic, but through them GCC 12 made these passes 2.3x the
    // instructions: 400 M against 176 M for 2000 steps of the dense 2D
    // packing, callgrind). The step and its half are plain locals: a value
    // whose address a lambda holds is reloaded from memory after every store
    // through the particle arrays.
    const Real step_dt = dt, half_dt = 0.5 * dt;
    Real worst2 = 0;
    if constexpr (Kind == IntegratorKind::Gear) {
      // Predictor: Taylor (Pascal triangle) on the scaled derivatives.
      for (std::size_t p = 0; p < n; ++p) {
        x[p] += motion_.d1[p] + motion_.d2[p] + motion_.d3[p] + motion_.d4[p];
        motion_.d1[p] += 2 * motion_.d2[p] + 3 * motion_.d3[p] + 4 * motion_.d4[p];
        motion_.d2[p] += 3 * motion_.d3[p] + 6 * motion_.d4[p];
        motion_.d3[p] += 4 * motion_.d4[p];
        v[p] = motion_.d1[p] * inv_dt;
        if constexpr (Friction) {
          motion_.s1[p] += 2 * motion_.s2[p] + 3 * motion_.s3[p] + 4 * motion_.s4[p];
          motion_.s2[p] += 3 * motion_.s3[p] + 6 * motion_.s4[p];
          motion_.s3[p] += 4 * motion_.s4[p];
          w[p] = motion_.s1[p] * inv_dt;
        }
        worst2 = std::max(worst2, (x[p] - xb[p]).squaredNorm());
      }
    } else if (!predicted) {
      for (std::size_t p = 0; p < n; ++p) {
        const V vp = v[p] + acc[p] * half_dt;
        const V xp = x[p] + vp * step_dt;
        v[p] = vp;
        x[p] = xp;
        if constexpr (Friction) w[p] += wacc[p] * half_dt;
        worst2 = std::max(worst2, (xp - xb[p]).squaredNorm());
      }
    } else {
      worst2 = predicted_worst2;
    }
    if (needs_rebuild(worst2)) build_neighbours();
    xb = list_.x_build.data();
    compute_forces<Law, Friction, Rule, false>(dt);
    if constexpr (Kind == IntegratorKind::Gear) {
      constexpr Real c0 = kGearCorrector[0], c1 = kGearCorrector[1], c3 = kGearCorrector[3], c4 = kGearCorrector[4];
      for (std::size_t p = 0; p < n; ++p) {
        V a = f[p] * inv_mass[p];
        if (gravity) a += g;
        const V corr = a * h2 - motion_.d2[p];
        x[p] += c0 * corr;
        motion_.d1[p] += c1 * corr;
        motion_.d2[p] += corr;
        motion_.d3[p] += c3 * corr;
        motion_.d4[p] += c4 * corr;
        v[p] = motion_.d1[p] * inv_dt;
        if constexpr (Friction) {
          const S scorr = torque[p] * (inv_inertia[p] * h2) - motion_.s2[p];
          motion_.s1[p] += c1 * scorr;
          motion_.s2[p] += scorr;
          motion_.s3[p] += c3 * scorr;
          motion_.s4[p] += c4 * scorr;
          w[p] = motion_.s1[p] * inv_dt;
        }
      }
    } else if (s + 1 < steps && (step_ + 1) % interval != 0) {
      // Fused: this step's second half-kick and the next step's predictor
      // in one pass (the threaded path's phase does the same per particle).
      // The two half-kicks stay two additions, so that the bits are those
      // of the separate passes: a run split into run() calls, or stopped
      // at a health check, continues to the same bits. The acceleration is
      // stored only by the unfused corrector, which ends every run() call
      // (its value is read by the next predictor only).
      Real m = 0;
      for (std::size_t p = 0; p < n; ++p) {
        V a = f[p] * inv_mass[p];
        if (gravity) a += g;
        const V kick = a * half_dt;
        const V vp = (v[p] + kick) + kick;
        const V xp = x[p] + vp * step_dt;
        v[p] = vp;
        x[p] = xp;
        if constexpr (Friction) {
          const S spin_kick = (torque[p] * inv_inertia[p]) * half_dt;
          w[p] = (w[p] + spin_kick) + spin_kick;
        }
        m = std::max(m, (xp - xb[p]).squaredNorm());
      }
      predicted = true;
      predicted_worst2 = m;
    } else {
      for (std::size_t p = 0; p < n; ++p) {
        V a = f[p] * inv_mass[p];
        if (gravity) a += g;
        acc[p] = a;
        v[p] += a * half_dt;
        if constexpr (Friction) {
          const S alpha = torque[p] * inv_inertia[p];
          wacc[p] = alpha;
          w[p] += alpha * half_dt;
        }
      }
      predicted = false;
    }
    ++step_;
    ++counters_.steps;
    if (step_ % interval == 0) check_health("step");
  }
}

}  // namespace forcenet::dem
