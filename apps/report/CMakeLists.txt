# repro-report: docs/reproduction.md from the ensemble tables (docs/ensembles.md).
# The report logic is a small static library so the tests can link it too.
add_library(forcenet_report_lib STATIC tables.cpp findings.cpp report.cpp sensitivity.cpp)
target_include_directories(forcenet_report_lib PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(forcenet_report_lib PUBLIC forcenet::topology forcenet::io forcenet::figures)
forcenet_set_warnings(forcenet_report_lib)

add_executable(repro-report main.cpp)
target_link_libraries(repro-report PRIVATE forcenet_report_lib CLI11::CLI11)
forcenet_set_warnings(repro-report)
install(TARGETS repro-report RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
