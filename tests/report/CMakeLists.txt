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
# The numbers typed in README.md and docs/*.md about the ensembles, against
# docs/data (claims.txt, check_claims.py): every claim holds, and each one
# fails when its number is changed (so none is vacuous). Plain Python 3.
find_package(Python3 QUIET COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME DocsClaims.MatchDocsData
           COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/check_claims.py" "${PROJECT_SOURCE_DIR}")
  add_test(NAME DocsClaims.EveryClaimBreaksWithItsNumber
           COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/check_claims.py" "${PROJECT_SOURCE_DIR}" --mutate)
  # check_claims.py --update (typing the numbers anew after a rerun) on a made-up page.
  add_test(NAME DocsClaims.UpdateTypesTheDataAnew
           COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/test_check_claims.py")
  set_tests_properties(DocsClaims.MatchDocsData DocsClaims.EveryClaimBreaksWithItsNumber
                       DocsClaims.UpdateTypesTheDataAnew PROPERTIES LABELS unit TIMEOUT 120)
else()
  message(STATUS "forcenet: DocsClaims tests skipped (no Python 3 interpreter)")
endif()
