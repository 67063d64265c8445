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
