# repro-report: docs/reproduction.md from the ensemble tables (docs/ensembles.md).
# The report logic is a small static library so the tests can link it too.
add_library(forcenet_report_lib STATIC tables.cpp findings.cpp report.cpp sensitivity.cpp lammps_protocol.cpp)
target_include_directories(forcenet_report_lib PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(forcenet_report_lib PUBLIC forcenet::ensemble forcenet::topology forcenet::io forcenet::figures)
forcenet_set_warnings(forcenet_report_lib)

add_executable(repro-report main.cpp)
target_link_libraries(repro-report PRIVATE forcenet_report_lib CLI11::CLI11)
forcenet_set_warnings(repro-report)
install(TARGETS repro-report RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")

# lammps-protocol: the forcenet ends of a LAMMPS run of the paper's protocol
# (apps/report/lammps-protocol/README.md): the start and converted law out,
# the per-stage dumps in, measured as compress-demo measures its stages.
if(TARGET forcenet_dem)
  add_executable(lammps-protocol lammps-protocol/lammps_protocol_tool.cpp)
  target_link_libraries(lammps-protocol PRIVATE forcenet::dem forcenet::ensemble forcenet::io forcenet::topology CLI11::CLI11)
  forcenet_set_warnings(lammps-protocol)
endif()
