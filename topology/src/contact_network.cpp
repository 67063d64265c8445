#include "forcenet/topology/contact_network.hpp"

#include <cmath>
#include <string>

#include "forcenet/error.hpp"

namespace forcenet::topology {

namespace {
constexpr std::string_view kWallNames[] = {"x-", "x+", "y-", "y+", "z-", "z+"};
}

std::string_view wall_name(Wall wall) noexcept { return kWallNames[static_cast<int>(wall)]; }

std::optional<Wall> parse_wall(std::string_view name) noexcept {
  for (int w = 0; w < 6; ++w)
    if (name == kWallNames[w]) return static_cast<Wall>(w);
  return std::nullopt;
}

int wall_axis(Wall wall) noexcept { return static_cast<int>(wall) / 2; }

ContactNetwork::ContactNetwork(int dim) { set_dim(dim); }

void ContactNetwork::set_dim(int dim) {
  if (dim != 0 && dim != 2 && dim != 3)
    throw InputError("dimension must be 2 or 3, got " + std::to_string(dim));
  dim_ = dim;
}

ParticleIndex ContactNetwork::add_particle(ParticleId id) {
  if (id < 0) throw InputError("particle id " + std::to_string(id) + " is negative");
  if (ids_.size() >= std::numeric_limits<ParticleIndex>::max())
    throw InputError("too many particles for a 32-bit particle index");
  const auto index = static_cast<ParticleIndex>(ids_.size());
  if (!index_of_.emplace(id, index).second)
    throw InputError("particle id " + std::to_string(id) + " appears twice");
  ids_.push_back(id);
  positions_.push_back({0, 0, 0});
  radii_.push_back(0);
  has_geometry_.push_back(0);
  return index;
}

ParticleIndex ContactNetwork::particle(ParticleId id) {
  if (auto found = find(id)) return *found;
  return add_particle(id);
}

std::optional<ParticleIndex> ContactNetwork::find(ParticleId id) const {
  auto it = index_of_.find(id);
  if (it == index_of_.end()) return std::nullopt;
  return it->second;
}

void ContactNetwork::set_geometry(ParticleIndex p, const std::array<Coord, 3>& position, Coord radius) {
  check_particle(p);
  for (Coord x : position)
    if (!std::isfinite(x)) throw InputError("particle position is not finite");
  if (!(radius > 0) || !std::isfinite(radius)) throw InputError("particle radius must be positive and finite");
  positions_[p] = position;
  radii_[p] = radius;
  if (!has_geometry_[p]) {
    has_geometry_[p] = 1;
    ++geometry_count_;
  }
}

bool ContactNetwork::has_geometry() const noexcept {
  return !ids_.empty() && geometry_count_ == ids_.size();
}

void ContactNetwork::check_particle(ParticleIndex p) const {
  if (p >= ids_.size())
    throw InputError("particle index " + std::to_string(p) + " out of range (" +
                     std::to_string(ids_.size()) + " particles)");
}

void ContactNetwork::check_force(Force f, const char* what) {
  if (std::isnan(f)) throw InputError(std::string(what) + " is NaN");
  if (std::isinf(f)) throw InputError(std::string(what) + " is infinite");
  if (f < 0) throw InputError(std::string(what) + " is negative");
}

void ContactNetwork::add_contact(ParticleIndex i, ParticleIndex j, Force force, Force normal,
                                 Force tangential) {
  check_particle(i);
  check_particle(j);
  if (i == j) throw InputError("particle " + std::to_string(ids_[i]) + " is in contact with itself");
  check_force(force, "contact force");
  i_.push_back(i);
  j_.push_back(j);
  force_.push_back(force);
  normal_.push_back(normal);
  tangential_.push_back(tangential);
}

void ContactNetwork::add_wall_contact(ParticleIndex p, Wall wall, Force force, Force normal,
                                      Force tangential) {
  check_particle(p);
  check_force(force, "wall contact force");
  if (dim_ == 2 && wall_axis(wall) == 2)
    throw InputError("wall " + std::string(wall_name(wall)) + " in a 2D network");
  wall_particle_.push_back(p);
  wall_.push_back(wall);
  wall_force_.push_back(force);
  wall_normal_.push_back(normal);
  wall_tangential_.push_back(tangential);
}

std::vector<std::size_t> ContactNetwork::degrees(bool count_walls) const {
  std::vector<std::size_t> degree(ids_.size(), 0);
  for (std::size_t c = 0; c < i_.size(); ++c) {
    ++degree[i_[c]];
    ++degree[j_[c]];
  }
  if (count_walls)
    for (ParticleIndex p : wall_particle_) ++degree[p];
  return degree;
}

std::size_t ContactNetwork::memory_bytes() const noexcept {
  // A node of the id map holds the next pointer and the (id, index) pair:
  // 24 bytes, a 32-byte block from malloc; each bucket is one pointer.
  constexpr std::size_t kMapNode = 32;
  const std::size_t particles = ids_.size(), contacts = force_.size(), walls = wall_particle_.size();
  return particles * (sizeof(ParticleId) + sizeof(std::array<Coord, 3>) + sizeof(Coord) + 1) +
         index_of_.size() * kMapNode + index_of_.bucket_count() * sizeof(void*) +
         contacts * (2 * sizeof(ParticleIndex) + 3 * sizeof(Force)) +
         walls * (sizeof(ParticleIndex) + sizeof(Wall) + 3 * sizeof(Force));
}

}  // namespace forcenet::topology
