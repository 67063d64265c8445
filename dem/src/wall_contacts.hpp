// Contacts with the walls (internal to dem/src; part of the force loop).
// Only particles on the near-wall list, which the neighbour build keeps
// (neighbour_list.cpp), are looked at.
#pragma once

#include <algorithm>

#include "contact_law.hpp"
#include "forcenet/dem/simulation.hpp"

namespace forcenet::dem {

template <int D>
template <class Law, bool Friction, bool Record, class Contact>
void Simulation<D>::wall_contacts(Contact& law, Real& worst) {
  const std::size_t n_near = near_wall_.size();
  const Real vw = wall_speed_;
  const bool wall_friction = options_.wall_friction;
  for (std::size_t q = 0; q < n_near; ++q) {
    const std::uint32_t i = near_wall_[q];
    const unsigned mask = near_mask_[q];
    const Real ri = radius_[i];
    for (int w = 0; w < 2 * D; ++w) {
      if (!((mask >> w) & 1u)) continue;
      const int a = w / 2;
      const bool upper = w & 1;
      const Real dist = upper ? hi_[a] - x_[i][a] : x_[i][a] - lo_[a];
      const Real overlap = ri - dist;
      const std::size_t slot = static_cast<std::size_t>(i) * 2 * D + w;
      V& xi = wall_xi_[slot];
      if (overlap <= 0) {
        if constexpr (Friction) xi.setZero();
        if constexpr (Record) wall_fn_[slot] = wall_ft_[slot] = 0;
        continue;
      }
      worst = std::max(worst, overlap / (2 * ri));  // of the diameter, as for pairs (r_i + r_j)
      V n = V::Zero();
      n[a] = upper ? -1.0 : 1.0;  // from the wall into the box; the wall moves along n
      const Real root = Law::root(overlap);
      const V vrel = v_[i] - vw * n;
      const Real fn = law.normal(overlap, root, vrel.dot(n), inv_mass_[i]);
      V force = fn * n;
      if constexpr (Friction) {
        if (!wall_friction) {
          if constexpr (Record) wall_ft_[slot] = 0;
          if constexpr (Record) wall_fn_[slot] = fn;
          f_[i] += force;
          continue;
        }
        const V vc = vrel - detail::spin_cross(ri * w_[i], n);
        const V vt = vc - vc.dot(n) * n;
        const V ft = law.tangential(xi, n, vt, root, fn, inv_mass_[i] + lever_[i]);
        force += ft;
        torque_[i] -= ri * detail::torque_of(n, ft);
        if constexpr (Record) wall_ft_[slot] = ft.norm();
      } else if constexpr (Record) {
        wall_ft_[slot] = 0;
      }
      if constexpr (Record) wall_fn_[slot] = fn;
      f_[i] += force;
    }
  }
}

}  // namespace forcenet::dem
