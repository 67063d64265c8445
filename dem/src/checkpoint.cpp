// Checkpoints: the whole dynamic state in a binary format that restores the
// same bits, so a resumed run equals one never stopped (--resume).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <string>
#include <type_traits>
#include <istream>
#include <optional>
#include <ostream>

#include "forcenet/dem/simulation.hpp"
#include "forcenet/error.hpp"

namespace forcenet::dem {

namespace {

template <class T>
void write_pod(std::ostream& out, const T& value) {
  out.write(reinterpret_cast<const char*>(&value), sizeof(T));
}
template <class T>
void read_pod(std::istream& in, T& value) {
  in.read(reinterpret_cast<char*>(&value), sizeof(T));
  if (!in) throw InputError("checkpoint is truncated");
}
template <class T>
void write_vector(std::ostream& out, const std::vector<T>& v) {
  write_pod(out, static_cast<std::uint64_t>(v.size()));
  if (!v.empty()) out.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(T)));
}
// The bytes left in `in` after its position, when it can tell (a file or a
// string stream can; a pipe cannot).
std::optional<std::uint64_t> bytes_left(std::istream& in) {
  const auto here = in.tellg();
  if (here < 0) {
    in.clear();
    return std::nullopt;
  }
  in.seekg(0, std::ios::end);
  const auto end = in.tellg();
  in.clear();
  in.seekg(here);
  if (end < here || !in) {
    in.clear();
    return std::nullopt;
  }
  return static_cast<std::uint64_t>(end - here);
}

// Reads a length and then the elements. A length the rest of the stream
// cannot hold is refused before anything is allocated; where the stream
// cannot say how much is left, the elements are read in chunks, so that a
// corrupt length fails at the end of the data instead of allocating first.
template <class T>
void read_vector(std::istream& in, std::vector<T>& v, std::uint64_t max_size) {
  std::uint64_t n = 0;
  read_pod(in, n);
  if (n > max_size) throw InputError("checkpoint is corrupt (an array is too long)");
  if (const auto left = bytes_left(in); left && n > *left / sizeof(T))
    throw InputError("checkpoint is corrupt (an array of " + std::to_string(n) + " entries is longer than the " +
                     std::to_string(*left) + " bytes left)");
  v.clear();
  constexpr std::uint64_t kChunk = std::uint64_t{1} << 16;
  for (std::uint64_t done = 0; done < n;) {
    const std::uint64_t take = std::min(kChunk, n - done);
    v.resize(static_cast<std::size_t>(done + take));
    in.read(reinterpret_cast<char*>(v.data() + done), static_cast<std::streamsize>(take * sizeof(T)));
    if (!in) throw InputError("checkpoint is truncated");
    done += take;
  }
}

// Each per-particle array holds exactly one finite entry per particle.
template <class T>
void read_per_particle(std::istream& in, std::vector<T>& v, std::uint64_t n, const char* what) {
  read_vector(in, v, n);
  if (v.size() != n) throw InputError(std::string("checkpoint is corrupt (") + what + " has the wrong length)");
  for (const auto& x : v) {
    if constexpr (std::is_arithmetic_v<T>) {
      if (!std::isfinite(x)) throw InputError(std::string("checkpoint is corrupt (") + what + " is not finite)");
    } else {
      if (!x.allFinite()) throw InputError(std::string("checkpoint is corrupt (") + what + " is not finite)");
    }
  }
}

void positive(const std::vector<double>& v, const char* what) {
  for (double x : v)
    if (!(x > 0)) throw InputError(std::string("checkpoint is corrupt (") + what + " is not positive)");
}

constexpr char kMagic[8] = {'F', 'N', 'D', 'E', 'M', 'S', 'T', '1'};

}  // namespace

// The format: a header (magic, dimension, particle count, integrator, dt,
// k_n, gamma_n, mu, step, started flag), then each state struct's part in
// the order save_state() writes them. Every load() reads and checks its part
// into the struct it is called on, which save_state's caller keeps apart
// from the running simulation until every part is accepted.

template <int D>
void Simulation<D>::Walls::save(std::ostream& out) const {
  write_pod(out, speed);
  write_pod(out, lo);
  write_pod(out, hi);
}

template <int D>
void Simulation<D>::Walls::load(std::istream& in) {
  read_pod(in, speed);
  read_pod(in, lo);
  read_pod(in, hi);
  // The extent too must be finite: the cell grid is sized from it.
  if (!std::isfinite(speed) || !lo.allFinite() || !hi.allFinite() || !(hi.array() > lo.array()).all() ||
      !(hi - lo).allFinite())
    throw InputError("checkpoint is corrupt (the box or the wall speed)");
}

template <int D>
void Simulation<D>::Bodies::save(std::ostream& out) const {
  write_vector(out, radius);
  write_vector(out, mass);
  write_vector(out, inv_inertia);
}

template <int D>
void Simulation<D>::Bodies::load(std::istream& in, std::uint64_t n) {
  read_per_particle(in, radius, n, "a radius");
  read_per_particle(in, mass, n, "a mass");
  read_per_particle(in, inv_inertia, n, "an inverse inertia");
  positive(radius, "a radius");
  positive(mass, "a mass");
  positive(inv_inertia, "an inverse inertia");
  inv_mass.resize(n);
  lever.resize(n);
  for (std::size_t p = 0; p < n; ++p) {
    inv_mass[p] = 1.0 / mass[p];
    // The expression of add_particle(), so a resumed run has the same bits.
    lever[p] = radius[p] * radius[p] * inv_inertia[p];
  }
  radius_max = *std::max_element(radius.begin(), radius.end());
}

template <int D>
void Simulation<D>::Motion::save(std::ostream& out) const {
  for (const auto* a : {&x, &v, &acc, &d1, &d2, &d3, &d4}) write_vector(out, *a);
  for (const auto* a : {&w, &wacc, &s1, &s2, &s3, &s4}) write_vector(out, *a);
}

template <int D>
void Simulation<D>::Motion::load(std::istream& in, std::uint64_t n) {
  for (auto* a : {&x, &v, &acc, &d1, &d2, &d3, &d4}) read_per_particle(in, *a, n, "a position or its derivatives");
  for (auto* a : {&w, &wacc, &s1, &s2, &s3, &s4}) read_per_particle(in, *a, n, "a spin or its derivatives");
  f.assign(n, V::Zero());
  torque.assign(n, S::Zero());
}

template <int D>
void Simulation<D>::NeighbourList::save(std::ostream& out) const {
  std::vector<std::uint32_t> ti, tj;
  std::vector<V> txi;
  for (std::size_t k = 0; k < pair_i.size(); ++k)
    if (!xi[k].isZero(0.0)) {
      ti.push_back(pair_i[k]);
      tj.push_back(pair_j[k]);
      txi.push_back(xi[k]);
    }
  write_vector(out, ti);
  write_vector(out, tj);
  write_vector(out, txi);
}

template <int D>
void Simulation<D>::NeighbourList::load(std::istream& in, std::uint64_t n) {
  // n is the simulation's own count (checked by the caller), so this cannot overflow.
  const std::uint64_t max_pairs = n * (n - 1) / 2;
  read_vector(in, pair_i, max_pairs);
  read_vector(in, pair_j, max_pairs);
  read_vector(in, xi, max_pairs);
  if (pair_i.size() != pair_j.size() || pair_i.size() != xi.size())
    throw InputError("checkpoint is corrupt (spring arrays)");
  for (std::size_t k = 0; k < pair_i.size(); ++k) {
    if (!(pair_i[k] < pair_j[k] && pair_j[k] < n)) throw InputError("checkpoint is corrupt (spring particle index)");
    // save() writes the springs of the sorted pair list; the list merge in
    // build_neighbours relies on that order.
    if (k > 0 && !(pair_i[k - 1] < pair_i[k] || (pair_i[k - 1] == pair_i[k] && pair_j[k - 1] < pair_j[k])))
      throw InputError("checkpoint is corrupt (springs out of order)");
    if (!xi[k].allFinite()) throw InputError("checkpoint is corrupt (a spring is not finite)");
  }
}

template <int D>
void Simulation<D>::NearWallList::save(std::ostream& out) const {
  write_vector(out, xi);
}

template <int D>
void Simulation<D>::NearWallList::load(std::istream& in, std::uint64_t n) {
  read_vector(in, xi, n * 2 * D);
  if (!xi.empty() && xi.size() != n * 2 * D) throw InputError("checkpoint is corrupt (wall springs)");
  for (const auto& s : xi)
    if (!s.allFinite()) throw InputError("checkpoint is corrupt (a wall spring is not finite)");
}

namespace {
// The header's integrator word: the integrator in the low byte, the readings
// of the contact law above it (bits 8-9 the spring-at-cap rule, bit 10 the
// translational slip velocity, bit 11 a wall law of its own). The defaults
// are all 0, so a default run's checkpoint is the bytes it always was, and a
// checkpoint of another reading is refused by a simulation of the default
// (and by binaries that predate the readings) as "different parameters".
std::int32_t integrator_word(const SimulationOptions& o) {
  return static_cast<std::int32_t>(o.integrator) | static_cast<std::int32_t>(o.model.spring_at_cap) << 8 |
         (o.model.slip == SlipVelocity::Translational ? 1 : 0) << 10 | (o.wall_model ? 1 : 0) << 11;
}
}  // namespace

template <int D>
void Simulation<D>::save_state(std::ostream& out) const {
  out.write(kMagic, sizeof kMagic);
  write_pod(out, static_cast<std::int32_t>(D));
  write_pod(out, static_cast<std::uint64_t>(bodies_.size()));
  write_pod(out, integrator_word(options_));
  write_pod(out, options_.dt);
  write_pod(out, options_.model.k_n);
  write_pod(out, options_.model.gamma_n);
  write_pod(out, options_.model.mu);
  write_pod(out, step_);
  write_pod(out, static_cast<std::uint8_t>(prepared_));
  walls_.save(out);
  bodies_.save(out);
  motion_.save(out);
  list_.save(out);
  near_.save(out);
  if (!out) throw Error("could not write the simulation state");
}

// Everything is read and checked into fresh structs first: a refused
// checkpoint leaves the simulation as it was, and an accepted one is a state
// the stepping loops can run on (every array the right length, every number
// finite, masses and radii positive, springs on distinct pairs in order).
template <int D>
void Simulation<D>::load_state(std::istream& in) {
  char magic[sizeof kMagic];
  in.read(magic, sizeof magic);
  if (!in || std::memcmp(magic, kMagic, sizeof magic) != 0) throw InputError("not a forcenet DEM checkpoint");
  std::int32_t dim = 0, integrator = 0;
  std::uint64_t count = 0;
  read_pod(in, dim);
  read_pod(in, count);
  read_pod(in, integrator);
  Real dt = 0, k_n = 0, gamma_n = 0, mu = 0;
  read_pod(in, dt);
  read_pod(in, k_n);
  read_pod(in, gamma_n);
  read_pod(in, mu);
  if (dim != D || count != bodies_.size() || integrator != integrator_word(options_) ||
      dt != options_.dt || k_n != options_.model.k_n || gamma_n != options_.model.gamma_n || mu != options_.model.mu)
    throw InputError("checkpoint was written by a simulation with different parameters");
  if (count == 0) throw InputError("checkpoint is corrupt (no particles)");
  std::uint64_t step = 0;
  std::uint8_t prepared = 0;
  read_pod(in, step);
  read_pod(in, prepared);
  if (prepared > 1) throw InputError("checkpoint is corrupt (the started flag)");
  Walls walls = walls_;
  walls.load(in);
  Bodies bodies;
  bodies.load(in, count);
  Motion motion;
  motion.load(in, count);
  NeighbourList list;
  list.load(in, count);
  NearWallList near;
  near.load(in, count);

  // Accepted: nothing below throws except an allocation failure.
  step_ = step;
  walls_ = std::move(walls);
  bodies_ = std::move(bodies);
  motion_ = std::move(motion);
  list_ = std::move(list);
  near_ = std::move(near);
  prepared_ = prepared != 0;
  // The list is rebuilt from the restored positions; springs carry over.
  // Results do not depend on when the list was built: non-touching pairs
  // add nothing and touching ones are summed in (i, j) order either way.
  build_neighbours();
  worst_overlap_ = 0;
}

// The parts (simulation.hpp declares the classes extern, so their members
// defined here are instantiated here).
template struct Simulation<2>::Walls;
template struct Simulation<3>::Walls;
template struct Simulation<2>::Bodies;
template struct Simulation<3>::Bodies;
template struct Simulation<2>::Motion;
template struct Simulation<3>::Motion;
template struct Simulation<2>::NeighbourList;
template struct Simulation<3>::NeighbourList;
template struct Simulation<2>::NearWallList;
template struct Simulation<3>::NearWallList;
template void Simulation<2>::save_state(std::ostream&) const;
template void Simulation<3>::save_state(std::ostream&) const;
template void Simulation<2>::load_state(std::istream&);
template void Simulation<3>::load_state(std::istream&);

}  // namespace forcenet::dem
