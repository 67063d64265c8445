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
  const std::size_t n = radius_.size();
  const Real skin = options_.skin;
  ++counters_.neighbour_builds;
  for (const V& x : x_)
    if (!x.allFinite()) blow_up("a position is not finite");

  // Cells at least one cut-off wide; few enough cells for sparse test scenes.
  Real cell = 2 * radius_max_ + skin;
  std::array<int, 3> count{1, 1, 1};
  std::array<Real, 3> width{1, 1, 1};
  const std::size_t max_cells = std::max<std::size_t>(64, 4 * n);
  for (;;) {
    std::size_t total = 1;
    for (int a = 0; a < D; ++a) {
      const Real extent = hi_[a] - lo_[a];
      count[a] = std::max(1, static_cast<int>(std::min<Real>(extent / cell, 1e6)));
      width[a] = extent / count[a];
      total *= static_cast<std::size_t>(count[a]);
    }
    if (total <= max_cells) break;
    cell *= 1.5;
  }
  std::size_t total_cells = 1;
  for (int a = 0; a < D; ++a) total_cells *= static_cast<std::size_t>(count[a]);
  cell_head_.assign(total_cells, -1);
  cell_next_.assign(n, -1);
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
      const Real f = std::floor((x_[p][a] - lo_[a]) / width[a]);
      c[a] = static_cast<int>(std::clamp<Real>(f, 0, count[a] - 1));
    }
    cell_of[p] = c;
    const std::size_t idx = cell_index(c);
    cell_next_[p] = cell_head_[idx];
    cell_head_[idx] = static_cast<std::int32_t>(p);
  }

  std::vector<std::uint32_t> new_i, new_j;
  new_i.reserve(pair_i_.size() + n);
  new_j.reserve(pair_j_.size() + n);
  for (std::size_t p = 0; p < n; ++p) {
    scratch_.clear();
    const auto& c = cell_of[p];
    std::array<int, 3> lo_c{0, 0, 0}, hi_c{0, 0, 0};
    for (int a = 0; a < D; ++a) {
      lo_c[a] = std::max(0, c[a] - 1);
      hi_c[a] = std::min(count[a] - 1, c[a] + 1);
    }
    const Real rp = radius_[p];
    std::array<int, 3> q{0, 0, 0};
    for (q[2] = (D == 3 ? lo_c[2] : 0); q[2] <= (D == 3 ? hi_c[2] : 0); ++q[2])
      for (q[1] = lo_c[1]; q[1] <= hi_c[1]; ++q[1])
        for (q[0] = lo_c[0]; q[0] <= hi_c[0]; ++q[0])
          for (std::int32_t j = cell_head_[cell_index(q)]; j >= 0; j = cell_next_[static_cast<std::size_t>(j)]) {
            if (static_cast<std::size_t>(j) <= p) continue;
            const Real cut = rp + radius_[static_cast<std::size_t>(j)] + skin;
            if ((x_[p] - x_[static_cast<std::size_t>(j)]).squaredNorm() < cut * cut)
              scratch_.push_back(static_cast<std::uint32_t>(j));
          }
    std::sort(scratch_.begin(), scratch_.end());
    for (std::uint32_t j : scratch_) {
      new_i.push_back(static_cast<std::uint32_t>(p));
      new_j.push_back(j);
    }
  }

  // Carry the springs of pairs present in both lists (both sorted by (i, j)).
  std::vector<V> new_xi(new_i.size(), V::Zero());
  if (options_.model.friction()) {
    std::size_t o = 0;
    for (std::size_t k = 0; k < new_i.size(); ++k) {
      const std::uint64_t key = (std::uint64_t{new_i[k]} << 32) | new_j[k];
      while (o < pair_i_.size() && ((std::uint64_t{pair_i_[o]} << 32) | pair_j_[o]) < key) ++o;
      if (o < pair_i_.size() && ((std::uint64_t{pair_i_[o]} << 32) | pair_j_[o]) == key) new_xi[k] = xi_[o];
    }
  }
  pair_i_ = std::move(new_i);
  pair_j_ = std::move(new_j);
  xi_ = std::move(new_xi);
  const Real kappa_dt = detail::damping_kappa_dt(options_.damping_limit, options_.dt);
  pair_cap_.resize(pair_i_.size());
  for (std::size_t k = 0; k < pair_i_.size(); ++k) {
    const std::uint32_t i = pair_i_[k], j = pair_j_[k];
    // The same sums as at the contact (force_loop.hpp), so the same bits.
    const Real inv_mass = inv_mass_[i] + inv_mass_[j];
    pair_cap_[k] = {detail::damping_cap(kappa_dt, inv_mass), detail::damping_cap(kappa_dt, inv_mass + lever_[i] + lever_[j])};
  }
  if (options_.threads > 1) {
    // Each particle's pairs in list order (threaded_forces sums them so),
    // as 2 k + side in 32 bits.
    if (pair_i_.size() >= (std::size_t{1} << 31)) throw Error("neighbour list: too many pairs for a threaded run");
    part_start_.assign(n + 1, 0);
    for (std::size_t k = 0; k < pair_i_.size(); ++k) {
      ++part_start_[pair_i_[k] + 1];
      ++part_start_[pair_j_[k] + 1];
    }
    for (std::size_t p = 0; p < n; ++p) part_start_[p + 1] += part_start_[p];
    part_pairs_.resize(2 * pair_i_.size());
    std::vector<std::uint32_t> fill(part_start_.begin(), part_start_.end() - 1);
    for (std::size_t k = 0; k < pair_i_.size(); ++k) {
      const auto key = static_cast<std::uint32_t>(2 * k);
      part_pairs_[fill[pair_i_[k]]++] = key;
      part_pairs_[fill[pair_j_[k]]++] = key + 1;
    }
    pair_force_.resize(pair_i_.size());
    pair_torque_.resize(pair_i_.size());
  }
  pair_fn_.assign(pair_i_.size(), 0);
  pair_ft_.assign(pair_i_.size(), 0);

  build_wall_list();
  x_build_ = x_;
  lo_build_ = lo_;
  hi_build_ = hi_;
}

template <int D>
bool Simulation<D>::needs_rebuild(Real worst2) const {
  const Real disp = std::sqrt(worst2);
  Real wall_move = 0;
  for (int a = 0; a < D; ++a)
    wall_move = std::max({wall_move, std::abs(lo_[a] - lo_build_[a]), std::abs(hi_[a] - hi_build_[a])});
  const Real skin = options_.skin;
  return 2 * disp > skin || disp + wall_move > skin;
}

template void Simulation<2>::build_neighbours();
template void Simulation<3>::build_neighbours();
template bool Simulation<2>::needs_rebuild(Real) const;
template bool Simulation<3>::needs_rebuild(Real) const;

}  // namespace forcenet::dem
