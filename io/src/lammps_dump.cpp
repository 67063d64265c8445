// LammpsDumpSource: `dump local` contact blocks joined with `dump custom` atom
// blocks of the same timestep, one timestep at a time (see lammps.hpp).
#include "forcenet/io/lammps.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <limits>
#include <optional>
#include <unordered_map>

#include "dump_reader.hpp"
#include "forcenet/error.hpp"
#include "forcenet/io/input_file.hpp"
#include "text_fields.hpp"

namespace forcenet::io {

using topology::ContactNetwork;
using topology::Snapshot;

namespace {

using detail::DumpBlockHeader;
using detail::DumpReader;

std::string column_list(const DumpBlockHeader& h) {
  std::string s;
  for (const auto& c : h.columns) s += (s.empty() ? "" : " ") + c;
  return s;
}

int require_column(const DumpReader& r, const DumpBlockHeader& h, const std::string& name, const char* role) {
  const int k = h.column(name);
  if (k < 0)
    r.fail(h.columns_line, std::string("no column ") + detail::quote(name) + " (" + role +
                               ") in the ITEM line (columns: " + column_list(h) + ")");
  return k;
}

// "c_ID[k]" -> (ID, k); anything else -> k = 0.
std::pair<std::string, int> compute_column(const std::string& name) {
  if (name.size() < 6 || name.compare(0, 2, "c_") != 0 || name.back() != ']') return {{}, 0};
  const auto open = name.find('[');
  if (open == std::string::npos) return {{}, 0};
  std::int64_t k = 0;
  if (detail::parse_non_negative(std::string_view(name).substr(open + 1, name.size() - open - 2), k) !=
          detail::IntStatus::Ok || k < 1 || k > 1000)
    return {{}, 0};
  return {name.substr(2, open - 2), static_cast<int>(k)};
}

// Column indices of one dump local header, resolved against the options.
struct LocalMap {
  int id1 = -1, id2 = -1;
  int force = -1;
  int normal = -1;
  // A force or normal force given as 2-3 components (LIGGGHTS' compute
  // pair/gran/local force / force_normal): its magnitude is used.
  std::vector<int> force_vector, normal_vector;
  std::vector<int> tangential;   // 1: magnitude; 2-3: components
  std::vector<int> check_vector; // default mapping: the components its magnitude must match
};

LocalMap resolve_local(const DumpReader& r, const DumpBlockHeader& h, const LammpsLocalColumns& c) {
  LocalMap m;
  // Default mapping: group c_ID[k] columns by compute.
  std::vector<std::string> computes;
  std::unordered_map<std::string, std::unordered_map<int, int>> by_compute;
  for (std::size_t k = 0; k < h.columns.size(); ++k) {
    auto [id, index] = compute_column(h.columns[k]);
    if (index == 0) continue;
    if (!by_compute.count(id)) computes.push_back(id);
    by_compute[id][index] = static_cast<int>(k);
  }
  auto get = [&](const std::string& id, int index) {
    auto it = by_compute.find(id);
    if (it == by_compute.end()) return -1;
    auto jt = it->second.find(index);
    return jt == it->second.end() ? -1 : jt->second;
  };

  std::string id_compute;
  if (!c.id1.empty() || !c.id2.empty()) {
    if (c.id1.empty() || c.id2.empty()) r.fail(h.columns_line, "name both atom id columns (id1 and id2), or neither");
    m.id1 = require_column(r, h, c.id1, "atom id 1");
    m.id2 = require_column(r, h, c.id2, "atom id 2");
  } else if (h.column("patom1") >= 0 && h.column("patom2") >= 0) {
    m.id1 = h.column("patom1");
    m.id2 = h.column("patom2");
  } else if (h.column("id1") >= 0 && h.column("id2") >= 0) {
    m.id1 = h.column("id1");
    m.id2 = h.column("id2");
  } else {
    for (const auto& id : computes)
      if (get(id, 1) >= 0 && get(id, 2) >= 0) {
        id_compute = id;
        m.id1 = get(id, 1);
        m.id2 = get(id, 2);
        break;
      }
    if (m.id1 < 0)
      r.fail(h.columns_line, "cannot find the atom id columns (no c_ID[1] c_ID[2] of a compute property/local "
                             "patom1 patom2, no patom1/patom2 columns); name them (columns: " + column_list(h) + ")");
  }

  // One name, or 2-3 comma-separated names of components.
  const auto one_or_components = [&](const std::string& names, const char* role, int& one, std::vector<int>& parts) {
    if (names.empty()) return;
    std::vector<std::string> list;
    std::size_t start = 0;
    for (;;) {
      const auto comma = names.find(',', start);
      list.push_back(names.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    if (list.size() > 3) r.fail(h.columns_line, std::string("name 1 ") + role + " column or 2-3 components");
    if (list.size() == 1) {
      one = require_column(r, h, list[0], role);
      return;
    }
    for (const auto& n : list) parts.push_back(require_column(r, h, n, role));
  };
  one_or_components(c.force, "force magnitude", m.force, m.force_vector);
  one_or_components(c.normal, "normal force", m.normal, m.normal_vector);
  if (!c.tangential.empty()) {
    if (c.tangential.size() > 3) r.fail(h.columns_line, "name 1 tangential magnitude column or 2-3 components");
    for (const auto& t : c.tangential) m.tangential.push_back(require_column(r, h, t, "tangential force"));
  }
  if (m.force < 0 && m.normal < 0 && m.force_vector.empty() && m.normal_vector.empty()) {
    // The pair compute: the first compute after the id compute that has [1].
    std::string pair_compute;
    for (const auto& id : computes)
      if (id != id_compute && get(id, 1) >= 0 && get(id, 1) != m.id1 && get(id, 1) != m.id2) {
        pair_compute = id;
        break;
      }
    if (pair_compute.empty())
      r.fail(h.columns_line, "cannot find the force columns (no c_ID[1] of a compute pair/local force ...); "
                             "name them (columns: " + column_list(h) + ")");
    m.normal = get(pair_compute, 1);
    if (c.tangential.empty()) {
      const int p1 = get(pair_compute, 2), p2 = get(pair_compute, 3), p3 = get(pair_compute, 4),
                p4 = get(pair_compute, 5);
      if (p4 >= 0 && p1 >= 0 && p2 >= 0 && p3 >= 0) {
        m.tangential = {p4};
        m.check_vector = {p1, p2, p3};
      } else if (p1 >= 0 && p2 >= 0 && p3 >= 0) {
        m.tangential = {p1, p2, p3};
      }
    }
  }
  return m;
}

struct AtomMap {
  int id = -1;
  int x[3] = {-1, -1, -1};
  bool scaled = false;
  int radius = -1;
  bool diameter = false;
  struct WallCols {
    topology::Wall wall;
    int flag;
    int f[3];
  };
  std::vector<WallCols> walls;
};

AtomMap resolve_atoms(const DumpReader& r, const DumpBlockHeader& h, const LammpsAtomColumns& c) {
  AtomMap m;
  m.id = require_column(r, h, c.id, "atom id");
  const std::string* names[3] = {&c.x, &c.y, &c.z};
  const bool defaults = c.x == "x" && c.y == "y" && c.z == "z";
  for (int a = 0; a < 3; ++a) {
    m.x[a] = h.column(*names[a]);
    if (m.x[a] < 0 && defaults) {
      const std::string unwrapped = std::string(1, "xyz"[a]) + "u", scaled = std::string(1, "xyz"[a]) + "s";
      if ((m.x[a] = h.column(unwrapped)) < 0 && (m.x[a] = h.column(scaled)) >= 0) m.scaled = true;
    }
    if (m.x[a] < 0 && a < 2) require_column(r, h, *names[a], "position");
  }
  m.radius = h.column(c.radius);
  if (m.radius < 0 && c.radius == "radius" && (m.radius = h.column("diameter")) >= 0) m.diameter = true;
  if (m.radius < 0) require_column(r, h, c.radius, "radius");
  for (const auto& w : c.walls) {
    std::string base = w.fix.compare(0, 2, "f_") == 0 ? w.fix : "f_" + w.fix;
    AtomMap::WallCols cols{w.wall, require_column(r, h, base + "[1]", "wall contact flag"), {}};
    for (int k = 0; k < 3; ++k) {
      const std::string name = base + "[" + std::to_string(k + 2) + "]";
      cols.f[k] = k < 2 ? require_column(r, h, name, "wall force") : h.column(name);
    }
    m.walls.push_back(cols);
  }
  return m;
}

// The cold half of parse_id: ids printed as floats, and the error.
std::int64_t parse_float_id(const DumpReader& r, std::size_t line, std::string_view field, std::size_t column) {
  const auto d = detail::parse_double(field);
  if (d && *d >= 0 && *d < 9007199254740992.0 && std::floor(*d) == *d) return static_cast<std::int64_t>(*d);
  r.fail(line, "field " + std::to_string(column + 1) + ": atom id " + detail::quote(field) +
                   " is not a non-negative integer");
}

// A LAMMPS atom id: an integer, possibly printed as a float by dump_modify
// format. This hot half and parse_number's are small enough to be inlined
// into the row loop, which the messages, kept out of line, would prevent.
inline std::int64_t parse_id(const DumpReader& r, std::size_t line, std::string_view field, std::size_t column) {
  std::int64_t value = 0;
  if (detail::parse_non_negative(field, value) == detail::IntStatus::Ok) return value;
  return parse_float_id(r, line, field, column);
}

// Why a field is not a finite number (v is parse_double's answer).
[[noreturn]] void number_problem(const DumpReader& r, std::size_t line, std::string_view field, std::size_t column,
                                 const char* what, const std::optional<double>& v) {
  r.fail(line, "field " + std::to_string(column + 1) + ": " + what + " " + detail::quote(field) +
                   (v ? " is not finite" : " is not a number"));
}

inline double parse_number(const DumpReader& r, std::size_t line, std::string_view field, std::size_t column,
                           const char* what) {
  const auto v = detail::parse_double(field);
  if (v && std::isfinite(*v)) return *v;
  number_problem(r, line, field, column, what, v);
}

struct AtomRow {
  std::int64_t id;
  std::array<Coord, 3> x;
  Coord radius;
  std::size_t line;
};

struct WallRow {
  std::size_t atom;  // index into the atom rows
  topology::Wall wall;
  std::array<double, 3> f;
};

// rho of a dump block with atoms (docs/lammps.md, "Packing fraction"): the
// particles' area (2D) or volume (3D) over the container's. The container is
// the dump's box in each of the first `dim` axes, except that a side where
// particles touch a wall named by --lammps-wall is the wall itself, placed at
// the outermost surface of the particles touching it (their overlap with the
// wall is neglected): a fix wall/gran inside the box is found that way. None
// without a box, or when the container is empty.
std::optional<double> packing_fraction(int dim, const std::optional<topology::Box>& box,
                                       const std::vector<AtomRow>& atoms, const std::vector<WallRow>& walls) {
  if (!box || (dim != 2 && dim != 3)) return std::nullopt;
  std::array<double, 3> lo{}, hi{};
  std::array<bool, 6> touched{};
  for (const auto& w : walls) {
    const auto k = static_cast<std::size_t>(w.wall);
    const std::size_t axis = k / 2;
    if (axis >= static_cast<std::size_t>(dim)) continue;
    const auto& a = atoms[w.atom];
    const double surface = (k % 2 == 0) ? a.x[axis] - a.radius : a.x[axis] + a.radius;
    if (!touched[k]) {
      touched[k] = true;
      (k % 2 == 0 ? lo : hi)[axis] = surface;
    } else if (k % 2 == 0) {
      lo[axis] = std::min(lo[axis], surface);
    } else {
      hi[axis] = std::max(hi[axis], surface);
    }
  }
  double container = 1;
  for (std::size_t axis = 0; axis < static_cast<std::size_t>(dim); ++axis) {
    const double l = touched[2 * axis] ? lo[axis] : box->lo[axis];
    const double u = touched[2 * axis + 1] ? hi[axis] : box->hi[axis];
    container *= u - l;
  }
  if (!(container > 0) || !std::isfinite(container)) return std::nullopt;
  constexpr double pi = 3.14159265358979323846;
  double particles = 0;
  for (const auto& a : atoms)
    particles += dim == 2 ? pi * a.radius * a.radius : 4.0 / 3.0 * pi * a.radius * a.radius * a.radius;
  return particles / container;
}

// The line each atom id was first seen on, in a flat table while the ids are
// no sparser than the ContactNetwork's own table allows, else in a hash map.
class FirstLines {
public:
  explicit FirstLines(std::size_t rows) : limit_((std::size_t{1} << 16) + 8 * rows) {}
  // 0 when `id` is new (and now recorded on `line`), else its first line.
  std::size_t insert(std::int64_t id, std::size_t line) {
    const auto slot = static_cast<std::uint64_t>(id);
    if (sparse_.empty() && slot < limit_) {
      if (slot >= dense_.size()) dense_.resize(std::min<std::size_t>(limit_, std::max<std::size_t>(slot + 1, 2 * dense_.size())), 0);
      auto& first = dense_[static_cast<std::size_t>(slot)];
      if (first) return first;
      first = line;
      return 0;
    }
    if (sparse_.empty())  // move what the table holds, once
      for (std::size_t k = 0; k < dense_.size(); ++k)
        if (dense_[k]) sparse_.emplace(static_cast<std::int64_t>(k), dense_[k]);
    dense_.clear();
    limit_ = 0;
    auto [it, fresh] = sparse_.emplace(id, line);
    return fresh ? 0 : it->second;
  }

private:
  std::size_t limit_;
  std::vector<std::size_t> dense_;
  std::unordered_map<std::int64_t, std::size_t> sparse_;
};

}  // namespace

struct LammpsDumpSource::State {
  std::vector<LammpsInput> inputs;
  LammpsOptions options;
  std::size_t next_input = 0;
  std::unique_ptr<DumpReader> local, atoms;
  std::optional<DumpBlockHeader> pending_atoms;  // a header read past the wanted timestep
  std::vector<std::string> local_columns, atom_columns;
  LocalMap local_map;
  AtomMap atom_map;

  // Reads the atom block of `step` into rows; fails if the atom dump lacks it.
  void read_atoms(std::int64_t step, const DumpReader& local_reader, std::size_t local_line,
                  std::vector<AtomRow>& rows, std::vector<WallRow>& walls, bool& has_z_spread,
                  bool& has_z_column) {
    DumpBlockHeader h;
    for (;;) {
      if (pending_atoms) {
        h = *pending_atoms;
        pending_atoms.reset();
      } else if (!atoms->read_header(h)) {
        local_reader.fail(local_line, "timestep " + std::to_string(step) + " is not in the atom dump " + atoms->name());
      }
      if (h.local) atoms->fail(h.columns_line, "this is a dump local file (ITEM: ENTRIES), expected an atom dump (ITEM: ATOMS)");
      if (h.step == step) break;
      if (h.step > step) {
        pending_atoms = h;
        local_reader.fail(local_line, "timestep " + std::to_string(step) + " is not in the atom dump " +
                                          atoms->name() + " (it has timestep " + std::to_string(h.step) +
                                          " on line " + std::to_string(h.step_line) + " instead)");
      }
      atoms->skip_rows(h);
    }
    if (h.columns != atom_columns) {
      atom_map = resolve_atoms(*atoms, h, options.atoms);
      atom_columns = h.columns;
    }
    const auto& m = atom_map;
    has_z_column = m.x[2] >= 0;
    has_z_spread = false;
    // The flat table may grow with the ids seen up to 8 slots a row: a row
    // count from the file's size (h.reserve), or for gzip data at most 2^20
    // of the declared rows, so that a corrupt count cannot size it.
    FirstLines seen(std::max(h.reserve, std::min(h.count, std::size_t{1} << 20)));
    rows.reserve(h.reserve);
    atoms->read_rows(h, [&](const std::vector<std::string_view>& f, std::size_t line) {
      AtomRow row{parse_id(*atoms, line, f[static_cast<std::size_t>(m.id)], static_cast<std::size_t>(m.id)), {0, 0, 0}, 0, line};
      for (int a = 0; a < 3; ++a) {
        if (m.x[a] < 0) continue;
        const auto k = static_cast<std::size_t>(m.x[a]);
        double v = parse_number(*atoms, line, f[k], k, "position");
        if (m.scaled && h.box) v = h.box->lo[static_cast<std::size_t>(a)] +
                                   v * (h.box->hi[static_cast<std::size_t>(a)] - h.box->lo[static_cast<std::size_t>(a)]);
        row.x[static_cast<std::size_t>(a)] = v;
      }
      const auto rk = static_cast<std::size_t>(m.radius);
      row.radius = parse_number(*atoms, line, f[rk], rk, m.diameter ? "diameter" : "radius");
      if (m.diameter) row.radius /= 2;
      if (!(row.radius > 0))
        atoms->fail(line, "field " + std::to_string(rk + 1) + ": radius " + detail::quote(f[rk]) + " is not positive");
      if (const auto first = seen.insert(row.id, line))
        atoms->fail(line, "atom id " + std::to_string(row.id) + " appears twice in timestep " +
                              std::to_string(step) + " (first on line " + std::to_string(first) + ")");
      if (!rows.empty() && row.x[2] != rows.front().x[2]) has_z_spread = true;
      // Several fixes of one wall (one per atom type) add up.
      std::array<std::optional<std::array<double, 3>>, 6> per_wall;
      for (const auto& w : m.walls) {
        const auto fk = static_cast<std::size_t>(w.flag);
        if (parse_number(*atoms, line, f[fk], fk, "wall contact flag") <= 0) continue;
        auto& sum = per_wall[static_cast<std::size_t>(w.wall)];
        if (!sum) sum = std::array<double, 3>{0, 0, 0};
        for (int k = 0; k < 3; ++k)
          if (w.f[k] >= 0)
            (*sum)[static_cast<std::size_t>(k)] += parse_number(*atoms, line, f[static_cast<std::size_t>(w.f[k])],
                                                                static_cast<std::size_t>(w.f[k]), "wall force");
      }
      for (std::size_t k = 0; k < per_wall.size(); ++k)
        if (per_wall[k]) walls.push_back({rows.size(), static_cast<topology::Wall>(k), *per_wall[k]});
      rows.push_back(row);
    });
  }

  std::optional<Snapshot> next() {
    for (;;) {
      if (!local) {
        if (next_input >= inputs.size()) return std::nullopt;
        const auto& in = inputs[next_input++];
        local = std::make_unique<DumpReader>(in.local);
        atoms = in.atoms ? std::make_unique<DumpReader>(*in.atoms) : nullptr;
        pending_atoms.reset();
      }
      DumpBlockHeader h;
      if (!local->read_header(h)) {
        local.reset();
        atoms.reset();
        continue;
      }
      if (!h.local)
        local->fail(h.columns_line, "this is an atom dump (ITEM: ATOMS), expected a dump local file (ITEM: ENTRIES)");
      if (h.columns != local_columns) {
        local_map = resolve_local(*local, h, options.local);
        local_columns = h.columns;
      }
      return read_block(h);
    }
  }

  Snapshot read_block(const DumpBlockHeader& h) {
    std::vector<AtomRow> atom_rows;
    std::vector<WallRow> wall_rows;
    bool z_spread = false, z_column = false;
    if (atoms) read_atoms(h.step, *local, h.step_line, atom_rows, wall_rows, z_spread, z_column);

    int dim = options.dim;
    if (dim == 0 && atoms) dim = z_column && z_spread ? 3 : 2;
    Snapshot s{ContactNetwork(dim), local->name() + " step " + std::to_string(h.step), h.step, h.time, {}, h.box, {}, {}};
    auto& net = s.network;
    {
      std::vector<ParticleId> ids(atom_rows.size());
      for (std::size_t k = 0; k < atom_rows.size(); ++k) ids[k] = atom_rows[k].id;
      net.reserve(atom_rows.size(), h.reserve);
      // Sizes the id table once; the ids are distinct (checked as they were read).
      net.add_particles(ids);
    }
    for (std::size_t k = 0; k < atom_rows.size(); ++k) {
      const auto& a = atom_rows[k];
      const auto p = static_cast<ParticleIndex>(k);
      net.set_geometry(p, a.x, a.radius);
    }
    for (const auto& w : wall_rows) {
      const auto& f = w.f;
      try {
        net.add_wall_contact(static_cast<ParticleIndex>(w.atom), w.wall, std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]));
      } catch (const ParseError&) {
        throw;
      } catch (const InputError& e) {
        atoms->fail(atom_rows[w.atom].line, e.what());
      }
    }

    if (atoms) s.packing_fraction = packing_fraction(dim, h.box, atom_rows, wall_rows);
    const auto& m = local_map;
    const bool closed = atoms != nullptr;  // with an atom dump, the particle set is fixed
    // Repeated pairs are found after the block, in one linear pass; a row
    // that fails before then gives way to a repeat listed above it, so the
    // error reported is still the first one in the file.
    // Rows sit on consecutive lines after the ITEM line (anything else is an
    // error), so contact c of this block is on line first_row + c.
    const std::size_t first_row = h.columns_line + 1;
    const auto repeat_message = [&](std::int64_t a, std::int64_t b, std::size_t first) {
      return "contact between atoms " + std::to_string(a) + " and " + std::to_string(b) +
             " appears twice in timestep " + std::to_string(h.step) + " (first on line " +
             std::to_string(first_row + first) + "; with newton off a pair can be listed twice: use newton on)";
    };
    const auto report_repeat = [&](std::size_t before) {
      const auto repeat = net.first_repeated_contact();
      if (!repeat || first_row + repeat->first > before) return;
      const auto c = repeat->first;
      local->fail(first_row + c, repeat_message(net.id(net.contact_i(c)), net.id(net.contact_j(c)), repeat->second));
    };
    net.reserve(std::max(net.particle_count(), closed ? std::size_t{0} : h.reserve / 2), h.reserve);
    try {
    // A row is first scanned in one pass for the columns the mapping uses
    // (detail::RowScan); a row it declines is split and parsed field by
    // field, which words every problem. Both end in `row`, with the values
    // already parsed (scanned) or not (nullptr).
    std::vector<unsigned char> roles(h.columns.size(), detail::RowScan::kSkip);
    bool scannable = m.id1 >= 0 && m.id2 >= 0;
    const auto assign = [&](int k, unsigned char role) {
      if (k < 0) return;
      auto& r = roles[static_cast<std::size_t>(k)];
      if (r != detail::RowScan::kSkip && r != role) scannable = false;
      r = role;
    };
    assign(m.id1, detail::RowScan::kId);
    assign(m.id2, detail::RowScan::kId);
    assign(m.normal, detail::RowScan::kNumber);
    assign(m.force, detail::RowScan::kNumber);
    for (int k : m.force_vector) assign(k, detail::RowScan::kNumber);
    for (int k : m.normal_vector) assign(k, detail::RowScan::kNumber);
    for (int k : m.tangential) assign(k, detail::RowScan::kNumber);
    for (int k : m.check_vector) assign(k, detail::RowScan::kNumber);
    detail::RowScan scan(std::move(roles));
    const auto row = [&](const std::vector<std::string_view>& f, std::size_t line, const detail::RowScan* scanned) {
      auto col = [&](int k) { return f[static_cast<std::size_t>(k)]; };
      const auto id_at = [&](int k) {
        return scanned ? scanned->ints[static_cast<std::size_t>(k)]
                       : parse_id(*local, line, col(k), static_cast<std::size_t>(k));
      };
      const auto a = id_at(m.id1);
      const auto b = id_at(m.id2);
      if (a == b) local->fail(line, "atom " + std::to_string(a) + " is in contact with itself");
      const auto add = [&](std::int64_t id) -> ParticleIndex {  // a new id: the cold path
        if (closed)
          local->fail(line, "atom " + std::to_string(id) + " is not in timestep " + std::to_string(h.step) +
                                " of the atom dump " + atoms->name());
        return net.add_particle(id);
      };
      const auto index = [&](std::int64_t id) -> ParticleIndex {
        if (auto p = net.find(id)) return *p;
        return add(id);
      };
      const auto i = index(a), j = index(b);
      const auto num = [&](int k, const char* what) {
        return scanned ? scanned->numbers[static_cast<std::size_t>(k)]
                       : parse_number(*local, line, col(k), static_cast<std::size_t>(k), what);
      };
      double normal = ContactNetwork::kUnknown, tangential = ContactNetwork::kUnknown, force;
      const auto magnitude = [&](const std::vector<int>& parts, const char* what) {
        double sq = 0;
        for (int k : parts) sq += std::pow(num(k, what), 2);
        return std::sqrt(sq);
      };
      if (m.normal >= 0) normal = num(m.normal, "normal force");
      else if (!m.normal_vector.empty()) normal = magnitude(m.normal_vector, "normal force");
      if (m.tangential.size() == 1) {
        tangential = std::abs(num(m.tangential[0], "tangential force"));
      } else if (!m.tangential.empty()) {
        double sq = 0;
        for (int k : m.tangential) sq += std::pow(num(k, "tangential force"), 2);
        tangential = std::sqrt(sq);
      }
      if (!m.check_vector.empty()) {
        double sq = 0;
        for (int k : m.check_vector) sq += std::pow(num(k, "tangential force"), 2);
        if (std::abs(std::sqrt(sq) - tangential) > 1e-6 * (tangential + std::sqrt(sq)) + 1e-300)
          local->fail(line, "column " + local_columns[static_cast<std::size_t>(m.tangential[0])] +
                                " is not the magnitude of the three columns before it, as the default mapping "
                                "expects (compute pair/local force p1 p2 p3 p4); name the columns");
      }
      if (!m.force_vector.empty()) {
        force = magnitude(m.force_vector, "force");
      } else if (m.force >= 0) {
        force = num(m.force, "force");
        if (force < 0) local->fail(line, "field " + std::to_string(m.force + 1) + ": force " + detail::quote(col(m.force)) + " is negative");
      } else {
        // The normal and tangential parts are orthogonal: |F| = |F_n n + F_t|.
        force = std::isnan(tangential) ? std::abs(normal) : std::hypot(normal, tangential);
      }
      try {
        net.add_contact(i, j, force, normal, tangential);
      } catch (const ParseError&) {
        throw;
      } catch (const InputError& e) {
        // A repeated pair is reported before any other problem of its row.
        for (std::size_t c = 0; c < net.contact_count(); ++c)
          if (std::minmax(net.contact_i(c), net.contact_j(c)) == std::minmax(i, j))
            local->fail(line, repeat_message(a, b, c));
        local->fail(line, e.what());
      }
    };
    local->read_rows(
        h,
        [&](std::string_view text, std::size_t line) {
          if (!scannable || !scan.scan(text)) return false;
          row(scan.fields, line, &scan);
          return true;
        },
        [&](const std::vector<std::string_view>& f, std::size_t line) { row(f, line, nullptr); });
    } catch (const ParseError& e) {
      // A gzip error has no line: it comes after every row read so far.
      report_repeat(e.line() == 0 ? std::numeric_limits<std::size_t>::max() : e.line());
      throw;
    }
    report_repeat(std::numeric_limits<std::size_t>::max());
    return s;
  }
};

LammpsDumpSource::LammpsDumpSource(std::vector<LammpsInput> inputs, LammpsOptions options)
    : state_(std::make_unique<State>()) {
  if (options.dim != 0 && options.dim != 2 && options.dim != 3)
    throw InputError("dimension must be 2 or 3, got " + std::to_string(options.dim));
  state_->inputs = std::move(inputs);
  state_->options = std::move(options);
}

LammpsDumpSource::~LammpsDumpSource() = default;

std::optional<Snapshot> LammpsDumpSource::next() { return state_->next(); }

std::optional<std::filesystem::path> companion_atoms(const std::filesystem::path& local) {
  return companion_file(local, ".atoms");
}

std::vector<Snapshot> read_lammps_dump(const std::filesystem::path& local,
                                       const std::optional<std::filesystem::path>& atoms,
                                       const LammpsOptions& options) {
  LammpsDumpSource source({LammpsInput{local, atoms}}, options);
  std::vector<Snapshot> all;
  while (auto s = source.next()) all.push_back(std::move(*s));
  return all;
}

LammpsDumpKind sniff_lammps_dump(const std::filesystem::path& path) {
  // What cannot be opened or decompressed is not a dump here: the reader that
  // opens it next reports the problem.
  try {
    const auto stream = open_input_file(path);
    return sniff_lammps_dump(*stream);
  } catch (const ParseError&) {
    return LammpsDumpKind::NotADump;
  }
}

LammpsDumpKind sniff_lammps_dump(std::istream& in) {
  std::string line;
  // The first non-blank line must be ITEM: TIMESTEP; the ITEM: ENTRIES/ATOMS
  // line follows within a dozen lines.
  for (int k = 0; k < 5 && std::getline(in, line); ++k) {
    auto s = std::string_view(line);
    while (!s.empty() && (s.back() == '\r' || s.back() == ' ')) s.remove_suffix(1);
    if (s.empty()) continue;
    if (s != "ITEM: TIMESTEP") return LammpsDumpKind::NotADump;
    break;
  }
  if (line.rfind("ITEM: TIMESTEP", 0) != 0) return LammpsDumpKind::NotADump;
  for (int k = 0; k < 20 && std::getline(in, line); ++k) {
    if (line.rfind("ITEM: ENTRIES", 0) == 0) return LammpsDumpKind::Local;
    if (line.rfind("ITEM: ATOMS", 0) == 0) return LammpsDumpKind::Atoms;
  }
  return LammpsDumpKind::Local;  // a truncated header: let the reader report it
}

}  // namespace forcenet::io
