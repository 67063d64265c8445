// What the outside sees of a running simulation: the force network now
// (every contact with its normal and tangential force) and the wall forces.
#include <cmath>

#include "forcenet/dem/simulation.hpp"

namespace forcenet::dem {

template <int D>
topology::ContactNetwork Simulation<D>::snapshot() const {
  Simulation copy = *this;
  if (!copy.prepared_) copy.prepare();
  else copy.build_neighbours();
  (copy.*copy.recorder_)(0.0);
  topology::ContactNetwork net(D);
  const std::size_t n = bodies_.radius.size();
  for (std::size_t p = 0; p < n; ++p) {
    const auto idx = net.add_particle(static_cast<ParticleId>(p));
    std::array<Coord, 3> pos{0, 0, 0};
    for (int a = 0; a < D; ++a) pos[a] = motion_.x[p][a];
    net.set_geometry(idx, pos, bodies_.radius[p]);
  }
  for (std::size_t k = 0; k < copy.list_.pair_i.size(); ++k) {
    const std::uint32_t i = copy.list_.pair_i[k], j = copy.list_.pair_j[k];
    const Real dij = bodies_.radius[i] + bodies_.radius[j];
    if ((motion_.x[i] - motion_.x[j]).squaredNorm() >= dij * dij) continue;
    const Real fn = copy.list_.fn[k], ft = copy.list_.ft[k];
    net.add_contact(i, j, std::sqrt(fn * fn + ft * ft), fn, ft);
  }
  for (std::size_t q = 0; q < copy.near_.particle.size(); ++q) {
    const std::uint32_t i = copy.near_.particle[q];
    for (int w = 0; w < 2 * D; ++w) {
      if (!((copy.near_.mask[q] >> w) & 1u)) continue;
      const int a = w / 2;
      const Real dist = (w & 1) ? walls_.hi[a] - motion_.x[i][a] : motion_.x[i][a] - walls_.lo[a];
      if (dist >= bodies_.radius[i]) continue;
      const std::size_t slot = static_cast<std::size_t>(i) * 2 * D + w;
      const Real fn = copy.near_.fn[slot], ft = copy.near_.ft[slot];
      net.add_wall_contact(i, static_cast<topology::Wall>(w), std::sqrt(fn * fn + ft * ft), fn, ft);
    }
  }
  return net;
}

template <int D>
std::array<Real, 6> Simulation<D>::wall_forces() const {
  const auto net = snapshot();
  std::array<Real, 6> total{};
  for (std::size_t c = 0; c < net.wall_contact_count(); ++c)
    total[static_cast<std::size_t>(net.wall_contact_wall(c))] += net.wall_contact_normal(c);
  return total;
}

template topology::ContactNetwork Simulation<2>::snapshot() const;
template topology::ContactNetwork Simulation<3>::snapshot() const;
template std::array<Real, 6> Simulation<2>::wall_forces() const;
template std::array<Real, 6> Simulation<3>::wall_forces() const;

}  // namespace forcenet::dem
