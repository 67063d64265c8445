# The layer above the libraries that pd-tool, compress-demo and the Python
# module share: threshold specs, the named options and their defaults, the
# table schemas, and (with the DEM) the stage writer. A static library used
# inside this build only; nothing installs it.
add_library(forcenet_frontend STATIC src/thresholds.cpp src/options.cpp src/tables.cpp)
add_library(forcenet::frontend ALIAS forcenet_frontend)
target_include_directories(forcenet_frontend PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_link_libraries(forcenet_frontend PUBLIC forcenet::io forcenet::topology)
if(TARGET forcenet_dem)
  target_sources(forcenet_frontend PRIVATE src/stage_writer.cpp)
  target_link_libraries(forcenet_frontend PUBLIC forcenet::dem)
endif()
forcenet_set_warnings(forcenet_frontend)
