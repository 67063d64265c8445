// Small formatting helpers of the report: fixed digits, "value ± se", and
// missing values as an em dash, so the markdown never shows "nan".
#pragma once

#include <cmath>
#include <cstdio>
#include <string>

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

}  // namespace forcenet::report
