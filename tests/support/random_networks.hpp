// Random contact networks for property tests: contact-like graphs (random
// geometric graphs in 2D and 3D with a realistic mean degree), small dense
// graphs with many cliques, and force distributions with ties or extreme
// ranges. Deterministic for a given seed.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "forcenet/topology/contact_network.hpp"

namespace forcenet::testing {

enum class ForceLaw {
  Exponential,  // exp(1) like the tail of real force PDFs
  Ties,         // a handful of distinct values: many exact ties
  Extreme,      // log-uniform over 1e-12 .. 1e12
  Equal         // every force the same
};

struct RandomNetworkSpec {
  int dim = 2;
  std::size_t particles = 60;
  double mean_degree = 4.0;       // contact-like graphs: target Z
  ForceLaw forces = ForceLaw::Exponential;
  std::size_t isolated = 0;       // extra particles with no contact at all
  std::size_t pieces = 1;         // disconnected copies placed far apart
  bool sparse_ids = true;         // ids not 0..N-1 (gaps, shuffled)
  double zero_force_fraction = 0; // contacts with force exactly 0
};

inline double draw_force(ForceLaw law, std::mt19937_64& rng) {
  switch (law) {
    case ForceLaw::Exponential: return std::exponential_distribution<double>(1.0)(rng) + 1e-3;
    case ForceLaw::Ties: return 0.5 * static_cast<double>(1 + rng() % 5);
    case ForceLaw::Extreme: return std::pow(10.0, std::uniform_real_distribution<double>(-12, 12)(rng));
    case ForceLaw::Equal: return 1.0;
  }
  return 1.0;
}

// A random geometric graph: points uniform in a unit box, contacts between
// points closer than the radius that gives the requested mean degree.
inline topology::ContactNetwork random_contact_network(const RandomNetworkSpec& spec, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  topology::ContactNetwork net(spec.dim);
  const std::size_t per_piece = spec.particles;
  const std::size_t total = per_piece * spec.pieces + spec.isolated;

  std::vector<ParticleId> ids(total);
  for (std::size_t k = 0; k < total; ++k) ids[k] = spec.sparse_ids ? static_cast<ParticleId>(7 * k + 3 + (k % 3)) : static_cast<ParticleId>(k);
  if (spec.sparse_ids) std::shuffle(ids.begin(), ids.end(), rng);
  for (auto id : ids) net.add_particle(id);

  // Volume of the unit ball in dim d times n r^d = mean degree.
  const double ball = spec.dim == 2 ? M_PI : 4.0 * M_PI / 3.0;
  const double r = std::pow(spec.mean_degree / (ball * static_cast<double>(per_piece)), 1.0 / spec.dim);
  for (std::size_t piece = 0; piece < spec.pieces; ++piece) {
    std::vector<std::array<double, 3>> x(per_piece);
    for (auto& p : x) p = {unit(rng), unit(rng), spec.dim == 3 ? unit(rng) : 0.0};
    const std::size_t base = piece * per_piece;
    for (std::size_t a = 0; a < per_piece; ++a)
      for (std::size_t b = a + 1; b < per_piece; ++b) {
        double d2 = 0;
        for (int k = 0; k < 3; ++k) d2 += (x[a][k] - x[b][k]) * (x[a][k] - x[b][k]);
        if (d2 >= r * r) continue;
        double f = draw_force(spec.forces, rng);
        if (spec.zero_force_fraction > 0 && unit(rng) < spec.zero_force_fraction) f = 0;
        net.add_contact(static_cast<ParticleIndex>(base + a), static_cast<ParticleIndex>(base + b), f);
      }
  }
  return net;
}

// A small dense random graph (Erdos-Renyi G(n, p)): many triangles and
// tetrahedra, so clique filling and higher homology are exercised.
inline topology::ContactNetwork random_dense_network(std::size_t n, double p, ForceLaw law, std::uint64_t seed,
                                                     int dim = 3) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  topology::ContactNetwork net(dim);
  for (std::size_t k = 0; k < n; ++k) net.add_particle(static_cast<ParticleId>(k * 2 + 1));
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b)
      if (unit(rng) < p) net.add_contact(static_cast<ParticleIndex>(a), static_cast<ParticleIndex>(b), draw_force(law, rng));
  return net;
}

}  // namespace forcenet::testing
