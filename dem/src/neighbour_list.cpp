// The Verlet neighbour list: every pair closer than r_i + r_j + skin, found
// through a cell list and kept sorted by (i, j) so that forces are summed in
// the same order whenever the list was built; the Cundall-Strack springs
// carry over from one list to the next. Rebuilt when a particle or a wall
// may have used up the skin.
#include <algorithm>
#include <cmath>

#include "contact_law.hpp"
#include "forcenet/dem/simulation.hpp"
#include "forcenet/error.hpp"

namespace forcenet::dem {

template <int D>
void Simulation<D>::build_neighbours() {
  const std::size_t n = bodies_.radius.size();
  const Real skin = options_.skin;
  ++counters_.neighbour_builds;
  ++list_epoch_;
  for (const V& x : motion_.x)
    if (!x.allFinite()) blow_up("a position is not finite");

  // Cells at least one cut-off wide; few enough cells for sparse test scenes.
  Real cell = 2 * bodies_.radius_max + skin;
  std::array<int, 3> count{1, 1, 1};
  std::array<Real, 3> width{1, 1, 1};
  const std::size_t max_cells = std::max<std::size_t>(64, 4 * n);
  for (;;) {
    std::size_t total = 1;
    for (int a = 0; a < D; ++a) {
      const Real extent = walls_.hi[a] - walls_.lo[a];
      count[a] = std::max(1, static_cast<int>(std::min<Real>(extent / cell, 1e6)));
      width[a] = extent / count[a];
      total *= static_cast<std::size_t>(count[a]);
    }
    if (total <= max_cells) break;
    cell *= 1.5;
  }
  std::size_t total_cells = 1;
  for (int a = 0; a < D; ++a) total_cells *= static_cast<std::size_t>(count[a]);
  list_.cell_head.assign(total_cells, -1);
  list_.cell_next.assign(n, -1);
  std::vector<std::array<int, 3>> cell_of(n);
  auto cell_index = [&](const std::array<int, 3>& c) {
    std::size_t idx = 0;
    for (int a = D - 1; a >= 0; --a) idx = idx * static_cast<std::size_t>(count[a]) + static_cast<std::size_t>(c[a]);
    return idx;
  };
  for (std::size_t p = n; p-- > 0;) {
    std::array<int, 3> c{0, 0, 0};
    for (int a = 0; a < D; ++a) {
      // Clamping keeps particles pushed slightly past a wall in the edge cells;
      // it never separates two particles by more than one cell.
      const Real f = std::floor((motion_.x[p][a] - walls_.lo[a]) / width[a]);
      c[a] = static_cast<int>(std::clamp<Real>(f, 0, count[a] - 1));
    }
    cell_of[p] = c;
    const std::size_t idx = cell_index(c);
    list_.cell_next[p] = list_.cell_head[idx];
    list_.cell_head[idx] = static_cast<std::int32_t>(p);
  }

  std::vector<std::uint32_t> new_i, new_j;
  new_i.reserve(list_.pair_i.size() + n);
  new_j.reserve(list_.pair_j.size() + n);
  for (std::size_t p = 0; p < n; ++p) {
    list_.scratch.clear();
    const auto& c = cell_of[p];
    std::array<int, 3> lo_c{0, 0, 0}, hi_c{0, 0, 0};
    for (int a = 0; a < D; ++a) {
      lo_c[a] = std::max(0, c[a] - 1);
      hi_c[a] = std::min(count[a] - 1, c[a] + 1);
    }
    const Real rp = bodies_.radius[p];
    std::array<int, 3> q{0, 0, 0};
    for (q[2] = (D == 3 ? lo_c[2] : 0); q[2] <= (D == 3 ? hi_c[2] : 0); ++q[2])
      for (q[1] = lo_c[1]; q[1] <= hi_c[1]; ++q[1])
        for (q[0] = lo_c[0]; q[0] <= hi_c[0]; ++q[0])
          for (std::int32_t j = list_.cell_head[cell_index(q)]; j >= 0;
               j = list_.cell_next[static_cast<std::size_t>(j)]) {
            if (static_cast<std::size_t>(j) <= p) continue;
            const Real cut = rp + bodies_.radius[static_cast<std::size_t>(j)] + skin;
            if ((motion_.x[p] - motion_.x[static_cast<std::size_t>(j)]).squaredNorm() < cut * cut)
              list_.scratch.push_back(static_cast<std::uint32_t>(j));
          }
    std::sort(list_.scratch.begin(), list_.scratch.end());
    for (std::uint32_t j : list_.scratch) {
      new_i.push_back(static_cast<std::uint32_t>(p));
      new_j.push_back(j);
    }
  }

  // Carry the springs of pairs present in both lists (both sorted by (i, j)).
  std::vector<V> new_xi(new_i.size(), V::Zero());
  if (options_.model.friction()) {
    const auto& old_i = list_.pair_i;
    const auto& old_j = list_.pair_j;
    std::size_t o = 0;
    for (std::size_t k = 0; k < new_i.size(); ++k) {
      const std::uint64_t key = (std::uint64_t{new_i[k]} << 32) | new_j[k];
      while (o < old_i.size() && ((std::uint64_t{old_i[o]} << 32) | old_j[o]) < key) ++o;
      if (o < old_i.size() && ((std::uint64_t{old_i[o]} << 32) | old_j[o]) == key) new_xi[k] = list_.xi[o];
    }
  }
  list_.pair_i = std::move(new_i);
  list_.pair_j = std::move(new_j);
  list_.xi = std::move(new_xi);
  const Real kappa_dt = detail::damping_kappa_dt(options_.damping_limit, options_.dt);
  list_.cap.resize(list_.pair_i.size());
  for (std::size_t k = 0; k < list_.pair_i.size(); ++k) {
    const std::uint32_t i = list_.pair_i[k], j = list_.pair_j[k];
    // The same sums as at the contact (force_loop.hpp), so the same bits.
    const Real inv_mass = bodies_.inv_mass[i] + bodies_.inv_mass[j];
    list_.cap[k] = {detail::damping_cap(kappa_dt, inv_mass),
                    detail::damping_cap(kappa_dt, inv_mass + bodies_.lever[i] + bodies_.lever[j])};
  }
  list_.fn.assign(list_.pair_i.size(), 0);
  list_.ft.assign(list_.pair_i.size(), 0);

  build_wall_list();
  list_.x_build = motion_.x;
  list_.lo_build = walls_.lo;
  list_.hi_build = walls_.hi;
}

template <int D>
bool Simulation<D>::needs_rebuild(Real worst2) const {
  return needs_rebuild(worst2, walls_.lo, walls_.hi);
}

template <int D>
bool Simulation<D>::needs_rebuild(Real worst2, const V& lo, const V& hi) const {
  const Real disp = std::sqrt(worst2);
  Real wall_move = 0;
  for (int a = 0; a < D; ++a)
    wall_move = std::max({wall_move, std::abs(lo[a] - list_.lo_build[a]), std::abs(hi[a] - list_.hi_build[a])});
  const Real skin = options_.skin;
  return 2 * disp > skin || disp + wall_move > skin;
}

template void Simulation<2>::build_neighbours();
template void Simulation<3>::build_neighbours();
template bool Simulation<2>::needs_rebuild(Real) const;
template bool Simulation<3>::needs_rebuild(Real) const;
template bool Simulation<2>::needs_rebuild(Real, const Vec<2>&, const Vec<2>&) const;
template bool Simulation<3>::needs_rebuild(Real, const Vec<3>&, const Vec<3>&) const;

}  // namespace forcenet::dem
