# zlib reads gzip-compressed inputs (Debian: zlib1g-dev).
find_package(ZLIB REQUIRED)
# fast_float parses the readers' numbers (Debian: libfast-float-dev, header
# only). It is required: a silent fallback to std::from_chars would halve the
# readers' speed with nothing to show for it but the timings.
find_package(FastFloat 3 CONFIG QUIET)
if(NOT FastFloat_FOUND)
  message(FATAL_ERROR "forcenet's readers need fast_float 3 or later (Debian: apt-get install libfast-float-dev)")
endif()
add_library(forcenet_io
  src/atomic_file.cpp
  src/contact_file.cpp
  src/csv_table.cpp
  src/diagram_file.cpp
  src/diagram_json.cpp
  src/input_file.cpp
  src/lammps_dump.cpp
  src/lammps_dump_reader.cpp
  src/mercury_fstat.cpp
  src/snapshot_sources.cpp
  src/vtk.cpp)
add_library(forcenet::io ALIAS forcenet_io)
set_target_properties(forcenet_io PROPERTIES EXPORT_NAME io OUTPUT_NAME forcenet_io)
target_include_directories(forcenet_io PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(forcenet_io PUBLIC forcenet::topology
                                  PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> $<BUILD_INTERFACE:FastFloat::fast_float> ZLIB::ZLIB)
forcenet_set_warnings(forcenet_io)
