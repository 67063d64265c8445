// Small helpers shared by the text readers: line splitting and strict number
// parsing with messages fit for a one-line error.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <fast_float/fast_float.h>

namespace forcenet::io::detail {

// Drops a trailing '\r' and everything from the first '#'.
inline std::string_view strip_comment(std::string_view line) {
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  if (auto hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
  return line;
}

inline bool is_separator(char c) { return c == ' ' || c == '\t' || c == ',' || c == '\r' || c == '\v' || c == '\f'; }

// Splits on spaces, tabs and commas (any mix, any number of them).
inline void split_fields(std::string_view line, std::vector<std::string_view>& fields) {
  fields.clear();
  std::size_t k = 0;
  while (k < line.size()) {
    while (k < line.size() && is_separator(line[k])) ++k;
    const std::size_t start = k;
    while (k < line.size() && !is_separator(line[k])) ++k;
    if (k > start) fields.push_back(line.substr(start, k - start));
  }
}

// The class of each byte for the one-pass scanners below: 0 part of a field,
// 1 a separator (is_separator), 2 '#', where the record ends.
inline constexpr std::array<unsigned char, 256> kByteClass = [] {
  std::array<unsigned char, 256> c{};
  for (const char s : {' ', '\t', ',', '\r', '\v', '\f'}) c[static_cast<unsigned char>(s)] = 1;
  c[static_cast<unsigned char>('#')] = 2;
  return c;
}();

inline unsigned byte_class(char c) { return kByteClass[static_cast<unsigned char>(c)]; }

// split_fields(strip_comment(line), fields) in one pass: the fields before
// the first '#' ('\r' is a separator, so a trailing one needs no care).
// The readers call this once a record; a character class table decides each
// byte with one load instead of the six comparisons of is_separator.
inline void split_record(std::string_view line, std::vector<std::string_view>& fields) {
  fields.clear();
  const char* p = line.data();
  const char* const end = p + line.size();
  for (;;) {
    while (p != end && byte_class(*p) == 1) ++p;
    if (p == end || *p == '#') return;
    const char* start = p;
    while (p != end && byte_class(*p) == 0) ++p;
    fields.emplace_back(start, static_cast<std::size_t>(p - start));
  }
}

inline std::string quote(std::string_view field) {
  constexpr std::size_t kMax = 40;
  std::string s(field.substr(0, kMax));
  if (field.size() > kMax) s += "...";
  return "'" + s + "'";
}

// A finite or non-finite double, or nullopt when the text is not a number.
// Subnormal values parse; overflow gives +-inf and underflow 0 (the callers
// reject the infinities with their own words). fast_float is used rather than
// std::from_chars because it is inlined into the readers' loops and about
// twice as fast there (docs/performance.md, "Readers, second pass"); it
// accepts exactly the texts std::from_chars accepts in the general format
// (tests/io/test_text_fields.cpp checks the two side by side), and it rounds
// to nearest, as strtod does, for the texts from_chars calls out of range.
inline std::optional<double> parse_double(std::string_view text) {
  const char* first = text.data();
  const char* last = first + text.size();
  if (first != last && *first == '+') ++first;  // neither parser takes a leading '+'
  double value = 0;
  const auto [ptr, ec] = fast_float::from_chars(first, last, value);
  if (ptr != last || ec != std::errc()) return std::nullopt;
  return value;
}

enum class IntStatus { Ok, NotInteger, Negative, TooLarge };

// Written out rather than std::from_chars, which cost a tenth of the contact
// reader's time: digits are checked and accumulated in one pass. The answers
// are std::from_chars's on an int64 after an optional leading '+': a
// character that is not a digit anywhere (after one '-') makes NotInteger,
// whatever the length; then a value outside int64 makes TooLarge; then a
// value below zero makes Negative ("-0" is 0, and Ok).
inline IntStatus parse_non_negative(std::string_view text, std::int64_t& value) {
  const char* p = text.data();
  const char* last = p + text.size();
  if (p != last && *p == '+') ++p;
  const bool negative = p != last && *p == '-';
  if (negative) ++p;
  if (p == last) return IntStatus::NotInteger;
  std::uint64_t v = 0;
  if (last - p <= 18) {  // the common case: no 18-digit number overflows 64 bits
    for (; p != last; ++p) {
      const auto d = static_cast<unsigned>(static_cast<unsigned char>(*p)) - unsigned{'0'};
      if (d > 9) return IntStatus::NotInteger;
      v = v * 10 + d;
    }
    value = negative ? -static_cast<std::int64_t>(v) : static_cast<std::int64_t>(v);
    return negative && v != 0 ? IntStatus::Negative : IntStatus::Ok;
  }
  // An overflow is remembered, not returned: a later bad character still wins.
  bool overflow = false;
  for (; p != last; ++p) {
    const auto d = static_cast<unsigned>(static_cast<unsigned char>(*p)) - unsigned{'0'};
    if (d > 9) return IntStatus::NotInteger;
    if (v > (std::numeric_limits<std::uint64_t>::max() - d) / 10) overflow = true;
    else v = v * 10 + d;
  }
  constexpr auto kMax = static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max());
  if (overflow || v > kMax + (negative ? 1 : 0)) return IntStatus::TooLarge;
  if (negative && v != 0) {
    value = v == kMax + 1 ? std::numeric_limits<std::int64_t>::min() : -static_cast<std::int64_t>(v);
    return IntStatus::Negative;
  }
  value = static_cast<std::int64_t>(v);
  return IntStatus::Ok;
}

// The record almost every contact file is made of, "i j force": two ids of
// 1 to 18 digits, a finite non-negative force, nothing after it but
// separators or a comment. Parsed in one pass over the line, with no field
// list; false for any other line (a wall, more columns, a sign, anything
// odd), which the reader then takes through split_record and the checked
// parsers. For a line accepted here those give the same three values, so
// the fast path changes the speed and nothing else (test_text_fields.cpp).
struct SimpleRecord {
  std::int64_t i = 0, j = 0;
  double force = 0;
};

// Advances p over decimal digits and returns their value (the callers allow at
// most 18 digits, so it cannot overflow where it is used).
inline std::uint64_t scan_digits(const char*& p, const char* end) {
  std::uint64_t v = 0;
  while (p != end) {
    const auto d = static_cast<unsigned>(static_cast<unsigned char>(*p)) - unsigned{'0'};
    if (d > 9) break;
    v = v * 10 + d;
    ++p;
  }
  return v;
}

inline bool parse_simple_record(std::string_view line, SimpleRecord& record) {
  const char* p = line.data();
  const char* const end = p + line.size();
  const auto skip_separators = [&] {
    while (p != end && byte_class(*p) == 1) ++p;
  };
  // Digits up to a separator; nothing else.
  const auto id = [&](std::int64_t& value) {
    const char* start = p;
    const std::uint64_t v = scan_digits(p, end);
    if (p == start || p - start > 18 || p == end || byte_class(*p) != 1) return false;
    value = static_cast<std::int64_t>(v);
    return true;
  };
  skip_separators();
  if (!id(record.i)) return false;
  skip_separators();
  if (!id(record.j)) return false;
  skip_separators();
  double f = 0;
  const auto [ptr, ec] = fast_float::from_chars(p, end, f);
  if (ec != std::errc() || ptr == p || (ptr != end && byte_class(*ptr) == 0)) return false;
  if (!(f >= 0) || std::isinf(f)) return false;  // NaN, negative, infinite: the checked path words it
  p = ptr;
  skip_separators();
  if (p != end && *p != '#') return false;
  record.force = f;
  return true;
}

// A row of a table with named columns (a LAMMPS dump) in one pass, for the
// columns a reader uses: role[k] is kSkip (field k is only counted), kId (1
// to 18 digits) or kNumber (a finite number). True when the line has exactly
// role.size() fields and every used one parses so; then fields[k] is field k
// for the used columns, ints[k] its id and numbers[k] its value. False for
// anything else, which the reader then takes through split_record and its
// checked parsers: for a line accepted here they give the same values.
struct RowScan {
  static constexpr unsigned char kSkip = 0, kId = 1, kNumber = 2;
  std::vector<unsigned char> role;
  std::vector<std::string_view> fields;
  std::vector<std::int64_t> ints;
  std::vector<double> numbers;

  explicit RowScan(std::vector<unsigned char> roles)
      : role(std::move(roles)), fields(role.size()), ints(role.size(), 0), numbers(role.size(), 0) {}

  bool scan(std::string_view line) {
    const char* p = line.data();
    const char* const end = p + line.size();
    const std::size_t n = role.size();
    std::size_t k = 0;
    for (;;) {
      while (p != end && byte_class(*p) == 1) ++p;
      if (p == end || *p == '#') break;
      if (k == n) return false;  // too many fields
      const char* start = p;
      if (role[k] == kId) {
        const std::uint64_t v = scan_digits(p, end);
        if (p == start || p - start > 18 || (p != end && byte_class(*p) == 0)) return false;
        ints[k] = static_cast<std::int64_t>(v);
      } else if (role[k] == kNumber) {
        double v = 0;
        const auto [ptr, ec] = fast_float::from_chars(p, end, v);
        if (ec != std::errc() || ptr == p || (ptr != end && byte_class(*ptr) == 0) || !std::isfinite(v))
          return false;
        p = ptr;
        numbers[k] = v;
      } else {
        while (p != end && byte_class(*p) == 0) ++p;
      }
      fields[k] = std::string_view(start, static_cast<std::size_t>(p - start));
      ++k;
    }
    return k == n;
  }
};

}  // namespace forcenet::io::detail
