# forcenet::ensemble (aggregation rules, per-snapshot measures) and the
# ensemble mode of compress-demo end to end.
forcenet_add_test(ensemble_tests SOURCES test_ensemble.cpp LIBS forcenet::ensemble)

if(TARGET compress-demo)
  # mpirun for the MPI identity test (as root it needs --allow-run-as-root).
  find_program(FORCENET_MPIRUN NAMES mpirun mpiexec)
  set(_mpirun "")
  if(FORCENET_WITH_MPI AND FORCENET_MPIRUN)
    set(_mpirun "${FORCENET_MPIRUN}")
  endif()
  forcenet_add_test(ensemble_cli_tests SOURCES test_ensemble_cli.cpp LABELS ensemble)
  target_compile_definitions(ensemble_cli_tests PRIVATE
    COMPRESS_DEMO="$<TARGET_FILE:compress-demo>"
    FORCENET_MPIRUN="${_mpirun}")
  add_dependencies(ensemble_cli_tests compress-demo)
endif()
