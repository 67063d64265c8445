add_library(forcenet_topology
  src/cluster_births.cpp
  src/contact_network.cpp
  src/diagram.cpp
  src/distance.cpp
  src/filtration.cpp
  src/gudhi_backend.cpp
  src/measures.cpp
  src/network_stats.cpp
  src/native_backend.cpp
  src/persistence.cpp
  src/representatives.cpp
  src/resources.cpp
  src/shape_conventions.cpp)
add_library(forcenet::topology ALIAS forcenet_topology)
set_target_properties(forcenet_topology PROPERTIES EXPORT_NAME topology OUTPUT_NAME forcenet_topology)
target_include_directories(forcenet_topology PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(forcenet_topology PUBLIC cxx_std_20)
# GUDHI is used only inside the library's sources.
target_link_libraries(forcenet_topology PRIVATE $<BUILD_INTERFACE:forcenet::gudhi>)
# The exception types (forcenet/error.hpp), shared with io and dem.
target_link_libraries(forcenet_topology PUBLIC forcenet::core)
# TBB for distance matrices.
target_link_libraries(forcenet_topology PRIVATE TBB::tbb)
include(ForcenetWarnings)
forcenet_set_warnings(forcenet_topology)

# topology/ includes nothing from io/ or dem/ and links neither: the ensemble
# tables, which need io, are a library of their own (ensemble/). The ctest
# topology_layering (tests/ensemble) checks both.
