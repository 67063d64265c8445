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
  wall_contacts_at<Law, Friction, Record>(law, worst, q_begin, q_end, walls_.lo, walls_.hi);
}

template <int D>
template <class Law, bool Friction, bool Record, class Contact>
void Simulation<D>::wall_contacts_at(Contact& law, Real& worst, std::size_t q_begin, std::size_t q_end, const V& lo_at,
                                     const V& hi_at) {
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
  const V lo = lo_at, hi = hi_at;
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
      // The normal is +-e_a, from the wall into the box (the wall moves along
      // it): its products with vectors are one component, with a sign. Each
      // is exact, so the result is the bits of the full vector products.
      const Real sgn = upper ? -1.0 : 1.0;
      const Real root = Law::root(overlap);
      const Real vn = sgn * v[i][a] - vw;  // (v - vw n) . n
      const Real fn = law.normal(overlap, root, vn, inv_mass[i], caps[q][0]);
      if constexpr (Friction) {
        if (wall_friction) {
          V n = V::Zero();
          n[a] = sgn;  // the tangential law projects its spring with it
          // The contact point's velocity, less its normal part: v less the
          // wall's motion (along n only) and the spin's r w x n, with the
          // component on axis a set to zero.
          // (Under SlipVelocity::Translational, law.rotational_slip is
          // false and the spin term is left out, as law.slip_spin does.)
          V vt = v[i];
          if (law.rotational_slip) {
            const S ws = ri * spin[i];
            if constexpr (D == 2) {
              // w x n for n = sgn e_a: (-w n_1, w n_0).
              if (a == 0) vt[1] -= ws[0] * sgn;
              else vt[0] += ws[0] * sgn;
            } else {
              // w x (sgn e_a): e_a's two other axes b = a+1, c = a+2 (mod 3):
              // component b is w_c sgn, component c is -w_b sgn.
              const int b = (a + 1) % 3, c = (a + 2) % 3;
              vt[b] -= ws[c] * sgn;
              vt[c] += ws[b] * sgn;
            }
          }
          vt[a] = 0;
          const V ft = law.tangential(xi, n, vt, root, fn, inv_mass[i] + lever[i], caps[q][1]);
          // torque -= r (n x ft)
          if constexpr (D == 2) {
            torque[i][0] -= ri * (a == 0 ? sgn * ft[1] : -(sgn * ft[0]));
          } else {
            const int b = (a + 1) % 3, c = (a + 2) % 3;
            torque[i][b] -= ri * -(sgn * ft[c]);
            torque[i][c] -= ri * (sgn * ft[b]);
          }
          f[i] += ft;
          if constexpr (Record) near_.ft[slot] = ft.norm();
        } else if constexpr (Record) {
          near_.ft[slot] = 0;
        }
      } else if constexpr (Record) {
        near_.ft[slot] = 0;
      }
      f[i][a] += sgn * fn;
      if constexpr (Record) near_.fn[slot] = fn;
    }
  }
}

}  // namespace forcenet::dem
