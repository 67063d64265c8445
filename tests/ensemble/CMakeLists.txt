# forcenet::ensemble (aggregation rules, per-snapshot measures) and the
# ensemble mode of compress-demo end to end.
forcenet_add_test(ensemble_tests SOURCES test_ensemble.cpp LIBS forcenet::ensemble)

if(TARGET compress-demo)
  # mpirun for the MPI identity test (as root it needs --allow-run-as-root).
  find_program(FORCENET_MPIRUN NAMES mpirun mpiexec)
  set(_mpirun "")
  if(FORCENET_WITH_MPI AND FORCENET_MPIRUN AND EXISTS "${FORCENET_MPIRUN}")
    set(_mpirun "${FORCENET_MPIRUN}")
  elseif(NOT FORCENET_WITH_MPI)
    forcenet_test_dep_missing("MPI (FORCENET_WITH_MPI is OFF; Debian packages libopenmpi-dev openmpi-bin)"
                              "EnsembleCli.SerialJobsAndMpirunGiveIdenticalTables would leave out its mpirun leg")
  else()
    forcenet_test_dep_missing("the program mpirun/mpiexec (FORCENET_MPIRUN=${FORCENET_MPIRUN}), Debian package openmpi-bin,"
                              "EnsembleCli.SerialJobsAndMpirunGiveIdenticalTables would leave out its mpirun leg")
  endif()
  if(FORCENET_REQUIRE_TEST_DEPS)
    set(_require 1)
  else()
    set(_require 0)
  endif()
  forcenet_add_test(ensemble_cli_tests SOURCES test_ensemble_cli.cpp LIBS forcenet::ensemble LABELS ensemble)
  target_compile_definitions(ensemble_cli_tests PRIVATE
    COMPRESS_DEMO="$<TARGET_FILE:compress-demo>"
    FORCENET_MPIRUN="${_mpirun}"
    FORCENET_REQUIRE_TEST_DEPS=${_require})
  add_dependencies(ensemble_cli_tests compress-demo)
  # run.txt's build lines; the test reads the id compress-demo was built with.
  forcenet_add_test(run_build_tests SOURCES test_run_build.cpp)
  target_compile_definitions(run_build_tests PRIVATE COMPRESS_DEMO="$<TARGET_FILE:compress-demo>"
                                                     FORCENET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(run_build_tests PRIVATE "${PROJECT_BINARY_DIR}/apps/compress-demo/generated")
  add_dependencies(run_build_tests compress-demo)
endif()

# scripts/long-runs.sh's bank step copies a realization again when any of its
# banked files changes (a later --refine-only), not only its measures.
add_test(NAME LongRuns.BankCopiesARealizationAgainWhenAFileChanges
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/long_runs_bank.sh" "${PROJECT_SOURCE_DIR}"
                 "${CMAKE_CURRENT_BINARY_DIR}/long-runs-bank")
set_tests_properties(LongRuns.BankCopiesARealizationAgainWhenAFileChanges PROPERTIES LABELS unit TIMEOUT 120)

# Layering: nothing under topology/ includes forcenet/io/ or forcenet/dem/
# (checked on the sources when the test runs, so a new include fails it), and
# the check itself fails on a fixture tree that does.
add_test(NAME topology_layering
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.cmake)
add_test(NAME topology_layering_detects_violation
         COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/layering-violation -DMIN_FILES=1
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.cmake)
set_tests_properties(topology_layering topology_layering_detects_violation PROPERTIES LABELS unit)
set_tests_properties(topology_layering_detects_violation PROPERTIES
                     PASS_REGULAR_EXPRESSION "topology/src/violation.cpp:2: topology includes forcenet/io/")
# ... and forcenet::topology links neither library.
foreach(_prop LINK_LIBRARIES INTERFACE_LINK_LIBRARIES)
  get_target_property(_libs forcenet_topology ${_prop})
  if(_libs AND _libs MATCHES "forcenet(_|::)(io|dem|ensemble)")
    message(FATAL_ERROR "forcenet_topology ${_prop} names ${CMAKE_MATCH_0}: topology must not link io or dem")
  endif()
endforeach()
