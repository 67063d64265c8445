#include "forcenet/topology/diagram.hpp"

#include <algorithm>
#include <functional>

namespace forcenet::topology {

void Diagram::canonicalize() {
  std::sort(pairs.begin(), pairs.end(), [](const PersistencePair& a, const PersistencePair& b) {
    if (a.birth != b.birth) return a.birth > b.birth;
    return a.death > b.death;
  });
  std::sort(essential.begin(), essential.end(), std::greater<>());
}

}  // namespace forcenet::topology
