# forcenet::core: the little every forcenet library shares, headers only —
# the exception types (forcenet/error.hpp), which topology, io and dem throw,
# and the version (forcenet/version.hpp, generated from project(VERSION), the
# one place the version is written).
configure_file(version.hpp.in "${CMAKE_CURRENT_BINARY_DIR}/include/forcenet/version.hpp" @ONLY)
add_library(forcenet_core INTERFACE)
add_library(forcenet::core ALIAS forcenet_core)
set_target_properties(forcenet_core PROPERTIES EXPORT_NAME core)
target_include_directories(forcenet_core INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(forcenet_core INTERFACE cxx_std_20)
