// FstatSource: MercuryDPM .fstat files, one time step at a time (mercury.hpp).
#include "forcenet/io/mercury.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <string>
#include <unordered_map>

#include "forcenet/error.hpp"
#include "forcenet/io/input_file.hpp"
#include "line_reader.hpp"
#include "text_fields.hpp"

namespace forcenet::io {

using topology::ContactNetwork;
using topology::Snapshot;
using topology::Wall;

namespace {

constexpr std::size_t kMinFields = 10;  // t i j cx cy cz delta delta_t Fn |Ft|

struct Row {
  std::size_t line;
  double t;
  std::int64_t i, j;
  std::array<double, 3> c;
  double fn, ft;
  bool has_normal;
  std::array<double, 3> n;
};

bool same_force(double a, double b) { return std::abs(a - b) <= 1e-6 * std::max(std::abs(a), std::abs(b)) + 1e-300; }

}  // namespace

struct FstatSource::State {
  std::string name;
  std::unique_ptr<std::istream> stream;
  std::unique_ptr<detail::LineReader> lines;  // reads `stream`
  FstatOptions options;
  std::size_t line_no = 0;
  std::string_view line;  // a view into `lines`, valid until its next read
  bool pending_header = false;  // `line` holds a header line of the next block
  bool done = false;

  [[noreturn]] void fail(std::size_t at, const std::string& problem) const { throw ParseError(name, at, problem); }

  std::int64_t integer(std::string_view field, std::size_t column, const char* what) const {
    // Indices are written as integers; accept an integral float too.
    const auto d = detail::parse_double(field);
    if (!d || !std::isfinite(*d) || std::floor(*d) != *d || std::abs(*d) > 9.0e15)
      fail(line_no, "field " + std::to_string(column) + ": " + what + " " + detail::quote(field) + " is not an integer");
    return static_cast<std::int64_t>(*d);
  }

  double number(std::string_view field, std::size_t column, const char* what) const {
    const auto d = detail::parse_double(field);
    if (!d) fail(line_no, "field " + std::to_string(column) + ": " + what + " " + detail::quote(field) + " is not a number");
    if (!std::isfinite(*d)) fail(line_no, "field " + std::to_string(column) + ": " + what + " " + detail::quote(field) + " is not finite");
    return *d;
  }

  static bool is_header(std::string_view s) {
    const auto k = s.find_first_not_of(" \t");
    return k != std::string_view::npos && s[k] == '#';
  }

  std::optional<Snapshot> next() {
    if (done) return std::nullopt;
    // Header lines of this block.
    std::optional<double> header_time;
    std::size_t block_line = 0;
    auto take_header = [&] {
      if (!block_line) {
        block_line = line_no;
        std::vector<std::string_view> f;
        detail::split_fields(std::string_view(line).substr(line.find('#') + 1), f);
        if (!f.empty())
          if (auto v = detail::parse_double(f[0]); v && std::isfinite(*v)) header_time = *v;
      }
    };
    if (pending_header) {
      take_header();
      pending_header = false;
    }
    std::vector<Row> rows;
    std::vector<std::string_view> f;
    while (lines->next(line)) {
      ++line_no;
      if (is_header(line)) {
        if (!rows.empty()) {
          pending_header = true;
          break;
        }
        take_header();
        continue;
      }
      detail::split_record(line, f);
      if (f.empty()) continue;
      if (f.size() < kMinFields)
        fail(line_no, "expected at least 10 fields (t i j cx cy cz delta delta_t Fn Ft), got " + std::to_string(f.size()));
      Row r{line_no, number(f[0], 1, "time"), integer(f[1], 2, "particle index"), integer(f[2], 3, "partner index"),
            {number(f[3], 4, "contact point"), number(f[4], 5, "contact point"), number(f[5], 6, "contact point")},
            number(f[8], 9, "normal force"), number(f[9], 10, "tangential force"), f.size() >= 13, {0, 0, 0}};
      if (r.i < 0) fail(line_no, "field 2: particle index " + detail::quote(f[1]) + " is negative (only the partner j can be a wall)");
      if (r.fn < 0) fail(line_no, "field 9: normal force " + detail::quote(f[8]) + " is negative (the format stores |Fn|)");
      if (r.ft < 0) fail(line_no, "field 10: tangential force " + detail::quote(f[9]) + " is negative (the format stores |Ft|)");
      if (r.i == r.j) fail(line_no, "particle " + std::to_string(r.i) + " is in contact with itself");
      if (r.has_normal)
        for (std::size_t k = 0; k < 3; ++k) r.n[k] = number(f[10 + k], 11 + k, "normal");
      if (!rows.empty() && r.t != rows.front().t)
        fail(line_no, "time " + detail::quote(f[0]) + " differs from the time of this block's first contact (line " +
                          std::to_string(rows.front().line) + ") and no '#' header line separates them");
      rows.push_back(r);
    }
    if (!pending_header) done = true;
    if (rows.empty() && !block_line) return std::nullopt;
    return build(rows, header_time, block_line);
  }

  Snapshot build(const std::vector<Row>& rows, std::optional<double> header_time, std::size_t block_line) {
    int dim = options.dim;
    if (dim == 0) {
      dim = 2;
      for (const auto& r : rows)
        if (r.c[2] != 0 || (r.has_normal && r.n[2] != 0)) dim = 3;
    }
    const double t = rows.empty() ? header_time.value_or(0) : rows.front().t;
    char text[32];
    const auto end = std::to_chars(text, text + sizeof text, t).ptr;
    Snapshot s{ContactNetwork(dim), name + " t=" + std::string(text, end), {}, t, {}, {}, {}, {}};
    if (rows.empty() && !header_time) s.time.reset();
    auto& net = s.network;

    // Merge the two listings of a contact. Rows sorted by their key (then by
    // row) put each contact's listings side by side; the row that breaks a
    // rule earliest in the file is the one reported, as a pass in file order
    // would report it.
    const auto key_of = [&](std::size_t k) {
      const auto& r = rows[k];
      return r.j < 0 ? std::make_pair(r.i, r.j) : std::make_pair(std::min(r.i, r.j), std::max(r.i, r.j));
    };
    std::vector<std::size_t> order(rows.size());
    for (std::size_t k = 0; k < rows.size(); ++k) order[k] = k;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      const auto ka = key_of(a), kb = key_of(b);
      return ka != kb ? ka < kb : a < b;
    });
    std::vector<unsigned char> first_listing(rows.size(), 0);
    std::size_t bad = rows.size(), bad_first = 0;
    bool bad_count = false;
    for (std::size_t g = 0; g < order.size();) {
      std::size_t e = g + 1;
      while (e < order.size() && key_of(order[e]) == key_of(order[g])) ++e;
      first_listing[order[g]] = 1;
      const auto& first = rows[order[g]];
      for (std::size_t k = g + 1; k < e && k - g < 3; ++k) {
        const std::size_t row = order[k];
        const bool too_many = k - g >= 2;
        const bool differ = !same_force(first.fn, rows[row].fn) || !same_force(first.ft, rows[row].ft);
        if ((too_many || differ) && row < bad) {
          bad = row;
          bad_first = order[g];
          bad_count = too_many;
          break;
        }
      }
      g = e;
    }
    if (bad < rows.size()) {
      const auto& r = rows[bad];
      const auto key = key_of(bad);
      const std::string what = r.j < 0 ? "contact of particle " + std::to_string(r.i) + " with wall j = " + std::to_string(r.j)
                                       : "contact between particles " + std::to_string(key.first) + " and " + std::to_string(key.second);
      const std::string first_line = std::to_string(rows[bad_first].line);
      if (bad_count) fail(r.line, what + " appears more than twice (first on line " + first_line + ")");
      fail(r.line, what + " appears twice with different forces (first on line " + first_line + ")");
    }
    std::vector<std::size_t> unique;
    unique.reserve(rows.size() / 2 + 1);
    for (std::size_t k = 0; k < rows.size(); ++k)
      if (first_listing[k]) unique.push_back(k);

    // Name the walls.
    std::map<std::int64_t, Wall> names(options.walls.begin(), options.walls.end());
    std::map<std::int64_t, std::vector<std::size_t>> wall_rows;
    std::array<double, 3> lo{}, hi{};
    lo.fill(std::numeric_limits<double>::infinity());
    hi.fill(-std::numeric_limits<double>::infinity());
    for (auto k : unique) {
      const auto& r = rows[k];
      if (r.j < 0) {
        wall_rows[r.j].push_back(k);
      } else {
        for (std::size_t a = 0; a < 3; ++a) lo[a] = std::min(lo[a], r.c[a]), hi[a] = std::max(hi[a], r.c[a]);
      }
    }
    for (const auto& [j, ks] : wall_rows) {
      if (names.count(j)) continue;
      const auto& first = rows[ks.front()];
      const std::string how = "; name it (FstatOptions::walls, pd-tool --fstat-wall y-=" + std::to_string(j) + ")";
      if (!first.has_normal)
        fail(first.line, "wall j = " + std::to_string(j) + " cannot be named without the normal columns" + how);
      int axis = -1;
      for (std::size_t a = 0; a < static_cast<std::size_t>(dim); ++a)
        if (std::abs(first.n[a]) > 1 - 1e-6) axis = static_cast<int>(a);
      double mean = 0;
      for (auto k : ks) {
        const auto& r = rows[k];
        if (axis < 0 || std::abs(r.n[static_cast<std::size_t>(axis)]) <= 1 - 1e-6)
          fail(r.line, "wall j = " + std::to_string(j) + " is not a flat wall normal to an axis" + how);
        mean += r.c[static_cast<std::size_t>(axis)];
      }
      mean /= static_cast<double>(ks.size());
      const auto a = static_cast<std::size_t>(axis);
      if (!(lo[a] <= hi[a]))
        fail(first.line, "wall j = " + std::to_string(j) + ": no particle-particle contact to tell its side" + how);
      Wall w;
      if (mean <= lo[a]) w = static_cast<Wall>(2 * a);
      else if (mean >= hi[a]) w = static_cast<Wall>(2 * a + 1);
      else fail(first.line, "wall j = " + std::to_string(j) + " lies among the particle contacts, not on one side" + how);
      for (const auto& [other, other_wall] : names)
        if (other_wall == w && wall_rows.count(other))
          fail(first.line, "walls j = " + std::to_string(other) + " and j = " + std::to_string(j) + " would both be " +
                               std::string(topology::wall_name(w)) + how);
      names[j] = w;
    }

    for (auto k : unique) {
      const auto& r = rows[k];
      try {
        const auto i = net.particle(r.i);
        const double force = std::hypot(r.fn, r.ft);  // |Fn n + Ft t|, n and t orthogonal
        if (r.j < 0) net.add_wall_contact(i, names.at(r.j), force, r.fn, r.ft);
        else net.add_contact(i, net.particle(r.j), force, r.fn, r.ft);
      } catch (const ParseError&) {
        throw;
      } catch (const InputError& e) {
        fail(r.line, e.what());
      }
    }
    (void)block_line;
    return s;
  }
};

FstatSource::FstatSource(const std::filesystem::path& path, FstatOptions options) : state_(std::make_unique<State>()) {
  state_->name = input_name(path);
  state_->options = std::move(options);
  if (state_->options.dim != 0 && state_->options.dim != 2 && state_->options.dim != 3)
    throw InputError("dimension must be 2 or 3, got " + std::to_string(state_->options.dim));
  state_->stream = open_input_file(path);
  state_->lines = std::make_unique<detail::LineReader>(*state_->stream);
}

FstatSource::~FstatSource() = default;

std::optional<Snapshot> FstatSource::next() { return state_->next(); }

long long parse_fstat_wall_index(const std::string& j, const std::string& option) {
  std::size_t used = 0;
  long long value = 0;
  try {
    value = std::stoll(j, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != j.size() || value >= 0)
    throw InputError(option + ": J must be a negative integer (the partner index of the wall), got '" + j + "'");
  return value;
}

std::vector<Snapshot> read_fstat(const std::filesystem::path& path, const FstatOptions& options) {
  FstatSource source(path, options);
  std::vector<Snapshot> all;
  while (auto s = source.next()) all.push_back(std::move(*s));
  return all;
}

}  // namespace forcenet::io
