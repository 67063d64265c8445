// MercuryDPM .fstat text shared by the tests of its reader and of pd-tool's
// reader options, laid out as MercuryDPM writes it (three '#' header lines,
// then one line per interaction: t i j contact-point overlap
// tangential-overlap fn |ft| normal tangential-direction).
#pragma once

#include <string>

namespace forcenet::testing {

// Time block t=0.5: a triangle of disks 0 1 2, each pair listed twice as
// MercuryDPM writes it; 1-2 is opening (fn < 0); 0-3 is a liquid bridge
// (overlap < 0, and fn < 0 too).
inline const std::string kFstatOpeningTriangle =
    "# 0.5 1\n# 0 0 0 4 4 0\n# 0.5 0.5 0 0 0 0\n"
    "0.5 0 1 1.5 1 0 0.01 0 3 4 1 0 0 0 1 0\n"
    "0.5 1 0 1.5 1 0 0.01 0 3 4 -1 0 0 0 -1 0\n"
    "0.5 1 2 2 1.5 0 0.002 0 -0.6 0.8 0 1 0 1 0 0\n"
    "0.5 2 1 2 1.5 0 0.002 0 -0.6 0.8 0 -1 0 -1 0 0\n"
    "0.5 0 2 1.5 1.5 0 0.01 0 2 0 0 1 0 0 0 0\n"
    "0.5 2 0 1.5 1.5 0 0.01 0 2 0 0 -1 0 0 0 0\n"
    "0.5 0 3 1 0.5 0 -0.001 0 -0.02 0 0 -1 0 0 0 0\n"
    "0.5 3 0 1 0.5 0 -0.001 0 -0.02 0 0 1 0 0 0 0\n";

}  // namespace forcenet::testing
