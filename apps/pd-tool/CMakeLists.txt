add_executable(pd-tool
  main.cpp
  huge_new.cpp
  common.cpp
  cmd_betti.cpp
  cmd_diagrams.cpp
  cmd_stats.cpp
  cmd_summary.cpp
  cmd_batch.cpp
  cmd_series.cpp
  cmd_vtk.cpp
  cmd_distance.cpp
  cmd_locate.cpp
  cmd_track.cpp)
target_link_libraries(pd-tool PRIVATE forcenet::frontend forcenet::io forcenet::topology CLI11::CLI11 nlohmann_json::nlohmann_json TBB::tbb)
forcenet_set_warnings(pd-tool)
# CLI11 is header-only and takes ~7 s to compile in each of pd-tool's twelve
# files (common.hpp includes it): compile it once.
if(FORCENET_PRECOMPILED_HEADERS)
  target_precompile_headers(pd-tool PRIVATE <CLI/CLI.hpp>)
endif()
install(TARGETS pd-tool RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
