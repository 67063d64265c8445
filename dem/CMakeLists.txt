add_library(forcenet_dem
  src/units.cpp
  src/contact_model.cpp
  src/simulation.cpp
  src/dispatch.cpp
  src/dispatch_linear_2d.cpp
  src/dispatch_linear_3d.cpp
  src/dispatch_hertz_2d.cpp
  src/dispatch_hertz_3d.cpp
  src/neighbour_list.cpp
  src/walls.cpp
  src/startup_checks.cpp
  src/snapshot.cpp
  src/checkpoint.cpp
  src/packing.cpp
  src/protocol.cpp
  src/run_setup.cpp)
add_library(forcenet::dem ALIAS forcenet_dem)
set_target_properties(forcenet_dem PROPERTIES EXPORT_NAME dem OUTPUT_NAME forcenet_dem)
target_include_directories(forcenet_dem PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(forcenet_dem PUBLIC cxx_std_20)
target_link_libraries(forcenet_dem PUBLIC forcenet::topology Eigen3::Eigen)
include(ForcenetWarnings)
forcenet_set_warnings(forcenet_dem)
