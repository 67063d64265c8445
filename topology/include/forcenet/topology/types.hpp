// Every number type of the topology library, named once.
#pragma once

#include <cstdint>

namespace forcenet {

using Force = double;                 // a contact force, and every filtration value
using Coord = double;                 // a position or radius component
using ParticleIndex = std::uint32_t;  // dense particle index 0..N-1 inside a network
using ParticleId = std::int64_t;      // a particle's id as the input named it (any non-negative integer)

}  // namespace forcenet
