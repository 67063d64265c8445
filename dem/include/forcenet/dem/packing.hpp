// Initial conditions of the paper's protocol (Sec. III): bidisperse disks or
// spheres (diameters 1 : 1.4, numbers small : large = 2 : 1) on a square or
// cubic grid with seeded random velocities, in units of d_ave and m_bar.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "forcenet/dem/types.hpp"

namespace forcenet::dem {

// Where the particles start: on the grid (the paper's start), or placed one
// by one at uniformly random non-overlapping positions in the same box with
// the same sizes and velocities (random sequential addition), so that rho0 is
// the same.
enum class StartKind { Grid, RandomSequential };
std::string start_name(StartKind kind);       // "grid", "random"
StartKind parse_start(const std::string& name);  // throws InputError naming the accepted values

struct PackingSpec {
  int dim = 2;
  StartKind start = StartKind::Grid;  // make_packing only; make_grid_packing ignores it
  std::size_t count = 2000;       // particles
  Real size_ratio = 1.4;          // d_large / d_small
  Real small_per_large = 2.0;     // number ratio small : large
  // The box side the paper starts from (50 in 2D, 20 in 3D). The grid must
  // also fit: its spacing is at least d_large * (1 + grid_gap), so the box is
  // max(box_side, sites per side * that spacing) (docs/dem.md explains why).
  Real box_side = 50;
  Real grid_gap = 0.01;
  Real initial_speed = 0;         // each velocity component uniform in [-s, s], then zero mean
  std::uint64_t seed = 1;
};

// Particles of a packing: diameters scaled so their mean is exactly 1 (d_ave),
// masses proportional to d^dim with mean exactly 1 (m_bar; for 2D this is
// the disk thickness the paper chooses), moments of inertia of a uniform disk
// (m r^2 / 2) or sphere (2 m r^2 / 5).
struct Packing {
  int dim = 2;
  std::array<Real, 3> lo{0, 0, 0}, hi{0, 0, 0};
  std::vector<std::array<Real, 3>> position, velocity;
  std::vector<Real> radius, mass, inertia;
  std::size_t size() const noexcept { return radius.size(); }
};

// The most particles make_grid_packing accepts (indices are 32-bit; memory
// runs out long before).
inline constexpr std::size_t kMaxPackingCount = std::size_t{1} << 28;

// Throws InputError naming the field for impossible specs: dim not 2 or 3,
// count 0 or above kMaxPackingCount, size ratio < 1, negative or non-finite
// number ratio, box side, grid gap or initial speed.
Packing make_grid_packing(const PackingSpec& spec);

// The start spec.start asks for. RandomSequential: the grid packing's sizes,
// masses and velocities, with each particle (largest first, then by index) put at the first
// of up to kMaxPlacementTries uniformly random centres, inside the walls, that
// overlaps no particle placed before it; the seed's stream of the grid is
// untouched (the placements draw from a second stream). Throws InputError when
// a particle finds no place (a box too full for random addition).
inline constexpr std::uint64_t kMaxPlacementTries = 1000000;
Packing make_packing(const PackingSpec& spec);

// A small seeded generator whose stream is the same on every platform
// (splitmix64), so that a seed means the same initial state everywhere.
class SplitMix64 {
public:
  explicit SplitMix64(std::uint64_t seed) noexcept : state_(seed) {}
  std::uint64_t next() noexcept {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  Real uniform() noexcept { return static_cast<Real>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
  std::uint64_t below(std::uint64_t n) noexcept { return next() % n; }

private:
  std::uint64_t state_;
};

}  // namespace forcenet::dem
