// How the DEM's validation messages print numbers, walls and points
// (internal to dem/src).
#pragma once

#include <cstdio>
#include <string>

#include "forcenet/dem/types.hpp"

namespace forcenet::dem::detail {

// A parameter value in an error message: 6 significant digits.
inline std::string number(Real v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// Wall w as SimulationOptions::walls numbers it (bit 2*axis lower, 2*axis+1 upper).
inline const char* wall_name(int w) {
  static const char* const names[6] = {"x-", "x+", "y-", "y+", "z-", "z+"};
  return names[w];
}

template <int D>
std::string point(const Vec<D>& x) {
  std::string s = "(";
  for (int a = 0; a < D; ++a) s += (a ? ", " : "") + number(x[a]);
  return s + ")";
}

}  // namespace forcenet::dem::detail
