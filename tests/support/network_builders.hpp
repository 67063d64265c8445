// Small hand-built networks with known topology, and helpers to compare diagrams.
#pragma once

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <tuple>
#include <vector>

#include "forcenet/topology/contact_network.hpp"
#include "forcenet/topology/diagram.hpp"
#include "forcenet/topology/filtration.hpp"
#include "forcenet/topology/persistence.hpp"

namespace forcenet::testing {

// Contacts given by original ids; particles are created in order of appearance.
inline topology::ContactNetwork network_of(std::initializer_list<std::tuple<ParticleId, ParticleId, Force>> contacts,
                                           int dim = 2) {
  topology::ContactNetwork net(dim);
  for (const auto& [a, b, f] : contacts) {
    const auto i = net.particle(a);  // sequenced: particles are numbered in order of appearance
    const auto j = net.particle(b);
    net.add_contact(i, j, f);
  }
  return net;
}

inline topology::FiltrationOptions raw_options(int max_hom = -1, int dim = 0) {
  topology::FiltrationOptions o;
  o.normalize = topology::Normalization::None;
  o.rattlers = topology::RattlerPolicy::Keep;
  o.max_hom = max_hom;
  o.dim = dim;
  return o;
}

inline topology::PersistenceResult persistence_of(const topology::ContactNetwork& net,
                                                  const topology::FiltrationOptions& options,
                                                  std::string_view backend = "gudhi") {
  return topology::compute_persistence(net, options, *topology::make_backend(backend));
}

// Multiset equality of two diagrams, values within a relative tolerance.
inline bool same_diagram(const topology::Diagram& a, const topology::Diagram& b, double rel_tol = 1e-12) {
  auto close = [&](double x, double y) { return std::abs(x - y) <= rel_tol * std::max({1e-300, std::abs(x), std::abs(y)}); };
  if (a.pairs.size() != b.pairs.size() || a.essential.size() != b.essential.size()) return false;
  auto pa = a.pairs, pb = b.pairs;
  auto order = [](const topology::PersistencePair& x, const topology::PersistencePair& y) {
    return x.birth != y.birth ? x.birth > y.birth : x.death > y.death;
  };
  std::sort(pa.begin(), pa.end(), order);
  std::sort(pb.begin(), pb.end(), order);
  for (std::size_t k = 0; k < pa.size(); ++k)
    if (!close(pa[k].birth, pb[k].birth) || !close(pa[k].death, pb[k].death)) return false;
  auto ea = a.essential, eb = b.essential;
  std::sort(ea.begin(), ea.end());
  std::sort(eb.begin(), eb.end());
  for (std::size_t k = 0; k < ea.size(); ++k)
    if (!close(ea[k], eb[k])) return false;
  return true;
}

}  // namespace forcenet::testing
