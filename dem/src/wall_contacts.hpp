// Contacts with the walls (internal to dem/src; part of the force loop).
// Only particles on the near-wall list, which the neighbour build keeps
// (neighbour_list.cpp), are looked at.
#pragma once

#include <algorithm>
#include <array>
#include <bit>

#include "contact_law.hpp"
#include "forcenet/dem/simulation.hpp"

namespace forcenet::dem {

template <int D>
template <class Law, bool Friction, bool Record, class Contact>
void Simulation<D>::wall_contacts(Contact& law, Real& worst, std::size_t q_begin, std::size_t q_end) {
  const Real vw = walls_.speed;
  const bool wall_friction = options_.wall_friction;
  // Plain pointers and bounds, held in registers (see detail::ParticleArrays).
  const std::uint32_t* const near = near_.particle.data();
  const std::uint8_t* const near_mask = near_.mask.data();
  const std::array<Real, 2>* const caps = near_.cap.data();
  const Real* const radius = bodies_.radius.data();
  const Real* const inv_mass = bodies_.inv_mass.data();
  const Real* const lever = bodies_.lever.data();
  const V* const x = motion_.x.data();
  const V* const v = motion_.v.data();
  const S* const spin = motion_.w.data();
  V* const f = motion_.f.data();
  S* const torque = motion_.torque.data();
  V* const springs = near_.xi.data();
  const V lo = walls_.lo, hi = walls_.hi;
  for (std::size_t q = q_begin; q < q_end; ++q) {
    const std::uint32_t i = near[q];
    const Real ri = radius[i];
    // The walls of the mask in increasing order, as a loop over all 2D
    // would visit them, without testing the others.
    for (unsigned bits = near_mask[q]; bits != 0; bits &= bits - 1) {
      const int w = std::countr_zero(bits);
      const int a = w / 2;
      const bool upper = w & 1;
      const Real dist = upper ? hi[a] - x[i][a] : x[i][a] - lo[a];
      const Real overlap = ri - dist;
      const std::size_t slot = static_cast<std::size_t>(i) * 2 * D + static_cast<std::size_t>(w);
      V& xi = springs[slot];
      if (overlap <= 0) {
        if constexpr (Friction) xi.setZero();
        if constexpr (Record) near_.fn[slot] = near_.ft[slot] = 0;
        continue;
      }
      worst = std::max(worst, overlap / (2 * ri));  // of the diameter, as for pairs (r_i + r_j)
      V n = V::Zero();
      n[a] = upper ? -1.0 : 1.0;  // from the wall into the box; the wall moves along n
      const Real root = Law::root(overlap);
      const V vrel = v[i] - vw * n;
      const Real fn = law.normal(overlap, root, vrel.dot(n), inv_mass[i], caps[q][0]);
      V force = fn * n;
      if constexpr (Friction) {
        if (!wall_friction) {
          if constexpr (Record) near_.ft[slot] = 0;
          if constexpr (Record) near_.fn[slot] = fn;
          f[i] += force;
          continue;
        }
        const V vc = vrel - detail::spin_cross(ri * spin[i], n);
        const V vt = vc - vc.dot(n) * n;
        const V ft = law.tangential(xi, n, vt, root, fn, inv_mass[i] + lever[i], caps[q][1]);
        force += ft;
        torque[i] -= ri * detail::torque_of(n, ft);
        if constexpr (Record) near_.ft[slot] = ft.norm();
      } else if constexpr (Record) {
        near_.ft[slot] = 0;
      }
      if constexpr (Record) near_.fn[slot] = fn;
      f[i] += force;
    }
  }
}

}  // namespace forcenet::dem
