// The walls: their motion, and the list of particles near enough to touch
// one before the next neighbour build. Their contact forces are computed in
// the force loop (wall_contacts.hpp).
#include "contact_law.hpp"
#include "forcenet/dem/simulation.hpp"
#include "forcenet/error.hpp"

namespace forcenet::dem {

template <int D>
void Simulation<D>::move_walls() {
  if (wall_speed_ == 0) return;
  const Real step = wall_speed_ * options_.dt;
  for (int a = 0; a < D; ++a) {
    if (wall_enabled(2 * a)) lo_[a] += step;
    if (wall_enabled(2 * a + 1)) hi_[a] -= step;
    if (!(hi_[a] > lo_[a])) throw InputError("the walls have met: compression went past a zero-size box");
  }
}

// Springs of walls a particle is no longer near are reset, as pair springs are.
template <int D>
void Simulation<D>::build_wall_list() {
  const std::size_t n = radius_.size();
  const Real skin = options_.skin;
  near_wall_.clear();
  near_mask_.clear();
  near_cap_.clear();
  const Real kappa_dt = detail::damping_kappa_dt(options_.damping_limit, options_.dt);
  near_slot_.assign(n, -1);
  wall_xi_.resize(n * 2 * D, V::Zero());
  wall_fn_.assign(n * 2 * D, 0);
  wall_ft_.assign(n * 2 * D, 0);
  for (std::size_t p = 0; p < n; ++p) {
    unsigned mask = 0;
    for (int w = 0; w < 2 * D; ++w) {
      if (!wall_enabled(w)) continue;
      const int a = w / 2;
      const Real dist = (w & 1) ? hi_[a] - x_[p][a] : x_[p][a] - lo_[a];
      if (dist < radius_[p] + skin) mask |= 1u << w;
    }
    if (mask) {
      near_slot_[p] = static_cast<std::int32_t>(near_wall_.size());
      near_wall_.push_back(static_cast<std::uint32_t>(p));
      near_mask_.push_back(static_cast<std::uint8_t>(mask));
      near_cap_.push_back({detail::damping_cap(kappa_dt, inv_mass_[p]),
                           detail::damping_cap(kappa_dt, inv_mass_[p] + lever_[p])});
    }
    for (int w = 0; w < 2 * D; ++w)
      if (!((mask >> w) & 1u)) wall_xi_[p * 2 * D + w].setZero();
  }
}

template void Simulation<2>::move_walls();
template void Simulation<3>::move_walls();
template void Simulation<2>::build_wall_list();
template void Simulation<3>::build_wall_list();

}  // namespace forcenet::dem
