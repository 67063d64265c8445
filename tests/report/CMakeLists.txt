# repro-report end to end on synthetic ensemble tables with known answers.
if(TARGET repro-report)
  forcenet_add_test(test_repro_report SOURCES test_repro_report.cpp LIBS forcenet_report_lib)
  target_compile_definitions(test_repro_report PRIVATE REPRO_REPORT="$<TARGET_FILE:repro-report>")
  add_dependencies(test_repro_report repro-report)
endif()
