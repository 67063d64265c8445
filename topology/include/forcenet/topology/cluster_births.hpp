// The H0 class each contact belongs to: for colouring a network by the
// cluster it is part of (the VTK writer's cluster_birth array).
#pragma once

#include <vector>

#include "forcenet/topology/contact_network.hpp"
#include "forcenet/topology/filtration.hpp"
#include "forcenet/topology/types.hpp"

namespace forcenet::topology {

// For every contact c of the network (in network order): let f be its force in
// the filtration's units (normalised as the options say). At thresholds t just
// below f, c is in K(t); it lies in one connected component there, and by the
// elder rule that component's H0 class is the one with the largest birth,
// which is the largest force among the component's contacts (all of force >= f).
// That birth is the value, so it is >= f and is the birth of a point of the H0
// diagram (finite or essential). Contacts outside the filtration (removed with
// a rattler, or of force 0) get -1.
std::vector<Force> contact_cluster_births(const ContactNetwork& network, const FiltrationOptions& options);

}  // namespace forcenet::topology
