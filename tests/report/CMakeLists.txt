# repro-report end to end on synthetic ensemble tables with known answers.
if(TARGET repro-report)
  forcenet_add_test(test_repro_report SOURCES test_repro_report.cpp LIBS forcenet_report_lib)
  target_compile_definitions(test_repro_report PRIVATE REPRO_REPORT="$<TARGET_FILE:repro-report>")
  add_dependencies(test_repro_report repro-report)
  # docs/reproduction.md against what its own command makes of docs/data (gnuplot draws the figures).
  forcenet_add_test(test_committed_page SOURCES test_committed_page.cpp)
  target_compile_definitions(test_committed_page PRIVATE REPRO_REPORT="$<TARGET_FILE:repro-report>")
  add_dependencies(test_committed_page repro-report)
endif()
