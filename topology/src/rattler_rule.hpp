// The filtration's rattler rule as a mask (internal to topology/src), for the
// statistics that need the kept set the filtered graph does not return: with
// RattlerPolicy::Remove a particle with fewer than 2 contacts, wall contacts
// counting, is dropped, decided once on the input network. `removed` is the
// count the filtration reported; a different count is an internal error, so
// the two can never drift apart.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "forcenet/error.hpp"
#include "forcenet/topology/contact_network.hpp"
#include "forcenet/topology/filtration.hpp"

namespace forcenet::topology::detail {

inline std::vector<unsigned char> rattler_keep(const ContactNetwork& network, RattlerPolicy policy, std::size_t removed,
                                               const char* who) {
  std::vector<unsigned char> keep(network.particle_count(), 1);
  std::size_t dropped = 0;
  if (policy == RattlerPolicy::Remove) {
    const auto degree = network.degrees(/*count_walls=*/true);
    for (std::size_t p = 0; p < degree.size(); ++p)
      if (degree[p] < 2) {
        keep[p] = 0;
        ++dropped;
      }
  }
  if (dropped != removed)
    throw Error(std::string("internal error: ") + who + " and the filtration disagree on the rattlers");
  return keep;
}

}  // namespace forcenet::topology::detail
