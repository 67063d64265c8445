// Columns in place -> ContactNetwork, checked as the contact-file reader
// checks a file: the message names the row ("contact 7: ...") where the
// reader names the line (network_input.hpp).
#include "network_input.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>

#include "forcenet/error.hpp"

namespace forcenet::python {

namespace ft = forcenet::topology;

namespace {

// Calls f(k, value) for every element, as the element's own type; memcpy
// because a view may be unaligned.
template <class T, class F>
void each_as(const ColumnView& c, F&& f) {
  const char* p = static_cast<const char*>(c.data);
  for (std::size_t k = 0; k < c.size; ++k) {
    T v;
    std::memcpy(&v, p + static_cast<std::ptrdiff_t>(k) * c.stride, sizeof v);
    f(k, v);
  }
}

template <class F>
void each(const ColumnView& c, F&& f) {
  const auto size = c.itemsize;
  if (c.kind == 'i') {
    if (size == 1) return each_as<std::int8_t>(c, f);
    if (size == 2) return each_as<std::int16_t>(c, f);
    if (size == 4) return each_as<std::int32_t>(c, f);
    if (size == 8) return each_as<std::int64_t>(c, f);
  } else if (c.kind == 'u') {
    if (size == 1) return each_as<std::uint8_t>(c, f);
    if (size == 2) return each_as<std::uint16_t>(c, f);
    if (size == 4) return each_as<std::uint32_t>(c, f);
    if (size == 8) return each_as<std::uint64_t>(c, f);
  } else if (c.kind == 'f') {
    if (size == 4) return each_as<float>(c, f);
    if (size == 8) return each_as<double>(c, f);
  }
  throw InputError(c.name + ": unsupported dtype (kind '" + std::string(1, c.kind) + "', " + std::to_string(size) +
                   " bytes)");
}

// An id: a whole number from 0 to 2^63 - 1, whatever the dtype.
template <class T>
ParticleId as_id(T v, const ColumnView& c, std::size_t k) {
  auto fail = [&](const std::string& problem) -> ParticleId {
    throw InputError(c.name + "[" + std::to_string(k) + "]: " + problem);
  };
  if constexpr (std::is_floating_point_v<T>) {
    if (!std::isfinite(v) || v != std::floor(v)) return fail("particle id " + std::to_string(v) + " is not a whole number");
    // A whole number beyond the 64-bit range (-1e300) is printed as a float:
    // converting it to an integer would be undefined (a fuzz finding).
    if (v < 0) {
      char text[32];
      if (v > -9.2e18) std::snprintf(text, sizeof text, "%lld", static_cast<long long>(v));
      else std::snprintf(text, sizeof text, "%.17g", static_cast<double>(v));
      return fail(std::string("particle id ") + text + " is negative");
    }
    if (v >= 9.2e18) return fail("particle id is too large");
    return static_cast<ParticleId>(v);
  } else if constexpr (std::is_signed_v<T>) {
    if (v < 0) return fail("particle id " + std::to_string(v) + " is negative");
    return static_cast<ParticleId>(v);
  } else {
    if (v > static_cast<std::uint64_t>(std::numeric_limits<ParticleId>::max()))
      return fail("particle id " + std::to_string(v) + " is too large");
    return static_cast<ParticleId>(v);
  }
}

std::vector<ParticleId> ids_of(const ColumnView& c) {
  std::vector<ParticleId> out(c.size);
  each(c, [&](std::size_t k, auto v) { out[k] = as_id(v, c, k); });
  return out;
}

std::vector<double> values_of(const ColumnView& c) {
  std::vector<double> out(c.size);
  each(c, [&](std::size_t k, auto v) { out[k] = static_cast<double>(v); });
  return out;
}

void same_length(const ColumnView& a, const ColumnView& b) {
  if (a.size != b.size)
    throw InputError("arrays of different lengths: " + a.name + " has " + std::to_string(a.size) + ", " + b.name +
                     " has " + std::to_string(b.size));
}

// Runs a check that throws InputError and prefixes its message with where it
// happened; the place is only spelled out when there is an error to report.
template <class Where, class F>
void at(Where&& where, F&& f) {
  try {
    f();
  } catch (const ParseError&) {
    throw;
  } catch (const InputError& e) {
    throw InputError(where() + ": " + e.what());
  }
}
std::string place(const char* what, std::size_t k) { return std::string(what) + " " + std::to_string(k); }

// Elements start..start+count of a column as the element's own type, through
// f(T* typed) where typed points at a buffer of the values; the dtype is
// dispatched once a chunk, not once an element.
template <class F>
void visit(const ColumnView& c, F&& f) {
  const auto size = c.itemsize;
  if (c.kind == 'i') {
    if (size == 1) return f(std::int8_t{});
    if (size == 2) return f(std::int16_t{});
    if (size == 4) return f(std::int32_t{});
    if (size == 8) return f(std::int64_t{});
  } else if (c.kind == 'u') {
    if (size == 1) return f(std::uint8_t{});
    if (size == 2) return f(std::uint16_t{});
    if (size == 4) return f(std::uint32_t{});
    if (size == 8) return f(std::uint64_t{});
  } else if (c.kind == 'f') {
    if (size == 4) return f(float{});
    if (size == 8) return f(double{});
  }
  throw InputError(c.name + ": unsupported dtype (kind '" + std::string(1, c.kind) + "', " + std::to_string(size) +
                   " bytes)");
}

// Rows start .. start + count of a column into out, each element converted
// by convert(value, row) from the column's own type.
template <class Out, class Convert>
void chunk_of(const ColumnView& c, std::size_t start, std::size_t count, Out* out, Convert convert) {
  visit(c, [&](auto tag) {
    using T = decltype(tag);
    const char* p = static_cast<const char*>(c.data) + static_cast<std::ptrdiff_t>(start) * c.stride;
    for (std::size_t k = 0; k < count; ++k, p += c.stride) {
      T v;
      std::memcpy(&v, p, sizeof v);
      out[k] = convert(v, start + k);
    }
  });
}

void ids_chunk(const ColumnView& c, std::size_t start, std::size_t count, ParticleId* out) {
  chunk_of(c, start, count, out, [&](auto v, std::size_t row) { return as_id(v, c, row); });
}

void values_chunk(const ColumnView& c, std::size_t start, std::size_t count, double* out) {
  chunk_of(c, start, count, out, [](auto v, std::size_t) { return static_cast<double>(v); });
}

// A normal or tangential part: NaN (not known) or a finite number >= 0, as the
// contact format stores it; anything else would be written to a file the
// reader then refuses (a fuzz finding). True when it is fine.
bool part_ok(double v) { return std::isnan(v) || (v >= 0 && v <= std::numeric_limits<double>::max()); }
void check_part(double v, const char* what) {
  if (part_ok(v)) return;
  throw InputError(std::string(what) + (std::isinf(v) ? " is infinite" : " is negative"));
}

// The checks of the columns' lengths and the particles, their ids and
// geometry, as both builders do them; true when the particles are fixed (ids
// or positions given), so that a contact may only name one of them.
bool add_particles(const NetworkInput& in, ft::ContactNetwork& net) {
  if (in.dim != 2 && in.dim != 3) throw InputError("dim must be 2 or 3, got " + std::to_string(in.dim));
  same_length(in.i, in.j);
  same_length(in.i, in.force);
  if (in.normal) same_length(in.i, *in.normal);
  if (in.tangential) same_length(in.i, *in.tangential);

  // Particles: the ids given (positions and radii in the same order), or
  // 0..n-1 when only positions are given, or those the contacts name in
  // order of first appearance.
  if (in.positions.has_value() != in.radii.has_value())
    throw InputError("positions and radii go together: give both or neither");
  if (in.positions) {
    const auto cols = in.positions->cols;
    if (cols != static_cast<std::size_t>(in.dim) && cols != 3)
      throw InputError("positions: expected an (n, " + std::to_string(in.dim) + ") array of numbers");
    if (in.radii->size != in.positions->rows)
      throw InputError("arrays of different lengths: positions has " + std::to_string(in.positions->rows) +
                       " rows, radii has " + std::to_string(in.radii->size));
  }
  if (in.ids) {
    if (in.radii) same_length(*in.ids, *in.radii);
    const auto ids = ids_of(*in.ids);
    for (std::size_t k = 0; k < ids.size(); ++k)
      at([&] { return "ids[" + std::to_string(k) + "]"; }, [&] { net.add_particle(ids[k]); });
  } else if (in.radii) {
    for (std::size_t k = 0; k < in.radii->size; ++k) net.add_particle(static_cast<ParticleId>(k));
  }
  // Positions fix the particles even when there are none: empty positions
  // with contacts used to be ignored silently (a fuzz finding).
  const bool fixed = net.particle_count() > 0 || in.ids.has_value() || in.positions.has_value();
  if (in.positions) {
    const auto r = values_of(*in.radii);
    const auto& m = *in.positions;
    const char* base = static_cast<const char*>(m.data);
    for (std::size_t k = 0; k < r.size(); ++k) {
      std::array<Coord, 3> x{0, 0, 0};
      for (std::size_t a = 0; a < m.cols; ++a)
        std::memcpy(&x[a], base + static_cast<std::ptrdiff_t>(k) * m.row_stride + static_cast<std::ptrdiff_t>(a) * m.col_stride,
                    sizeof(double));
      at([&] { return "particle " + std::to_string(net.id(static_cast<ParticleIndex>(k))); },
         [&] { net.set_geometry(static_cast<ParticleIndex>(k), x, r[k]); });
    }
  }
  return fixed;
}

// The wall contacts, after the contacts, as both builders add them.
template <class Index>
void add_walls(const NetworkInput& in, ft::ContactNetwork& net, Index&& index) {
  if (in.wall_particle || in.wall_force || in.walls) {
    if (!in.wall_particle || !in.wall_force || !in.walls)
      throw InputError("wall_particle, wall and wall_force go together: give all three or none");
    same_length(*in.wall_particle, *in.wall_force);
    const auto wp = ids_of(*in.wall_particle);
    const auto wf = values_of(*in.wall_force);
    const std::vector<ft::Wall> walls = in.walls();
    if (walls.size() != wp.size())
      throw InputError("arrays of different lengths: wall_particle has " + std::to_string(wp.size()) + ", wall has " +
                       std::to_string(walls.size()));
    for (std::size_t k = 0; k < wp.size(); ++k) {
      const auto p = index(wp[k], "wall contact", k);
      at([&] { return place("wall contact", k); }, [&] { net.add_wall_contact(p, walls[k], wf[k]); });
    }
    // A particle touches a wall once, as in the contact format, whose reader
    // refuses a repeated wall contact: the earliest repeat is named (the
    // network's rule; wall contact k is row k).
    if (const auto repeat = net.first_repeated_wall_contact()) {
      const auto [worst, first] = *repeat;
      throw InputError("wall contact " + std::to_string(worst) + ": the contact of particle " +
                       std::to_string(wp[worst]) + " with wall " + std::string(ft::wall_name(walls[worst])) +
                       " appears twice (first as wall contact " + std::to_string(first) + ")");
    }
  }
}

}  // namespace

ft::ContactNetwork build_network_reference(const NetworkInput& in) {
  ft::ContactNetwork net(in.dim);
  const bool fixed = add_particles(in, net);

  const auto i = ids_of(in.i), j = ids_of(in.j);
  const auto f = values_of(in.force);
  const auto fn = in.normal ? values_of(*in.normal) : std::vector<double>();
  const auto ft_ = in.tangential ? values_of(*in.tangential) : std::vector<double>();
  auto index = [&](ParticleId id, const char* what, std::size_t k) -> ParticleIndex {
    if (!fixed) return net.particle(id);
    if (auto p = net.find(id)) return *p;
    throw InputError(place(what, k) + ": particle " + std::to_string(id) + " is not among the particles (ids)");
  };
  for (std::size_t k = 0; k < i.size(); ++k) {
    const auto a = index(i[k], "contact", k), b = index(j[k], "contact", k);
    at([&] { return place("contact", k); }, [&] {
      net.add_contact(a, b, f[k], in.normal ? fn[k] : ft::ContactNetwork::kUnknown,
                      in.tangential ? ft_[k] : ft::ContactNetwork::kUnknown);
      if (in.normal) check_part(fn[k], "normal force");
      if (in.tangential) check_part(ft_[k], "tangential force");
    });
  }
  // Duplicates, reported as the reader reports them: the later row of the
  // earliest repeated pair (the network's rule; row k is contact k).
  if (const auto repeat = net.first_repeated_contact()) {
    const auto [worst, first] = *repeat;
    throw InputError("contact " + std::to_string(worst) + ": the contact of particles " + std::to_string(i[worst]) +
                     " and " + std::to_string(j[worst]) + " appears twice (first as contact " + std::to_string(first) + ")");
  }

  add_walls(in, net, index);
  return net;
}

namespace {

// The contacts in one pass over the columns, a chunk of rows at a time
// (converted into small buffers that stay in cache), straight into the
// network's reserved arrays; the duplicate check is a linear counting sort
// (ContactNetwork::first_repeated_contact). No per-row message is spelled
// out: the first problem is an InputError without its row, and
// build_network then runs the reference builder, which names it.
ft::ContactNetwork build_fast(const NetworkInput& in) {
  ft::ContactNetwork net(in.dim);
  const bool fixed = add_particles(in, net);
  const std::size_t n = in.i.size;
  if (!fixed) {
    // The contacts name at most 2n particles, usually about n / 2 (Z near
    // 4): room for n, and ids up to 8 x 2n stay in the flat table whatever
    // their order.
    net.expect_particles(2 * n);
    net.reserve(n, n);
  } else {
    net.reserve(net.particle_count(), n);
  }
  constexpr std::size_t kChunk = 1024;
  ParticleId a[kChunk], b[kChunk];
  double f[kChunk], fn[kChunk], ft_[kChunk];
  for (std::size_t start = 0; start < n; start += kChunk) {
    const std::size_t count = std::min(kChunk, n - start);
    ids_chunk(in.i, start, count, a);
    ids_chunk(in.j, start, count, b);
    values_chunk(in.force, start, count, f);
    if (in.normal) values_chunk(*in.normal, start, count, fn);
    if (in.tangential) values_chunk(*in.tangential, start, count, ft_);
    bool parts = true;
    for (std::size_t k = 0; k < count; ++k)
      parts = parts && (!in.normal || part_ok(fn[k])) && (!in.tangential || part_ok(ft_[k]));
    if (!parts) throw InputError("a normal or tangential force is negative or infinite");
    for (std::size_t k = 0; k < count; ++k) {
      ParticleIndex pa, pb;
      if (!fixed) {
        pa = net.particle(a[k]);
        pb = net.particle(b[k]);
      } else {
        const auto qa = net.find(a[k]), qb = net.find(b[k]);
        if (!qa || !qb) throw InputError("a particle is not among the particles (ids)");
        pa = *qa;
        pb = *qb;
      }
      net.add_contact(pa, pb, f[k], in.normal ? fn[k] : ft::ContactNetwork::kUnknown,
                      in.tangential ? ft_[k] : ft::ContactNetwork::kUnknown);
    }
  }
  if (net.first_repeated_contact()) throw InputError("a contact appears twice");
  auto index = [&](ParticleId id, const char* what, std::size_t k) -> ParticleIndex {
    if (!fixed) return net.particle(id);
    if (auto p = net.find(id)) return *p;
    throw InputError(place(what, k) + ": particle " + std::to_string(id) + " is not among the particles (ids)");
  };
  add_walls(in, net, index);
  return net;
}

}  // namespace

ft::ContactNetwork build_network(const NetworkInput& in) {
  try {
    return build_fast(in);
  } catch (const InputError&) {
    // Bad input: the reference builder finds the same first problem and
    // words it with its row. It cannot succeed where the fast one failed
    // (the fuzz harness checks that they agree); if it ever did, its network
    // is the right one.
  }
  return build_network_reference(in);
}

}  // namespace forcenet::python
