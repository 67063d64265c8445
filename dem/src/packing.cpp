#include "forcenet/dem/packing.hpp"

#include "message_format.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <string>

#include "forcenet/error.hpp"

namespace forcenet::dem {

namespace {
using detail::number;
}  // namespace

Packing make_grid_packing(const PackingSpec& s) {
  if (s.dim != 2 && s.dim != 3) throw InputError("packing: dimension = " + std::to_string(s.dim) + " must be 2 or 3");
  if (s.count == 0) throw InputError("packing: count = 0 particles; need at least one");
  // Particle indices are 32-bit in the simulation; far below that, memory is the limit.
  if (s.count > kMaxPackingCount)
    throw InputError("packing: count = " + std::to_string(s.count) + " particles is above the limit of " +
                     std::to_string(kMaxPackingCount));
  if (!(s.size_ratio >= 1) || !std::isfinite(s.size_ratio))
    throw InputError("packing: size ratio d_large/d_small = " + number(s.size_ratio) + " must be finite and >= 1");
  if (!(s.small_per_large >= 0) || !std::isfinite(s.small_per_large))
    throw InputError("packing: small:large number ratio = " + number(s.small_per_large) + " must be finite and >= 0");
  if (!(s.box_side >= 0) || !std::isfinite(s.box_side))
    throw InputError("packing: box side = " + number(s.box_side) +
                     " must be finite and >= 0 (0: the grid alone sets the box)");
  if (!(s.grid_gap >= 0) || !std::isfinite(s.grid_gap))
    throw InputError("packing: grid gap = " + number(s.grid_gap) + " must be finite and >= 0");
  if (!(s.initial_speed >= 0) || !std::isfinite(s.initial_speed))
    throw InputError("packing: initial speed = " + number(s.initial_speed) + " must be finite and >= 0");
  const std::size_t n = s.count;
  const int dim = s.dim;
  SplitMix64 rng(s.seed);

  // Sizes: round(n / (1 + ratio)) large ones, placed at random.
  const auto n_large = static_cast<std::size_t>(std::llround(static_cast<Real>(n) / (1.0 + s.small_per_large)));
  std::vector<unsigned char> large(n, 0);
  std::fill(large.begin(), large.begin() + static_cast<std::ptrdiff_t>(n_large), 1);
  for (std::size_t k = n; k > 1; --k) std::swap(large[k - 1], large[rng.below(k)]);
  const Real d_small = static_cast<Real>(n) / (static_cast<Real>(n - n_large) + s.size_ratio * static_cast<Real>(n_large));
  const Real d_large = s.size_ratio * d_small;

  // The grid: sites per side, spacing, box.
  std::size_t side = 1;
  while (static_cast<std::size_t>(std::pow(static_cast<Real>(side), dim) + 0.5) < n) ++side;
  const Real d_max = n_large > 0 ? d_large : d_small;
  const Real spacing = std::max(s.box_side / static_cast<Real>(side), d_max * (1.0 + s.grid_gap));
  const Real box = spacing * static_cast<Real>(side);
  std::size_t sites = 1;
  for (int a = 0; a < dim; ++a) sites *= side;
  std::vector<std::size_t> order(sites);
  std::iota(order.begin(), order.end(), std::size_t{0});
  for (std::size_t k = sites; k > 1; --k) std::swap(order[k - 1], order[rng.below(k)]);
  std::sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(n));  // occupied sites in grid order

  Packing p;
  p.dim = dim;
  for (int a = 0; a < dim; ++a) p.hi[a] = box;
  Real mean_power = 0;
  for (std::size_t i = 0; i < n; ++i) mean_power += std::pow(large[i] ? d_large : d_small, dim);
  mean_power /= static_cast<Real>(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t site = order[i];
    std::array<Real, 3> x{0, 0, 0};
    for (int a = 0; a < dim; ++a) {
      x[a] = (static_cast<Real>(site % side) + 0.5) * spacing;
      site /= side;
    }
    const Real d = large[i] ? d_large : d_small;
    const Real m = std::pow(d, dim) / mean_power;
    const Real r = 0.5 * d;
    std::array<Real, 3> v{0, 0, 0};
    for (int a = 0; a < dim; ++a) {
      v[a] = s.initial_speed * (2.0 * rng.uniform() - 1.0);
    }
    p.position.push_back(x);
    p.velocity.push_back(v);
    p.radius.push_back(r);
    p.mass.push_back(m);
    p.inertia.push_back(dim == 2 ? 0.5 * m * r * r : 0.4 * m * r * r);
  }
  // Zero total momentum (masses differ, so subtract the mass-weighted mean).
  std::array<Real, 3> momentum{0, 0, 0};
  for (std::size_t i = 0; i < n; ++i)
    for (int a = 0; a < dim; ++a) momentum[a] += p.mass[i] * p.velocity[i][a];
  for (std::size_t i = 0; i < n; ++i)
    for (int a = 0; a < dim; ++a) p.velocity[i][a] -= momentum[a] / static_cast<Real>(n);  // mean mass is 1
  return p;
}

}  // namespace forcenet::dem

namespace forcenet::dem {

std::string start_name(StartKind kind) { return kind == StartKind::Grid ? "grid" : "random"; }

StartKind parse_start(const std::string& name) {
  if (name == "grid") return StartKind::Grid;
  if (name == "random") return StartKind::RandomSequential;
  throw InputError("start: '" + name + "' is not one of grid, random");
}

Packing make_packing(const PackingSpec& spec) {
  Packing p = make_grid_packing(spec);
  if (spec.start == StartKind::Grid) return p;
  const int dim = p.dim;
  const std::size_t n = p.size();
  // A second stream, so that sizes and velocities stay those of the grid start.
  SplitMix64 rng(spec.seed ^ 0x5eed5a1e5eed5a1eull);
  const Real r_max = *std::max_element(p.radius.begin(), p.radius.end());
  const Real box = p.hi[0] - p.lo[0];
  // Cells at least one largest diameter wide: a new centre only meets the
  // particles of its own and the neighbouring cells.
  const int cells = std::max(1, static_cast<int>(box / (2 * r_max)));
  const Real width = box / cells;
  std::vector<std::vector<std::uint32_t>> bucket(static_cast<std::size_t>(std::pow(cells, dim) + 0.5));
  auto cell_of = [&](const std::array<Real, 3>& x, int a) {
    return std::clamp(static_cast<int>(std::floor((x[a] - p.lo[a]) / width)), 0, cells - 1);
  };
  // Largest first (by index within a size): a small disk fits in the gaps the
  // large ones leave, the reverse is what jams random addition early.
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return p.radius[a] > p.radius[b]; });
  for (std::size_t placed_count = 0; placed_count < n; ++placed_count) {
    const std::size_t i = order[placed_count];
    const Real ri = p.radius[i];
    bool placed = false;
    for (std::uint64_t t = 0; t < kMaxPlacementTries && !placed; ++t) {
      std::array<Real, 3> x{0, 0, 0};
      for (int a = 0; a < dim; ++a) x[a] = p.lo[a] + ri + rng.uniform() * (box - 2 * ri);
      std::array<int, 3> c{0, 0, 0};
      for (int a = 0; a < dim; ++a) c[a] = cell_of(x, a);
      bool free = true;
      for (int dz = (dim == 3 ? -1 : 0); free && dz <= (dim == 3 ? 1 : 0); ++dz)
        for (int dy = -1; free && dy <= 1; ++dy)
          for (int dx = -1; free && dx <= 1; ++dx) {
            const int qx = c[0] + dx, qy = c[1] + dy, qz = c[2] + dz;
            if (qx < 0 || qy < 0 || qz < 0 || qx >= cells || qy >= cells || (dim == 3 && qz >= cells)) continue;
            const std::size_t idx = (static_cast<std::size_t>(qz) * cells + qy) * cells + qx;
            for (std::uint32_t j : bucket[idx]) {
              Real d2 = 0;
              for (int a = 0; a < dim; ++a) d2 += (x[a] - p.position[j][a]) * (x[a] - p.position[j][a]);
              const Real dij = ri + p.radius[j];
              if (d2 < dij * dij) {
                free = false;
                break;
              }
            }
          }
      if (!free) continue;
      p.position[i] = x;
      bucket[(static_cast<std::size_t>(dim == 3 ? c[2] : 0) * cells + c[1]) * cells + c[0]].push_back(
          static_cast<std::uint32_t>(i));
      placed = true;
    }
    if (!placed)
      throw InputError("random start: particle " + std::to_string(i + 1) + " (the " +
                       std::to_string(placed_count + 1) + "th placed, largest first) of " + std::to_string(n) +
                       " found no free place in " + std::to_string(kMaxPlacementTries) +
                       " tries; the box is too full for random sequential addition");
  }
  return p;
}

}  // namespace forcenet::dem
