// forcenet.ContactNetwork: built from NumPy columns of any integer or float
// dtype and any stride, read in place (a copy is made only for a byte order
// that is not the machine's), and checked as the contact-file reader checks a
// file: the message names the row ("contact 7: ...") where the reader names
// the line.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "bindings.hpp"
#include "forcenet/error.hpp"

namespace forcenet::python {

namespace {

// One input column: its name for messages, and the array as given.
struct Column {
  std::string name;
  py::array array;
  py::ssize_t size() const { return array.shape(0); }
};

Column column(py::handle object, const std::string& name) {
  py::array a = py::array::ensure(object);
  if (!a) throw InputError(name + ": expected an array of numbers");
  if (a.ndim() != 1)
    throw InputError(name + ": expected a 1-D array, got " + std::to_string(a.ndim()) + " dimensions");
  const char kind = a.dtype().kind();
  if (kind != 'i' && kind != 'u' && kind != 'f')
    throw InputError(name + ": expected integers or floats, got dtype " + py::str(a.dtype()).cast<std::string>());
  // Byte-swapped data is the one case that needs a copy before it can be read.
  if (!a.dtype().attr("isnative").cast<bool>())
    a = a.attr("astype")(a.dtype().attr("newbyteorder")("=")).cast<py::array>();
  return {name, std::move(a)};
}

// Calls f(k, value) for every element, as the element's own type; memcpy
// because a view may be unaligned.
template <class T, class F>
void each_as(const py::array& a, F&& f) {
  const auto n = a.shape(0);
  const auto stride = a.strides(0);
  const char* p = static_cast<const char*>(a.data());
  for (py::ssize_t k = 0; k < n; ++k) {
    T v;
    std::memcpy(&v, p + k * stride, sizeof v);
    f(static_cast<std::size_t>(k), v);
  }
}

template <class F>
void each(const Column& c, F&& f) {
  const auto& a = c.array;
  const char kind = a.dtype().kind();
  const auto size = a.itemsize();
  if (kind == 'i') {
    if (size == 1) return each_as<std::int8_t>(a, f);
    if (size == 2) return each_as<std::int16_t>(a, f);
    if (size == 4) return each_as<std::int32_t>(a, f);
    if (size == 8) return each_as<std::int64_t>(a, f);
  } else if (kind == 'u') {
    if (size == 1) return each_as<std::uint8_t>(a, f);
    if (size == 2) return each_as<std::uint16_t>(a, f);
    if (size == 4) return each_as<std::uint32_t>(a, f);
    if (size == 8) return each_as<std::uint64_t>(a, f);
  } else if (kind == 'f') {
    if (size == 4) return each_as<float>(a, f);
    if (size == 8) return each_as<double>(a, f);
  }
  throw InputError(c.name + ": unsupported dtype " + py::str(a.dtype()).cast<std::string>());
}

// An id: a whole number from 0 to 2^63 - 1, whatever the dtype.
template <class T>
ParticleId as_id(T v, const Column& c, std::size_t k) {
  auto fail = [&](const std::string& problem) -> ParticleId {
    throw InputError(c.name + "[" + std::to_string(k) + "]: " + problem);
  };
  if constexpr (std::is_floating_point_v<T>) {
    if (!std::isfinite(v) || v != std::floor(v)) return fail("particle id " + std::to_string(v) + " is not a whole number");
    if (v < 0) return fail("particle id " + std::to_string(static_cast<long long>(v)) + " is negative");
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

std::vector<ParticleId> ids_of(const Column& c) {
  std::vector<ParticleId> out(static_cast<std::size_t>(c.size()));
  each(c, [&](std::size_t k, auto v) { out[k] = as_id(v, c, k); });
  return out;
}

std::vector<double> values_of(const Column& c) {
  std::vector<double> out(static_cast<std::size_t>(c.size()));
  each(c, [&](std::size_t k, auto v) { out[k] = static_cast<double>(v); });
  return out;
}

void same_length(const Column& a, const Column& b) {
  if (a.size() != b.size())
    throw InputError("arrays of different lengths: " + a.name + " has " + std::to_string(a.size()) + ", " + b.name +
                     " has " + std::to_string(b.size()));
}

std::optional<Column> optional_column(const py::object& object, const std::string& name) {
  if (object.is_none()) return std::nullopt;
  return column(object, name);
}

ft::Wall wall_of(py::handle item, std::size_t k) {
  const std::string where = "wall[" + std::to_string(k) + "]: ";
  if (py::isinstance<py::str>(item)) {
    const auto name = item.cast<std::string>();
    if (auto w = ft::parse_wall(name)) return *w;
    throw InputError(where + "unknown wall name '" + name + "' (walls are x- x+ y- y+ z- z+)");
  }
  long long v = -1;
  try {
    v = py::int_(py::reinterpret_borrow<py::object>(item)).cast<long long>();
  } catch (const py::error_already_set&) {
    throw InputError(where + "expected a wall name (x- x+ y- y+ z- z+) or its number 0..5");
  }
  if (v < 0 || v > 5) throw InputError(where + "wall number " + std::to_string(v) + " is not in 0..5");
  return static_cast<ft::Wall>(v);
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

ft::ContactNetwork make_network(const py::object& i_obj, const py::object& j_obj, const py::object& force_obj, int dim,
                                const py::object& ids_obj, const py::object& normal_obj,
                                const py::object& tangential_obj, const py::object& positions_obj,
                                const py::object& radii_obj, const py::object& wall_particle_obj,
                                const py::object& wall_obj, const py::object& wall_force_obj) {
  if (dim != 2 && dim != 3) throw InputError("dim must be 2 or 3, got " + std::to_string(dim));
  const Column ci = column(i_obj, "i"), cj = column(j_obj, "j"), cf = column(force_obj, "force");
  same_length(ci, cj);
  same_length(ci, cf);
  const auto normal = optional_column(normal_obj, "normal");
  const auto tangential = optional_column(tangential_obj, "tangential");
  if (normal) same_length(ci, *normal);
  if (tangential) same_length(ci, *tangential);

  ft::ContactNetwork net(dim);
  // Particles: the ids given (positions and radii in the same order), or
  // 0..n-1 when only positions are given, or those the contacts name in
  // order of first appearance.
  std::optional<py::array_t<double, py::array::forcecast>> positions;
  std::optional<Column> radii;
  if (!positions_obj.is_none() || !radii_obj.is_none()) {
    if (positions_obj.is_none() || radii_obj.is_none())
      throw InputError("positions and radii go together: give both or neither");
    positions = py::array_t<double, py::array::forcecast>::ensure(positions_obj);
    if (!*positions || positions->ndim() != 2 || (positions->shape(1) != dim && positions->shape(1) != 3))
      throw InputError("positions: expected an (n, " + std::to_string(dim) + ") array of numbers");
    radii = column(radii_obj, "radii");
    if (radii->size() != positions->shape(0))
      throw InputError("arrays of different lengths: positions has " + std::to_string(positions->shape(0)) +
                       " rows, radii has " + std::to_string(radii->size()));
  }
  if (!ids_obj.is_none()) {
    const Column cid = column(ids_obj, "ids");
    if (radii) same_length(cid, *radii);
    const auto ids = ids_of(cid);
    for (std::size_t k = 0; k < ids.size(); ++k)
      at([&] { return "ids[" + std::to_string(k) + "]"; }, [&] { net.add_particle(ids[k]); });
  } else if (radii) {
    for (py::ssize_t k = 0; k < radii->size(); ++k) net.add_particle(k);
  }
  const bool fixed = net.particle_count() > 0 || !ids_obj.is_none();
  if (positions) {
    const auto r = values_of(*radii);
    const auto p = positions->unchecked<2>();
    const auto cols = p.shape(1);
    for (std::size_t k = 0; k < r.size(); ++k) {
      std::array<Coord, 3> x{0, 0, 0};
      for (py::ssize_t a = 0; a < cols; ++a) x[static_cast<std::size_t>(a)] = p(static_cast<py::ssize_t>(k), a);
      at([&] { return "particle " + std::to_string(net.id(static_cast<ParticleIndex>(k))); },
         [&] { net.set_geometry(static_cast<ParticleIndex>(k), x, r[k]); });
    }
  }

  const auto i = ids_of(ci), j = ids_of(cj);
  const auto f = values_of(cf);
  const auto fn = normal ? values_of(*normal) : std::vector<double>();
  const auto ft_ = tangential ? values_of(*tangential) : std::vector<double>();
  auto index = [&](ParticleId id, const char* what, std::size_t k) -> ParticleIndex {
    if (!fixed) return net.particle(id);
    if (auto p = net.find(id)) return *p;
    throw InputError(place(what, k) + ": particle " + std::to_string(id) + " is not among the particles (ids)");
  };
  std::vector<std::uint64_t> keys;
  keys.reserve(i.size());
  for (std::size_t k = 0; k < i.size(); ++k) {
    const auto a = index(i[k], "contact", k), b = index(j[k], "contact", k);
    at([&] { return place("contact", k); }, [&] {
      net.add_contact(a, b, f[k], normal ? fn[k] : ft::ContactNetwork::kUnknown,
                      tangential ? ft_[k] : ft::ContactNetwork::kUnknown);
    });
    keys.push_back((std::uint64_t{std::min(a, b)} << 32) | std::max(a, b));
  }
  // Duplicates, reported as the reader reports them: the later row of the
  // earliest repeated pair. Sorting the bare keys finds out whether there is
  // one; only then are the rows looked up.
  std::vector<std::uint64_t> sorted = keys;
  std::sort(sorted.begin(), sorted.end());
  std::size_t worst = keys.size(), first = 0;
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) {
    std::vector<std::uint32_t> order(keys.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = static_cast<std::uint32_t>(k);
    std::sort(order.begin(), order.end(),
              [&](auto x, auto y) { return keys[x] != keys[y] ? keys[x] < keys[y] : x < y; });
    for (std::size_t k = 1; k < order.size(); ++k)
      if (keys[order[k]] == keys[order[k - 1]] && order[k] < worst) {
        worst = order[k];
        std::size_t s = k - 1;
        while (s > 0 && keys[order[s - 1]] == keys[order[k]]) --s;
        first = order[s];
      }
  }
  if (worst < keys.size())
    throw InputError("contact " + std::to_string(worst) + ": the contact of particles " + std::to_string(i[worst]) +
                     " and " + std::to_string(j[worst]) + " appears twice (first as contact " + std::to_string(first) + ")");

  if (!wall_particle_obj.is_none() || !wall_obj.is_none() || !wall_force_obj.is_none()) {
    if (wall_particle_obj.is_none() || wall_obj.is_none() || wall_force_obj.is_none())
      throw InputError("wall_particle, wall and wall_force go together: give all three or none");
    const Column cwp = column(wall_particle_obj, "wall_particle"), cwf = column(wall_force_obj, "wall_force");
    same_length(cwp, cwf);
    const auto wp = ids_of(cwp);
    const auto wf = values_of(cwf);
    std::vector<ft::Wall> walls;
    for (auto item : py::iter(wall_obj)) walls.push_back(wall_of(item, walls.size()));
    if (walls.size() != wp.size())
      throw InputError("arrays of different lengths: wall_particle has " + std::to_string(wp.size()) + ", wall has " +
                       std::to_string(walls.size()));
    for (std::size_t k = 0; k < wp.size(); ++k) {
      const auto p = index(wp[k], "wall contact", k);
      at([&] { return place("wall contact", k); }, [&] { net.add_wall_contact(p, walls[k], wf[k]); });
    }
  }
  return net;
}

template <class Get>
py::array_t<double> per_contact(const ft::ContactNetwork& n, std::size_t count, Get get) {
  py::array_t<double> a(static_cast<py::ssize_t>(count));
  auto* out = a.mutable_data();
  for (std::size_t c = 0; c < count; ++c) out[c] = get(n, c);
  return a;
}

py::array_t<ParticleId> contact_ids(const ft::ContactNetwork& n, std::span<const ParticleIndex> ends) {
  py::array_t<ParticleId> a(static_cast<py::ssize_t>(ends.size()));
  auto* out = a.mutable_data();
  for (std::size_t c = 0; c < ends.size(); ++c) out[c] = n.id(ends[c]);
  return a;
}

}  // namespace

std::vector<ParticleId> original_ids(const ft::ContactNetwork& network, std::span<const ParticleIndex> members) {
  std::vector<ParticleId> ids;
  ids.reserve(members.size());
  for (auto p : members) ids.push_back(network.id(p));
  return ids;
}

void bind_network(py::module_& m) {
  py::class_<ft::ContactNetwork, std::shared_ptr<ft::ContactNetwork>> cls(m, "ContactNetwork", py::dynamic_attr(),
                                                                          R"(A granular force network (docs/python.md).

ContactNetwork(i, j, force, dim=2, *, ids=None, normal=None, tangential=None,
               positions=None, radii=None, wall_particle=None, wall=None, wall_force=None)

i, j: original particle ids (non-negative whole numbers) of the two ends of each
contact; force: its magnitude. Any integer or float dtype, any stride.
ids: the particles, in order (positions and radii follow it); default: 0..n-1
when positions are given, else every id the contacts name.
wall: names 'x-', 'x+', 'y-', 'y+', 'z-', 'z+' (or 0..5), one per wall contact.)");
  cls.def(py::init([](const py::object& i, const py::object& j, const py::object& force, int dim, const py::object& ids,
                      const py::object& normal, const py::object& tangential, const py::object& positions,
                      const py::object& radii, const py::object& wall_particle, const py::object& wall,
                      const py::object& wall_force) {
            return std::make_shared<ft::ContactNetwork>(make_network(i, j, force, dim, ids, normal, tangential,
                                                                     positions, radii, wall_particle, wall, wall_force));
          }),
          py::arg("i"), py::arg("j"), py::arg("force"), py::arg("dim") = 2, py::kw_only(), py::arg("ids") = py::none(),
          py::arg("normal") = py::none(), py::arg("tangential") = py::none(), py::arg("positions") = py::none(),
          py::arg("radii") = py::none(), py::arg("wall_particle") = py::none(), py::arg("wall") = py::none(),
          py::arg("wall_force") = py::none());
  cls.attr("meta") = py::none();
  cls.def_property_readonly("dim", &ft::ContactNetwork::dim)
      .def_property_readonly("n_particles", &ft::ContactNetwork::particle_count)
      .def_property_readonly("n_contacts", &ft::ContactNetwork::contact_count)
      .def_property_readonly("n_wall_contacts", &ft::ContactNetwork::wall_contact_count)
      .def_property_readonly("ids", [](const ft::ContactNetwork& n) { return to_numpy(n.ids()); })
      .def_property_readonly("i", [](const ft::ContactNetwork& n) { return contact_ids(n, n.contact_i()); })
      .def_property_readonly("j", [](const ft::ContactNetwork& n) { return contact_ids(n, n.contact_j()); })
      .def_property_readonly("force", [](const ft::ContactNetwork& n) { return to_numpy(n.forces()); })
      .def_property_readonly("normal",
                             [](const ft::ContactNetwork& n) {
                               return per_contact(n, n.contact_count(), [](auto& x, auto c) { return x.normal_force(c); });
                             })
      .def_property_readonly("tangential",
                             [](const ft::ContactNetwork& n) {
                               return per_contact(n, n.contact_count(),
                                                  [](auto& x, auto c) { return x.tangential_force(c); });
                             })
      .def_property_readonly("has_geometry", &ft::ContactNetwork::has_geometry)
      .def_property_readonly("positions",
                             [](const ft::ContactNetwork& n) -> py::object {
                               if (!n.has_geometry()) return py::none();
                               const auto cols = static_cast<py::ssize_t>(n.dim() == 3 ? 3 : 2);
                               py::array_t<double> a({static_cast<py::ssize_t>(n.particle_count()), cols});
                               auto out = a.mutable_unchecked<2>();
                               for (std::size_t p = 0; p < n.particle_count(); ++p)
                                 for (py::ssize_t c = 0; c < cols; ++c)
                                   out(static_cast<py::ssize_t>(p), c) =
                                       n.position(static_cast<ParticleIndex>(p))[static_cast<std::size_t>(c)];
                               return a;
                             })
      .def_property_readonly("radii",
                             [](const ft::ContactNetwork& n) -> py::object {
                               if (!n.has_geometry()) return py::none();
                               return per_contact(n, n.particle_count(),
                                                  [](auto& x, auto p) { return x.radius(static_cast<ParticleIndex>(p)); });
                             })
      .def_property_readonly("wall_particle",
                             [](const ft::ContactNetwork& n) {
                               py::array_t<ParticleId> a(static_cast<py::ssize_t>(n.wall_contact_count()));
                               for (std::size_t c = 0; c < n.wall_contact_count(); ++c)
                                 a.mutable_data()[c] = n.id(n.wall_contact_particle(c));
                               return a;
                             })
      .def_property_readonly("wall",
                             [](const ft::ContactNetwork& n) {
                               py::list names;
                               for (std::size_t c = 0; c < n.wall_contact_count(); ++c)
                                 names.append(std::string(ft::wall_name(n.wall_contact_wall(c))));
                               return names;
                             })
      .def_property_readonly("wall_force",
                             [](const ft::ContactNetwork& n) {
                               return per_contact(n, n.wall_contact_count(),
                                                  [](auto& x, auto c) { return x.wall_contact_force(c); });
                             })
      .def("__repr__", [](const ft::ContactNetwork& n) {
        return "<forcenet.ContactNetwork " + std::to_string(n.dim()) + "D: " + std::to_string(n.particle_count()) +
               " particles, " + std::to_string(n.contact_count()) + " contacts, " +
               std::to_string(n.wall_contact_count()) + " wall contacts>";
      });
}

}  // namespace forcenet::python
