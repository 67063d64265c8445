forcenet_add_test(test_topology_known
  SOURCES test_known_networks.cpp test_measures.cpp)
forcenet_add_test(test_topology_brute_force
  SOURCES test_brute_force.cpp LABELS property)
forcenet_add_test(test_native_vs_gudhi SOURCES test_native_vs_gudhi.cpp LABELS property)
forcenet_add_test(test_skeleton SOURCES test_skeleton.cpp LABELS property)
forcenet_add_test(test_network_stats SOURCES test_network_stats.cpp test_repeated_contacts.cpp test_shape_conventions.cpp
  LIBS Boost::boost)
forcenet_add_test(test_topology_distance SOURCES test_distance.cpp test_representatives.cpp)
