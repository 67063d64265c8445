// Small helpers shared by the text readers: line splitting and strict number
// parsing with messages fit for a one-line error.
#pragma once

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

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

inline std::string quote(std::string_view field) {
  constexpr std::size_t kMax = 40;
  std::string s(field.substr(0, kMax));
  if (field.size() > kMax) s += "...";
  return "'" + s + "'";
}

// A finite or non-finite double, or nullopt when the text is not a number.
// Subnormal values parse (from_chars calls them out of range); overflow does not.
inline std::optional<double> parse_double(std::string_view text) {
  const char* first = text.data();
  const char* last = first + text.size();
  if (first != last && *first == '+') ++first;  // from_chars rejects a leading '+'
  double value = 0;
  auto [ptr, ec] = std::from_chars(first, last, value);
  if (ptr != last) return std::nullopt;
  if (ec == std::errc::result_out_of_range) {
    std::string copy(first, last);
    value = std::strtod(copy.c_str(), nullptr);  // +-HUGE_VAL on overflow, tiny or 0 on underflow
  } else if (ec != std::errc()) {
    return std::nullopt;
  }
  return value;
}

enum class IntStatus { Ok, NotInteger, Negative, TooLarge };

inline IntStatus parse_non_negative(std::string_view text, std::int64_t& value) {
  const char* first = text.data();
  const char* last = first + text.size();
  if (first != last && *first == '+') ++first;
  auto [ptr, ec] = std::from_chars(first, last, value);
  if (ptr != last || first == last) return IntStatus::NotInteger;
  if (ec == std::errc::result_out_of_range) return IntStatus::TooLarge;
  if (ec != std::errc()) return IntStatus::NotInteger;
  if (value < 0) return IntStatus::Negative;
  return IntStatus::Ok;
}

}  // namespace forcenet::io::detail
