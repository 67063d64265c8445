# Ensemble measures, their aggregation and their tables (docs/ensembles.md).
# Above both forcenet::topology (the measures of one network) and
# forcenet::io (the tables are io::CsvTable, written atomically), so that
# topology depends on no file format.
add_library(forcenet_ensemble src/ensemble.cpp src/measures_file.cpp)
add_library(forcenet::ensemble ALIAS forcenet_ensemble)
set_target_properties(forcenet_ensemble PROPERTIES EXPORT_NAME ensemble OUTPUT_NAME forcenet_ensemble)
target_include_directories(forcenet_ensemble PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(forcenet_ensemble PUBLIC cxx_std_20)
target_link_libraries(forcenet_ensemble PUBLIC forcenet::topology forcenet::io
                                         PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
include(ForcenetWarnings)
forcenet_set_warnings(forcenet_ensemble)
