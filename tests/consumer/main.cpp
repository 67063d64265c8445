// Builds a 4-cycle through the installed headers and libraries, prints its
// Betti numbers, and aggregates it as a one-snapshot ensemble
// (forcenet::ensemble), all through find_package(forcenet).
#include <cstring>
#include <iostream>
#include <vector>

#include "forcenet/ensemble/ensemble.hpp"
#include "forcenet/topology/measures.hpp"
#include "forcenet/topology/persistence.hpp"
#include "forcenet/version.hpp"

int main() {
  namespace ft = forcenet::topology;
  namespace fe = forcenet::ensemble;
  ft::ContactNetwork net(2);
  for (int k = 0; k < 4; ++k) net.add_particle(k);
  for (unsigned k = 0; k < 4; ++k) net.add_contact(k, (k + 1) % 4, 1.0 + k);
  const auto backend = ft::make_backend(ft::default_backend_name());
  const auto r = ft::compute_persistence(net, {}, *backend);
  const std::size_t b0 = ft::betti_number(r.diagram(0), 0.0), b1 = ft::betti_number(r.diagram(1), 0.0);
  std::cout << "B0=" << b0 << " B1=" << b1 << "\n";

  std::vector<fe::SnapshotMeasures> measures{fe::measure_snapshot(net)};
  measures[0].realization = 1;
  measures[0].stage = 1;
  measures[0].rho = 0.5;
  const auto tables = fe::ensemble_tables(fe::aggregate_ensemble(measures));
  (void)tables;
  std::cout << "ensemble: Z=" << measures[0].z << " B1(F_th=0)=" << measures[0].betti0[1] << "\n";
  std::cout << "version " << forcenet::kVersion << " (package " << PACKAGE_VERSION_SEEN << ")\n";
  if (std::strcmp(forcenet::kVersion, PACKAGE_VERSION_SEEN) != 0) return 1;
  return (b0 == 1 && b1 == 1 && measures[0].betti0[1] == 1 && measures[0].z == 2.0) ? 0 : 1;
}
