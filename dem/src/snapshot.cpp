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
  const std::size_t n = radius_.size();
  for (std::size_t p = 0; p < n; ++p) {
    const auto idx = net.add_particle(static_cast<ParticleId>(p));
    std::array<Coord, 3> pos{0, 0, 0};
    for (int a = 0; a < D; ++a) pos[a] = x_[p][a];
    net.set_geometry(idx, pos, radius_[p]);
  }
  for (std::size_t k = 0; k < copy.pair_i_.size(); ++k) {
    const std::uint32_t i = copy.pair_i_[k], j = copy.pair_j_[k];
    const Real dij = radius_[i] + radius_[j];
    if ((x_[i] - x_[j]).squaredNorm() >= dij * dij) continue;
    const Real fn = copy.pair_fn_[k], ft = copy.pair_ft_[k];
    net.add_contact(i, j, std::sqrt(fn * fn + ft * ft), fn, ft);
  }
  for (std::size_t q = 0; q < copy.near_wall_.size(); ++q) {
    const std::uint32_t i = copy.near_wall_[q];
    for (int w = 0; w < 2 * D; ++w) {
      if (!((copy.near_mask_[q] >> w) & 1u)) continue;
      const int a = w / 2;
      const Real dist = (w & 1) ? hi_[a] - x_[i][a] : x_[i][a] - lo_[a];
      if (dist >= radius_[i]) continue;
      const std::size_t slot = static_cast<std::size_t>(i) * 2 * D + w;
      const Real fn = copy.wall_fn_[slot], ft = copy.wall_ft_[slot];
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
