# Every dependency comes from a Debian package (scripts/install-deps.sh installs
# them); nothing is downloaded at configure or build time.

find_package(Threads REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(TBB REQUIRED)

# GUDHI is header-only and Debian ships no CMake package for it: locate the
# headers and wrap them in an interface target. It is a private, build-only
# dependency of forcenet::topology (no public header includes GUDHI).
find_path(FORCENET_GUDHI_INCLUDE_DIR gudhi/Simplex_tree.h
          HINTS /usr/include /usr/local/include
          DOC "Directory that contains gudhi/Simplex_tree.h")
if(NOT FORCENET_GUDHI_INCLUDE_DIR)
  message(FATAL_ERROR "GUDHI headers not found (gudhi/Simplex_tree.h). "
                      "Run scripts/install-deps.sh or install the Debian package libgudhi-dev.")
endif()
add_library(forcenet_gudhi INTERFACE)
add_library(forcenet::gudhi ALIAS forcenet_gudhi)
target_include_directories(forcenet_gudhi SYSTEM INTERFACE "${FORCENET_GUDHI_INCLUDE_DIR}")
target_link_libraries(forcenet_gudhi INTERFACE Boost::boost)
