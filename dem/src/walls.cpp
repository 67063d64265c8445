// The walls: their motion, and the list of particles near enough to touch
// one before the next neighbour build. Their contact forces are computed in
// the force loop (wall_contacts.hpp).
#include "contact_law.hpp"
#include "forcenet/dem/simulation.hpp"
#include "forcenet/error.hpp"

namespace forcenet::dem {

template <int D>
void Simulation<D>::move_walls() {
  if (walls_.speed == 0) return;
  const Real step = walls_.speed * options_.dt;
  for (int a = 0; a < D; ++a) {
    if (wall_enabled(2 * a)) walls_.lo[a] += step;
    if (wall_enabled(2 * a + 1)) walls_.hi[a] -= step;
    if (!(walls_.hi[a] > walls_.lo[a])) throw InputError("the walls have met: compression went past a zero-size box");
  }
}

// Springs of walls a particle is no longer near are reset, as pair springs are.
template <int D>
void Simulation<D>::build_wall_list() {
  const std::size_t n = bodies_.radius.size();
  const Real skin = options_.skin;
  near_.particle.clear();
  near_.mask.clear();
  near_.cap.clear();
  const Real kappa_dt = detail::damping_kappa_dt(options_.damping_limit, options_.dt);
  near_.slot.assign(n, -1);
  near_.xi.resize(n * 2 * D, V::Zero());
  near_.fn.assign(n * 2 * D, 0);
  near_.ft.assign(n * 2 * D, 0);
  for (std::size_t p = 0; p < n; ++p) {
    unsigned mask = 0;
    for (int w = 0; w < 2 * D; ++w) {
      if (!wall_enabled(w)) continue;
      const int a = w / 2;
      const Real dist = (w & 1) ? walls_.hi[a] - motion_.x[p][a] : motion_.x[p][a] - walls_.lo[a];
      if (dist < bodies_.radius[p] + skin) mask |= 1u << w;
    }
    if (mask) {
      near_.slot[p] = static_cast<std::int32_t>(near_.particle.size());
      near_.particle.push_back(static_cast<std::uint32_t>(p));
      near_.mask.push_back(static_cast<std::uint8_t>(mask));
      near_.cap.push_back({detail::damping_cap(kappa_dt, bodies_.inv_mass[p]),
                           detail::damping_cap(kappa_dt, bodies_.inv_mass[p] + bodies_.lever[p])});
    }
    for (int w = 0; w < 2 * D; ++w)
      if (!((mask >> w) & 1u)) near_.xi[p * 2 * D + w].setZero();
  }
}

template void Simulation<2>::move_walls();
template void Simulation<3>::move_walls();
template void Simulation<2>::build_wall_list();
template void Simulation<3>::build_wall_list();

}  // namespace forcenet::dem
