// ContactNetwork: the one network type every front-end produces and the
// topology library consumes. Particles are dense indices 0..N-1 that remember
// the id the input gave them; particle-particle contacts form the graph; wall
// contacts are kept apart and are never vertices.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <span>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "forcenet/topology/huge_pages.hpp"
#include "forcenet/topology/types.hpp"

namespace forcenet::topology {

enum class Wall : std::uint8_t { XMinus, XPlus, YMinus, YPlus, ZMinus, ZPlus };

// "x-", "x+", "y-", "y+", "z-", "z+".
std::string_view wall_name(Wall wall) noexcept;
std::optional<Wall> parse_wall(std::string_view name) noexcept;
// Index of the axis a wall is normal to (0, 1 or 2).
int wall_axis(Wall wall) noexcept;

class ContactNetwork {
public:
  // dim is 2, 3, or 0 for "not known" (a contact file without a dim line or positions).
  explicit ContactNetwork(int dim = 0);

  int dim() const noexcept { return dim_; }
  void set_dim(int dim);

  // --- particles ---------------------------------------------------------
  // Adds a particle with the given original id; throws InputError if the id exists.
  ParticleIndex add_particle(ParticleId id);
  // The index of an id, adding the particle if it is new.
  ParticleIndex particle(ParticleId id) {
    if (auto found = find(id)) return *found;
    return add_particle(id);
  }
  // Inline: readers call it twice a contact.
  std::optional<ParticleIndex> find(ParticleId id) const {
    if (sparse_) return find_sparse(id);
    if (id < 0 || static_cast<std::uint64_t>(id) >= dense_.size()) return std::nullopt;
    const ParticleIndex p = dense_[static_cast<std::size_t>(id)];
    if (p == kNoIndex) return std::nullopt;
    return p;
  }
  // Room for `particles` particles and `contacts` contacts, so that a reader
  // that knows the counts (a LAMMPS block header) grows nothing while it adds.
  void reserve(std::size_t particles, std::size_t contacts = 0);
  // The most particles the network will have (e.g. twice the contacts, when
  // they are named by the contacts): the flat id table then serves ids up to
  // kDenseSlack times that, even when a large id comes first. Without it an
  // early large id of an unsorted contact list (ids 1..75000 in LAMMPS's
  // order) sent every lookup to the hash map.
  void expect_particles(std::size_t particles) noexcept { expected_ = particles; }
  // Adds particles with these ids, in order (indices particle_count() onward);
  // throws InputError, as add_particle does, at the first negative or repeated id.
  void add_particles(std::span<const ParticleId> ids);

  std::size_t particle_count() const noexcept { return ids_.size(); }
  ParticleId id(ParticleIndex p) const { return ids_[p]; }
  std::span<const ParticleId> ids() const noexcept { return ids_; }

  // Optional geometry: either every particle has a position and radius, or none.
  void set_geometry(ParticleIndex p, const std::array<Coord, 3>& position, Coord radius);
  bool has_geometry() const noexcept;
  // {0, 0, 0} and 0 for a particle without geometry.
  const std::array<Coord, 3>& position(ParticleIndex p) const {
    static constexpr std::array<Coord, 3> kOrigin{0, 0, 0};
    return geometry_ ? positions_[p] : kOrigin;
  }
  Coord radius(ParticleIndex p) const { return geometry_ ? radii_[p] : 0; }

  // --- particle-particle contacts ---------------------------------------
  // force is the magnitude used by the filtration; normal and tangential are
  // optional parts (NaN when unknown). Throws InputError for i == j, a negative
  // or non-finite force, or an index out of range. Duplicates are not checked
  // here (readers check them with a line number; the filtration rejects them).
  // Inline: the readers call it once a contact.
  void add_contact(ParticleIndex i, ParticleIndex j, Force force, Force normal = kUnknown,
                   Force tangential = kUnknown) {
    if (i >= ids_.size() || j >= ids_.size() || i == j || !(force >= 0 && force <= kLargest)) [[unlikely]]
      reject_contact(i, j, force);
    if (!parts_ && (!std::isnan(normal) || !std::isnan(tangential))) [[unlikely]]
      start_parts();
    i_.push_back(i);
    j_.push_back(j);
    force_.push_back(force);
    if (parts_) {
      normal_.push_back(normal);
      tangential_.push_back(tangential);
    }
  }

  std::size_t contact_count() const noexcept { return force_.size(); }
  ParticleIndex contact_i(std::size_t c) const { return i_[c]; }
  ParticleIndex contact_j(std::size_t c) const { return j_[c]; }
  Force force(std::size_t c) const { return force_[c]; }
  Force normal_force(std::size_t c) const { return parts_ ? normal_[c] : kUnknown; }
  Force tangential_force(std::size_t c) const { return parts_ ? tangential_[c] : kUnknown; }
  std::span<const ParticleIndex> contact_i() const noexcept { return i_; }
  std::span<const ParticleIndex> contact_j() const noexcept { return j_; }
  std::span<const Force> forces() const noexcept { return force_; }

  // The rule on repeated contacts, one for every builder (the readers, the
  // Python arrays, the filtration): a pair of particles is in contact at most
  // once, and a particle touches a wall at most once. add_contact does not
  // check it (it would need a lookup per contact); builders ask once, at the
  // end, and word the error for their input.
  //
  // The first contact that repeats the pair of particles of an earlier one
  // (in either order), as {repeat, first}: the smallest such contact index and
  // the index of the earliest contact of the same pair; nullopt when every pair
  // is listed once. Linear in particles plus contacts: one pass when the
  // contacts come grouped by their lower index, else a counting sort by the
  // lower index (scratch arrays kept across calls).
  std::optional<std::pair<std::size_t, std::size_t>> first_repeated_contact() const;
  // The same for wall contacts: the first one that repeats the (particle,
  // wall) of an earlier one, with the earliest of that pair.
  std::optional<std::pair<std::size_t, std::size_t>> first_repeated_wall_contact() const;

  // --- wall contacts -----------------------------------------------------
  void add_wall_contact(ParticleIndex p, Wall wall, Force force, Force normal = kUnknown,
                        Force tangential = kUnknown);
  std::size_t wall_contact_count() const noexcept { return wall_particle_.size(); }
  ParticleIndex wall_contact_particle(std::size_t c) const { return wall_particle_[c]; }
  Wall wall_contact_wall(std::size_t c) const { return wall_[c]; }
  Force wall_contact_force(std::size_t c) const { return wall_force_[c]; }
  Force wall_contact_normal(std::size_t c) const { return wall_normal_[c]; }
  Force wall_contact_tangential(std::size_t c) const { return wall_tangential_[c]; }

  // Number of contacts (particle-particle plus wall) of every particle.
  std::vector<std::size_t> degrees(bool count_walls = true) const;

  // Bytes the network occupies in memory, as resident pages count them: the
  // elements held (not the vectors' spare capacity, which is never touched)
  // and the id map's nodes and buckets. For the memory budget (resources.hpp).
  std::size_t memory_bytes() const noexcept;

  static constexpr Force kUnknown = std::numeric_limits<Force>::quiet_NaN();

private:
  void check_particle(ParticleIndex p) const;
  static void check_force(Force f, const char* what);
  static constexpr Force kLargest = std::numeric_limits<Force>::max();
  // Throws what add_contact's checks, in their order, find wrong.
  [[noreturn]] void reject_contact(ParticleIndex i, ParticleIndex j, Force force) const;
  // The first contact with a normal or tangential part: the arrays of parts
  // begin, NaN for the contacts before it.
  void start_parts();
  void start_geometry();

  int dim_ = 0;
  // The id -> index map. Ids are usually 0..N-1 or 1..N (LAMMPS, DEM
  // output), so a flat table indexed by id serves the common case with one
  // load per lookup; ids too sparse for it (see kDenseSlack) move every entry
  // to the hash map once, for good.
  static constexpr ParticleIndex kNoIndex = std::numeric_limits<ParticleIndex>::max();
  bool fits_dense(ParticleId id) const noexcept;
  std::optional<ParticleIndex> find_sparse(ParticleId id) const;
  void go_sparse();
  // The arrays that grow with the input sit on huge pages (huge_pages.hpp):
  // a fresh process spent most of its reading time on their first touch.
  template <class T>
  using Array = std::vector<T, detail::HugePageAllocator<T>>;
  Array<ParticleId> ids_;
  Array<ParticleIndex> dense_;  // dense_[id]: index of id, or kNoIndex
  bool sparse_ = false;
  std::size_t expected_ = 0;  // expect_particles
  std::unordered_map<ParticleId, ParticleIndex> index_of_;  // only when sparse_
  // Geometry and the force parts are stored only once some particle or
  // contact has them (most contact files have neither): half the bytes of a
  // contact and four fifths of a particle's are otherwise never written.
  bool geometry_ = false;  // positions_, radii_, has_geometry_ span every particle
  Array<std::array<Coord, 3>> positions_;
  Array<Coord> radii_;
  Array<unsigned char> has_geometry_;
  std::size_t geometry_count_ = 0;

  Array<ParticleIndex> i_, j_;
  Array<Force> force_;
  bool parts_ = false;  // normal_, tangential_ span every contact
  Array<Force> normal_, tangential_;

  std::vector<ParticleIndex> wall_particle_;
  std::vector<Wall> wall_;
  std::vector<Force> wall_force_, wall_normal_, wall_tangential_;
};

}  // namespace forcenet::topology
