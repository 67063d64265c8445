// How the DEM's validation messages print numbers (internal to dem/src).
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

}  // namespace forcenet::dem::detail
