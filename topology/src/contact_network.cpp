#include "forcenet/topology/contact_network.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "forcenet/error.hpp"
#include "workspace.hpp"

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
  if (!sparse_ && !fits_dense(id)) go_sparse();
  if (sparse_) {
    if (!index_of_.emplace(id, index).second)
      throw InputError("particle id " + std::to_string(id) + " appears twice");
  } else {
    const auto slot = static_cast<std::size_t>(id);
    if (slot >= dense_.size()) dense_.resize(std::max(slot + 1, 2 * dense_.size()), kNoIndex);
    if (dense_[slot] != kNoIndex) throw InputError("particle id " + std::to_string(id) + " appears twice");
    dense_[slot] = index;
  }
  ids_.push_back(id);
  if (geometry_) {
    positions_.push_back({0, 0, 0});
    radii_.push_back(0);
    has_geometry_.push_back(0);
  }
  return index;
}

std::optional<ParticleIndex> ContactNetwork::find_sparse(ParticleId id) const {
  auto it = index_of_.find(id);
  if (it == index_of_.end()) return std::nullopt;
  return it->second;
}

namespace {
// The flat table may hold up to this many slots per particle (plus a floor for
// small networks) before the ids count as sparse: 8 slots of 4 bytes cost less
// than the 40 or so bytes a hash map spends per particle.
constexpr std::uint64_t kDenseSlack = 8;
constexpr std::uint64_t kDenseFloor = 1u << 16;
}  // namespace

bool ContactNetwork::fits_dense(ParticleId id) const noexcept {
  const auto slot = static_cast<std::uint64_t>(id);
  return slot < dense_.size() || slot < kDenseFloor + kDenseSlack * std::max<std::uint64_t>(ids_.size() + 1, expected_);
}

void ContactNetwork::go_sparse() {
  index_of_.reserve(ids_.size() + 1);
  for (std::size_t p = 0; p < ids_.size(); ++p) index_of_.emplace(ids_[p], static_cast<ParticleIndex>(p));
  dense_.clear();
  dense_.shrink_to_fit();
  sparse_ = true;
}

void ContactNetwork::reserve(std::size_t particles, std::size_t contacts) {
  ids_.reserve(particles);
  if (geometry_) {
    positions_.reserve(particles);
    radii_.reserve(particles);
    has_geometry_.reserve(particles);
  }
  if (sparse_) index_of_.reserve(particles);
  i_.reserve(contacts);
  j_.reserve(contacts);
  force_.reserve(contacts);
  if (parts_) {
    normal_.reserve(contacts);
    tangential_.reserve(contacts);
  }
}

void ContactNetwork::start_geometry() {
  positions_.reserve(ids_.capacity());
  radii_.reserve(ids_.capacity());
  has_geometry_.reserve(ids_.capacity());
  positions_.assign(ids_.size(), {0, 0, 0});
  radii_.assign(ids_.size(), 0);
  has_geometry_.assign(ids_.size(), 0);
  geometry_ = true;
}

void ContactNetwork::start_parts() {
  normal_.reserve(i_.capacity());
  tangential_.reserve(i_.capacity());
  normal_.assign(i_.size(), kUnknown);
  tangential_.assign(i_.size(), kUnknown);
  parts_ = true;
}

void ContactNetwork::add_particles(std::span<const ParticleId> ids) {
  if (!sparse_ && !ids.empty()) {
    // Size the flat table once, from the largest id, when it stays dense.
    ParticleId top = 0;
    for (ParticleId id : ids) top = std::max(top, id);
    if (top >= 0 && static_cast<std::uint64_t>(top) < kDenseFloor + kDenseSlack * (ids_.size() + ids.size()) &&
        static_cast<std::size_t>(top) >= dense_.size())
      dense_.resize(static_cast<std::size_t>(top) + 1, kNoIndex);
  }
  reserve(ids_.size() + ids.size(), force_.size());
  for (ParticleId id : ids) add_particle(id);
}

void ContactNetwork::set_geometry(ParticleIndex p, const std::array<Coord, 3>& position, Coord radius) {
  check_particle(p);
  for (Coord x : position)
    if (!std::isfinite(x)) throw InputError("particle position is not finite");
  if (!(radius > 0) || !std::isfinite(radius)) throw InputError("particle radius must be positive and finite");
  if (!geometry_) start_geometry();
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

void ContactNetwork::reject_contact(ParticleIndex i, ParticleIndex j, Force force) const {
  check_particle(i);
  check_particle(j);
  if (i == j) throw InputError("particle " + std::to_string(ids_[i]) + " is in contact with itself");
  check_force(force, "contact force");
  throw Error("ContactNetwork::reject_contact: the contact is valid");  // unreachable: add_contact's test failed
}

namespace {

// keys[c] = {key of record c, c}: the first record whose key an earlier one
// has, with the earliest record of that key, by sorting.
std::optional<std::pair<std::size_t, std::size_t>> first_repeat_by_sorting(
    std::vector<std::pair<std::uint64_t, std::size_t>> keys) {
  std::sort(keys.begin(), keys.end());
  std::optional<std::pair<std::size_t, std::size_t>> found;
  for (std::size_t k = 1, first = 0; k < keys.size(); ++k) {
    if (keys[k].first != keys[k - 1].first) {
      first = k;
    } else if (k == first + 1 && (!found || keys[k].second < found->first)) {
      found = std::pair{keys[k].second, keys[first].second};
    }
  }
  return found;
}

}  // namespace

std::optional<std::pair<std::size_t, std::size_t>> ContactNetwork::first_repeated_contact() const {
  const std::size_t n = i_.size(), particles = ids_.size();
  if (n < 2) return std::nullopt;
  if (n >= std::numeric_limits<std::uint32_t>::max()) {
    // Beyond 32-bit contact indices (never met): sort (pair, contact) keys.
    std::vector<std::pair<std::uint64_t, std::size_t>> keys(n);
    for (std::size_t c = 0; c < n; ++c)
      keys[c] = {(std::uint64_t{std::min(i_[c], j_[c])} << 32) | std::max(i_[c], j_[c]), c};
    return first_repeat_by_sorting(std::move(keys));
  }
  const auto lo = [&](std::size_t c) { return std::min(i_[c], j_[c]); };
  const auto hi = [&](std::size_t c) { return std::max(i_[c], j_[c]); };
  // Most writers list the contacts particle by particle (lower index first):
  // then the pairs are already grouped, and when they also rise within each
  // group no pair can repeat. One sequential pass finds out, and spares the
  // scratch arrays with their fresh pages (docs/performance.md, "Readers and
  // writers": for the readers, which check every network they make, fresh
  // pages cost as much as the parsing).
  bool grouped = true, rising = true;
  for (std::size_t c = 1; c < n && grouped; ++c) {
    const auto a = lo(c - 1), b = lo(c);
    grouped = a <= b;
    rising = rising && (a < b || (a == b && hi(c - 1) < hi(c)));
  }
  if (grouped && rising) return std::nullopt;
  constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  if (grouped) {
    // The general pass below with the contacts in their own order: the first
    // repeat met is the first one in the list.
    detail::Pooled<std::uint32_t> mark_p;
    auto& mark = *mark_p;
    mark.assign(particles, kNone);
    for (std::size_t c = 0; c < n; ++c) {
      const std::uint32_t m = mark[hi(c)];
      if (m != kNone && lo(m) == lo(c)) return std::pair{c, std::size_t{m}};
      mark[hi(c)] = static_cast<std::uint32_t>(c);
    }
    return std::nullopt;
  }
  // Contacts grouped by their lower particle index, in contact order within a
  // group (a stable counting sort); within a group a stamp per higher index
  // finds a repeat, and the group's contacts come in increasing order, so the
  // first repeat seen of a pair is its second listing.
  detail::Pooled<std::uint32_t> start_p, rows_p, stamp_p, first_p;
  auto& start = *start_p;
  auto& rows = *rows_p;
  auto& stamp = *stamp_p;
  auto& first = *first_p;
  start.assign(particles + 1, 0);
  for (std::size_t c = 0; c < n; ++c) ++start[std::min(i_[c], j_[c]) + 1];
  for (std::size_t p = 0; p < particles; ++p) start[p + 1] += start[p];
  rows.resize(n);
  for (std::size_t c = 0; c < n; ++c) rows[start[std::min(i_[c], j_[c])]++] = static_cast<std::uint32_t>(c);
  // start[p] is now the end of group p, the beginning of group p + 1.
  stamp.assign(particles, kNone);
  first.resize(particles);
  std::size_t repeat = n, earliest = 0;
  std::uint32_t begin = 0;
  for (std::size_t p = 0; p < particles; ++p) {
    const std::uint32_t end = start[p];
    for (std::uint32_t k = begin; k < end; ++k) {
      const std::uint32_t c = rows[k];
      const ParticleIndex q = hi(c);  // the pair's higher particle index
      if (stamp[q] == p) {
        if (c < repeat) {
          repeat = c;
          earliest = first[q];
        }
      } else {
        stamp[q] = static_cast<std::uint32_t>(p);
        first[q] = c;
      }
    }
    begin = end;
  }
  if (repeat == n) return std::nullopt;
  return std::pair{repeat, earliest};
}

std::optional<std::pair<std::size_t, std::size_t>> ContactNetwork::first_repeated_wall_contact() const {
  const std::size_t n = wall_particle_.size();
  if (n < 2) return std::nullopt;
  // Wall contacts are few (a boundary layer): sorting (particle, wall, index) keys is cheap.
  std::vector<std::pair<std::uint64_t, std::size_t>> keys(n);
  for (std::size_t c = 0; c < n; ++c)
    keys[c] = {(std::uint64_t{wall_particle_[c]} << 3) | static_cast<std::uint64_t>(wall_[c]), c};
  return first_repeat_by_sorting(std::move(keys));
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
  // 24 bytes, a 32-byte block from malloc; each bucket is one pointer. The
  // flat table counts whole, since every slot of it is written when it grows.
  constexpr std::size_t kMapNode = 32;
  const std::size_t particles = ids_.size(), contacts = force_.size(), walls = wall_particle_.size();
  return particles * (sizeof(ParticleId) + sizeof(std::array<Coord, 3>) + sizeof(Coord) + 1) +
         dense_.size() * sizeof(ParticleIndex) +
         index_of_.size() * kMapNode + index_of_.bucket_count() * sizeof(void*) +
         contacts * (2 * sizeof(ParticleIndex) + 3 * sizeof(Force)) +
         walls * (sizeof(ParticleIndex) + sizeof(Wall) + 3 * sizeof(Force));
}

}  // namespace forcenet::topology
