#include "forcenet/io/contact_file.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <utility>

#include "forcenet/error.hpp"
#include "forcenet/io/input_file.hpp"
#include "line_reader.hpp"
#include "record_lines.hpp"
#include "text_fields.hpp"

namespace forcenet::io {

using topology::ContactNetwork;
using topology::Wall;

namespace {

// Recognises "# dim 3", "# dim: 3", "# dim = 3" and "# columns: name name ...".
struct Directive {
  int dim = 0;                      // 0 when the line is not a dim directive
  std::vector<std::string> columns; // empty when not a columns directive
};

Directive parse_directive(std::string_view line, const std::string& name, std::size_t line_no) {
  Directive d;
  auto hash = line.find('#');
  if (hash == std::string_view::npos) return d;
  std::string_view rest = line.substr(hash + 1);
  if (!rest.empty() && rest.back() == '\r') rest.remove_suffix(1);
  std::vector<std::string_view> words;
  std::string cleaned(rest);
  std::replace(cleaned.begin(), cleaned.end(), ':', ' ');
  std::replace(cleaned.begin(), cleaned.end(), '=', ' ');
  detail::split_fields(cleaned, words);
  if (words.empty()) return d;
  if ((words[0] == "dim" || words[0] == "dimension") && words.size() == 2) {
    if (words[1] == "2") d.dim = 2;
    else if (words[1] == "3") d.dim = 3;
    else throw ParseError(name, line_no, "dimension must be 2 or 3, got " + detail::quote(words[1]));
  } else if (words[0] == "columns" && words.size() > 1) {
    for (std::size_t k = 1; k < words.size(); ++k) d.columns.emplace_back(words[k]);
  }
  return d;
}

bool is_forcenet_header(std::string_view line) {
  const auto hash = line.find('#');
  const auto word = line.find_first_not_of(" \t", hash + 1);
  return word != std::string_view::npos && line.substr(word, 8) == "forcenet";
}

bool starts_with_hash(std::string_view line) {
  auto first = line.find_first_not_of(" \t");
  return first != std::string_view::npos && line[first] == '#';
}

class LineParser {
public:
  LineParser(const std::string& name, std::size_t line) : name_(name), line_(line) {}

  [[noreturn]] void fail(const std::string& problem) const { throw ParseError(name_, line_, problem); }

  std::int64_t id(std::string_view field, int column) const {
    std::int64_t value = 0;
    switch (detail::parse_non_negative(field, value)) {
      case detail::IntStatus::Ok: return value;
      case detail::IntStatus::Negative:
        fail("field " + std::to_string(column) + ": particle id " + detail::quote(field) + " is negative");
      case detail::IntStatus::TooLarge:
        fail("field " + std::to_string(column) + ": particle id " + detail::quote(field) + " is too large");
      case detail::IntStatus::NotInteger: break;
    }
    fail("field " + std::to_string(column) + ": particle id " + detail::quote(field) +
         " is not a non-negative integer");
  }

  double number(std::string_view field, int column, const char* what) const {
    auto value = detail::parse_double(field);
    if (!value) fail("field " + std::to_string(column) + ": " + what + " " + detail::quote(field) + " is not a number");
    if (std::isnan(*value)) fail("field " + std::to_string(column) + ": " + what + " is NaN");
    if (std::isinf(*value)) fail("field " + std::to_string(column) + ": " + what + " " + detail::quote(field) + " is infinite or out of range");
    return *value;
  }

  double force(std::string_view field, int column, const char* what) const {
    double f = number(field, column, what);
    if (f < 0) fail("field " + std::to_string(column) + ": " + what + " " + detail::quote(field) + " is negative");
    return f;
  }

private:
  const std::string& name_;
  std::size_t line_;
};

bool looks_numeric(std::string_view field) {
  return !field.empty() && (std::isdigit(static_cast<unsigned char>(field[0])) || field[0] == '-' ||
                            field[0] == '+' || field[0] == '.');
}

}  // namespace

ContactNetwork read_positions(std::istream& in, const std::string& name) {
  ContactNetwork network;
  detail::LineReader lines(in);
  std::string_view line;
  std::size_t line_no = 0;
  std::size_t expected_fields = 0, first_line = 0;
  std::vector<std::string_view> fields;
  while (lines.next(line)) {
    ++line_no;
    if (starts_with_hash(line)) continue;
    detail::split_record(line, fields);
    if (fields.empty()) continue;
    LineParser p(name, line_no);
    if (expected_fields == 0) {
      if (fields.size() != 4 && fields.size() != 5)
        p.fail("expected 4 fields (id x y r) or 5 (id x y z r), got " + std::to_string(fields.size()));
      expected_fields = fields.size();
      first_line = line_no;
      network.set_dim(expected_fields == 4 ? 2 : 3);
    } else if (fields.size() != expected_fields) {
      p.fail("expected " + std::to_string(expected_fields) + " fields as on line " + std::to_string(first_line) +
             ", got " + std::to_string(fields.size()));
    }
    const auto id = p.id(fields[0], 1);
    std::array<Coord, 3> x{0, 0, 0};
    const std::size_t coords = expected_fields - 2;
    for (std::size_t k = 0; k < coords; ++k) x[k] = p.number(fields[1 + k], static_cast<int>(2 + k), "coordinate");
    const double r = p.number(fields[expected_fields - 1], static_cast<int>(expected_fields), "radius");
    if (!(r > 0)) p.fail("field " + std::to_string(expected_fields) + ": radius " + detail::quote(fields.back()) + " is not positive");
    if (network.find(id)) p.fail("particle id " + std::to_string(id) + " appears twice");
    network.set_geometry(network.add_particle(id), x, r);
  }
  if (in.bad()) throw ParseError(name, line_no, "read error");
  if (network.particle_count() == 0) throw ParseError(name, 0, "no particles (the file is empty)");
  return network;
}

ContactNetwork read_contacts(std::istream& in, const std::string& name, ContactNetwork network) {
  const bool ids_fixed = network.particle_count() > 0;
  detail::LineReader lines(in);
  std::string_view line;
  std::size_t line_no = 0, records = 0;
  std::size_t normal_column = 3, tangential_column = 4;  // 0-based; changed by "# columns:"
  std::vector<std::string_view> fields;
  detail::RecordLines contact_lines;  // line of each particle-particle contact
  detail::RecordLines wall_lines;     // line of each wall contact
  bool header = false;  // a "# forcenet" line or a directive: the file is a network, even without contacts

  detail::SimpleRecord simple;
  while (lines.next(line)) {
    ++line_no;
    // "i j force", the usual record, in one pass; anything else below.
    std::int64_t id_i = 0, id_j = -1;
    std::optional<Wall> wall;
    double f = 0, fn = ContactNetwork::kUnknown, ft = ContactNetwork::kUnknown;
    const bool is_simple = detail::parse_simple_record(line, simple);
    if (is_simple) {
      id_i = simple.i;
      id_j = simple.j;
      f = simple.force;
      ++records;
    } else if (starts_with_hash(line)) {
      const Directive d = parse_directive(line, name, line_no);
      if (d.dim != 0 || !d.columns.empty() || is_forcenet_header(line)) header = true;
      if (d.dim != 0) {
        if (network.dim() != 0 && network.dim() != d.dim)
          throw ParseError(name, line_no, "dim " + std::to_string(d.dim) + " disagrees with the " +
                                              std::to_string(network.dim()) + "D positions file");
        network.set_dim(d.dim);
      }
      if (!d.columns.empty()) {
        normal_column = tangential_column = std::size_t(-1);
        for (std::size_t k = 3; k < d.columns.size(); ++k) {
          if (d.columns[k] == "normal") normal_column = k;
          if (d.columns[k] == "tangential") tangential_column = k;
        }
      }
      continue;
    }
    LineParser p(name, line_no);
    if (!is_simple) {
      detail::split_record(line, fields);
      if (fields.empty()) continue;
      ++records;
      if (fields.size() < 3)
        p.fail("expected at least 3 fields (i j force), got " + std::to_string(fields.size()));

      id_i = p.id(fields[0], 1);
      if (looks_numeric(fields[1])) {
        id_j = p.id(fields[1], 2);
      } else {
        wall = topology::parse_wall(fields[1]);
        if (!wall) p.fail("field 2: unknown wall name " + detail::quote(fields[1]) + " (walls are x- x+ y- y+ z- z+)");
        if (network.dim() == 2 && topology::wall_axis(*wall) == 2)
          p.fail("field 2: wall " + std::string(fields[1]) + " in a 2D network");
      }
      f = p.force(fields[2], 3, "force");
      for (std::size_t k = 3; k < fields.size(); ++k) {
        const int column = static_cast<int>(k + 1);
        if (k == normal_column) fn = p.force(fields[k], column, "normal force");
        else if (k == tangential_column) ft = p.force(fields[k], column, "tangential force");
        else p.number(fields[k], column, "value");  // further columns: checked, not kept
      }
    }

    auto index = [&](std::int64_t id) {
      if (ids_fixed) {
        auto found = network.find(id);
        if (!found) p.fail("particle " + std::to_string(id) + " is not in the positions file");
        return *found;
      }
      return network.particle(id);
    };
    const auto pi = index(id_i);
    if (wall) {
      wall_lines.add(network.wall_contact_count(), line_no);
      network.add_wall_contact(pi, *wall, f, fn, ft);
    } else {
      if (id_i == id_j) p.fail("particle " + std::to_string(id_i) + " is in contact with itself");
      const auto pj = index(id_j);
      contact_lines.add(network.contact_count(), line_no);
      network.add_contact(pi, pj, f, fn, ft);
    }
  }
  if (in.bad()) throw ParseError(name, line_no, "read error");
  // A dilute packing has no contacts: that is a network, if the file says it
  // is one (a header) or its particles are known (a positions file).
  if (records == 0 && !header && !ids_fixed)
    throw ParseError(name, 0,
                     "no contacts and no '# forcenet contacts' header (the file is empty or only comments); "
                     "a network without contacts needs the header or a positions file");

  if (const auto repeat = network.first_repeated_contact()) {
    const auto [again, first] = *repeat;
    const auto i = network.contact_i(again), j = network.contact_j(again);
    throw ParseError(name, contact_lines.line(again),
                     "contact between particles " + std::to_string(network.id(std::min(i, j))) + " and " +
                         std::to_string(network.id(std::max(i, j))) + " appears twice (first on line " +
                         std::to_string(contact_lines.line(first)) + ")");
  }
  if (const auto repeat = network.first_repeated_wall_contact()) {
    const auto [again, first] = *repeat;
    throw ParseError(name, wall_lines.line(again),
                     "contact of particle " + std::to_string(network.id(network.wall_contact_particle(again))) +
                         " with wall " + std::string(topology::wall_name(network.wall_contact_wall(again))) +
                         " appears twice (first on line " + std::to_string(wall_lines.line(first)) + ")");
  }
  return network;
}

ContactColumns parse_contact_columns(const std::vector<std::string>& entries, const std::string& option) {
  ContactColumns c;
  for (const auto& e : entries) {
    const auto eq = e.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == e.size())
      throw InputError(option + ": expected ROLE=NAME (roles i, j, force, normal, tangential), got '" + e + "'");
    const std::string role = e.substr(0, eq), column = e.substr(eq + 1);
    std::string* slot = role == "i"            ? &c.i
                        : role == "j"          ? &c.j
                        : role == "force"      ? &c.force
                        : role == "normal"     ? &c.normal
                        : role == "tangential" ? &c.tangential
                                               : nullptr;
    if (!slot) throw InputError(option + ": unknown role '" + role + "' (roles are i, j, force, normal, tangential)");
    if (!slot->empty()) throw InputError(option + ": role '" + role + "' given twice");
    *slot = column;
  }
  if (c.i.empty() || c.j.empty()) throw InputError(option + ": needs i=NAME and j=NAME");
  if (c.force.empty() && c.normal.empty()) throw InputError(option + ": needs force=NAME or normal=NAME");
  return c;
}

namespace {

void put_number(std::string& out, double value) {
  char buffer[32];
  auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);  // shortest round-trip form
  (void)ec;
  out.append(buffer, end);
}

}  // namespace

ContactNetwork read_contact_table(std::istream& in, const std::string& name, const ContactColumns& roles,
                                  ContactNetwork network) {
  // Each line of the table becomes one line of a plain contact file
  // ("i j force normal tangential", a comment for anything else), so that
  // read_contacts makes every structural check (repeats, walls, positions)
  // with the same line numbers; the fields are parsed and checked here, where
  // their column numbers and names are known.
  detail::LineReader lines(in);
  std::string_view line;
  std::size_t line_no = 0, header_line = 0;
  std::vector<std::string> names;
  std::vector<std::string_view> fields;
  int col_i = -1, col_j = -1, col_force = -1, col_normal = -1, col_tangential = -1;
  std::string text;  // line k of it is line k of the table
  while (lines.next(line)) {
    ++line_no;
    const auto emit = [&](const std::string& l) { text += l, text += '\n'; };
    LineParser p(name, line_no);
    if (starts_with_hash(line)) {
      // Comments pass through ("# dim 2" keeps its meaning), but for a
      // columns directive: the header line names the columns here.
      emit(parse_directive(line, name, line_no).columns.empty() ? std::string(line) : std::string("#"));
      continue;
    }
    detail::split_record(line, fields);
    if (fields.empty()) {
      emit("");
      continue;
    }
    if (!header_line) {
      header_line = line_no;
      for (auto f : fields) {
        if (f.size() >= 2 && f.front() == '"' && f.back() == '"') f = f.substr(1, f.size() - 2);
        names.emplace_back(f);
      }
      const auto find = [&](const std::string& want, const char* role) {
        if (want.empty()) return -1;
        for (std::size_t k = 0; k < names.size(); ++k)
          if (names[k] == want) return static_cast<int>(k);
        std::string all;
        for (const auto& n : names) all += (all.empty() ? "" : ", ") + n;
        p.fail("no column '" + want + "' (" + role + ") in the header (columns: " + all + ")");
      };
      col_i = find(roles.i, "i");
      col_j = find(roles.j, "j");
      col_force = find(roles.force, "force");
      col_normal = find(roles.normal, "normal");
      col_tangential = find(roles.tangential, "tangential");
      // The header's line tells the plain reader which parts follow the force.
      emit(std::string("# columns: i j force") + (col_normal >= 0 ? " normal" : "") +
           (col_tangential >= 0 ? " tangential" : ""));
      continue;
    }
    if (fields.size() != names.size())
      p.fail("expected " + std::to_string(names.size()) + " fields as named on line " + std::to_string(header_line) +
             ", got " + std::to_string(fields.size()));
    const auto field = [&](int k) { return fields[static_cast<std::size_t>(k)]; };
    std::string out;
    out += std::to_string(p.id(field(col_i), col_i + 1));
    out += ' ';
    const auto j = field(col_j);
    if (looks_numeric(j)) {
      out += std::to_string(p.id(j, col_j + 1));
    } else {
      if (!topology::parse_wall(j))
        p.fail("field " + std::to_string(col_j + 1) + ": unknown wall name " + detail::quote(j) +
               " (walls are x- x+ y- y+ z- z+)");
      out += j;
    }
    double fn = ContactNetwork::kUnknown, ft = ContactNetwork::kUnknown, f = 0;
    if (col_normal >= 0) fn = p.force(field(col_normal), col_normal + 1, "normal force");
    if (col_tangential >= 0) ft = p.force(field(col_tangential), col_tangential + 1, "tangential force");
    if (col_force >= 0) f = p.force(field(col_force), col_force + 1, "force");
    else f = std::isnan(ft) ? fn : std::hypot(fn, ft);
    out += ' ';
    put_number(out, f);
    if (col_normal >= 0) out += ' ', put_number(out, fn);
    if (col_tangential >= 0) out += ' ', put_number(out, ft);
    emit(out);
  }
  if (in.bad()) throw ParseError(name, line_no, "read error");
  if (!header_line) throw ParseError(name, 0, "no header line naming the columns (the file is empty or only comments)");
  std::istringstream plain(text);
  return read_contacts(plain, name, std::move(network));
}

ContactNetwork read_contact_table(const std::filesystem::path& table, const ContactColumns& columns,
                                  const std::optional<std::filesystem::path>& positions) {
  ContactNetwork network;
  if (positions) {
    const auto in = open_input_file(*positions);
    network = read_positions(*in, input_name(*positions));
  }
  const auto in = open_input_file(table);
  return read_contact_table(*in, input_name(table), columns, std::move(network));
}

std::optional<std::filesystem::path> companion_positions(const std::filesystem::path& contacts) {
  return companion_file(contacts, ".positions");
}

ContactNetwork read_contact_file(const std::filesystem::path& contacts,
                                 const std::optional<std::filesystem::path>& positions) {
  ContactNetwork network;
  if (positions) {
    const auto in = open_input_file(*positions);
    network = read_positions(*in, input_name(*positions));
  }
  // Room for the contacts up front, from the file's size (records of 15-50
  // bytes are typical; a gzip file gets too little room, which only means
  // some growth), so that the arrays are not copied as they grow: capacity
  // that is never written costs address space, not memory.
  std::error_code ec;
  if (!is_standard_input(contacts)) {
    const auto bytes = std::filesystem::file_size(contacts, ec);
    if (!ec) {
      const auto records = static_cast<std::size_t>(std::min<std::uintmax_t>(bytes / 16 + 16, std::uintmax_t{1} << 31));
      network.reserve(std::max(network.particle_count(), records / 2), records);
    }
  }
  const auto in = open_input_file(contacts);
  return read_contacts(*in, input_name(contacts), std::move(network));
}

namespace {
void put_number(std::ostream& out, double value) {
  char buffer[32];
  auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);  // shortest round-trip form
  (void)ec;
  out.write(buffer, end - buffer);
}
}  // namespace

void write_contacts(std::ostream& out, const ContactNetwork& network, const std::string& provenance) {
  out << "# forcenet contacts" << (provenance.empty() ? "" : ": " + provenance) << '\n';
  if (network.dim() != 0) out << "# dim " << network.dim() << '\n';
  bool parts = true;
  for (std::size_t c = 0; c < network.contact_count() && parts; ++c)
    parts = !std::isnan(network.normal_force(c)) && !std::isnan(network.tangential_force(c));
  for (std::size_t c = 0; c < network.wall_contact_count() && parts; ++c)
    parts = !std::isnan(network.wall_contact_normal(c)) && !std::isnan(network.wall_contact_tangential(c));
  out << (parts ? "# columns: i j force normal tangential\n" : "# columns: i j force\n");
  auto tail = [&](double f, double fn, double ft) {
    put_number(out, f);
    if (parts) {
      out << ' ';
      put_number(out, fn);
      out << ' ';
      put_number(out, ft);
    }
    out << '\n';
  };
  for (std::size_t c = 0; c < network.contact_count(); ++c) {
    out << network.id(network.contact_i(c)) << ' ' << network.id(network.contact_j(c)) << ' ';
    tail(network.force(c), network.normal_force(c), network.tangential_force(c));
  }
  for (std::size_t c = 0; c < network.wall_contact_count(); ++c) {
    out << network.id(network.wall_contact_particle(c)) << ' '
        << topology::wall_name(network.wall_contact_wall(c)) << ' ';
    tail(network.wall_contact_force(c), network.wall_contact_normal(c), network.wall_contact_tangential(c));
  }
}

void write_positions(std::ostream& out, const ContactNetwork& network, const std::string& provenance) {
  if (!network.has_geometry()) throw Error("write_positions: the network has no positions");
  const int dim = network.dim() == 3 ? 3 : 2;
  out << "# forcenet positions" << (provenance.empty() ? "" : ": " + provenance) << '\n';
  out << (dim == 2 ? "# columns: id x y r\n" : "# columns: id x y z r\n");
  for (ParticleIndex p = 0; p < network.particle_count(); ++p) {
    out << network.id(p);
    for (int k = 0; k < dim; ++k) {
      out << ' ';
      put_number(out, network.position(p)[static_cast<std::size_t>(k)]);
    }
    out << ' ';
    put_number(out, network.radius(p));
    out << '\n';
  }
}

}  // namespace forcenet::io
