// Builds a 4-cycle through the installed headers and libraries and prints its Betti numbers.
#include <iostream>

#include "forcenet/topology/measures.hpp"
#include "forcenet/topology/persistence.hpp"

int main() {
  namespace ft = forcenet::topology;
  ft::ContactNetwork net(2);
  for (int k = 0; k < 4; ++k) net.add_particle(k);
  for (unsigned k = 0; k < 4; ++k) net.add_contact(k, (k + 1) % 4, 1.0 + k);
  const auto backend = ft::make_backend(ft::default_backend_name());
  const auto r = ft::compute_persistence(net, {}, *backend);
  std::cout << "B0=" << ft::betti_number(r.diagram(0), 0.0) << " B1=" << ft::betti_number(r.diagram(1), 0.0) << "\n";
  return (ft::betti_number(r.diagram(0), 0.0) == 1 && ft::betti_number(r.diagram(1), 0.0) == 1) ? 0 : 1;
}
