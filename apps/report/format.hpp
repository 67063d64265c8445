// Small formatting helpers of the report: fixed digits, "value ± se", and
// missing values as an em dash, so the markdown never shows "nan".
#pragma once

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace forcenet::report {

inline std::string fixed(double x, int digits) {
  if (!std::isfinite(x)) return "—";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, x);
  std::string s = buf;
  if (s.find_first_not_of("-0.") == std::string::npos && s[0] == '-') s.erase(0, 1);  // no "-0.000"
  return s;
}

inline std::string general(double x, int digits = 4) {
  if (!std::isfinite(x)) return "—";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, x);
  return buf;
}

inline std::string pm(double x, double se, int digits) {
  if (!std::isfinite(x)) return "—";
  if (!std::isfinite(se)) return fixed(x, digits);
  return fixed(x, digits) + " ± " + fixed(se, digits);
}

inline std::string integer(double x) {
  if (!std::isfinite(x)) return "—";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.0f", x);
  return buf;
}

// The items with `sep` between them, each between `quote` marks (none by default).
inline std::string join(const std::vector<std::string>& items, const std::string& sep = ", ",
                        const std::string& quote = "") {
  std::string out;
  for (std::size_t k = 0; k < items.size(); ++k) out += (k ? sep : std::string()) + quote + items[k] + quote;
  return out;
}

}  // namespace forcenet::report
