# Numerical stress tests (issue 6). test_stress and test_stress_limits run in
# CI (seconds); test_stress_long holds the 10^6-sized cases, label `long`,
# which the ci and asan test presets exclude:
#   ctest --test-dir build/ci -L long
forcenet_add_test(test_stress SOURCES test_stress_numeric.cpp LABELS stress)
forcenet_add_test(test_stress_limits SOURCES test_stress_limits.cpp LABELS stress)
# The limits test looks at the native backend's key type (an internal header).
target_include_directories(test_stress_limits PRIVATE "${PROJECT_SOURCE_DIR}/topology/src")
forcenet_add_test(test_stress_long SOURCES test_stress_long.cpp LABELS long)

if(FORCENET_BUILD_APPS)
  forcenet_add_test(test_kill_during_write SOURCES test_kill_during_write.cpp LABELS stress)
  target_compile_definitions(test_kill_during_write PRIVATE PD_TOOL="$<TARGET_FILE:pd-tool>")
  add_dependencies(test_kill_during_write pd-tool)
endif()

# The same for the other writers: pd-tool diagrams (JSON, CSV) and vtk, and
# compress-demo's snapshots, stages.csv and checkpoint (when the DEM is built).
if(FORCENET_BUILD_APPS)
  forcenet_add_test(test_kill_during_write_outputs SOURCES test_kill_during_write_outputs.cpp LABELS stress)
  target_compile_definitions(test_kill_during_write_outputs PRIVATE PD_TOOL="$<TARGET_FILE:pd-tool>")
  add_dependencies(test_kill_during_write_outputs pd-tool)
  if(TARGET compress-demo)
    target_compile_definitions(test_kill_during_write_outputs PRIVATE COMPRESS_DEMO="$<TARGET_FILE:compress-demo>")
    add_dependencies(test_kill_during_write_outputs compress-demo)
    # The LD_PRELOAD shim that kills compress-demo at an exact point of a write.
    enable_language(C)
    add_library(kill_on_write MODULE kill_on_write.c)
    target_link_libraries(kill_on_write PRIVATE ${CMAKE_DL_LIBS})
    target_compile_definitions(test_kill_during_write_outputs PRIVATE KILL_SHIM="$<TARGET_FILE:kill_on_write>")
    add_dependencies(test_kill_during_write_outputs kill_on_write)
  endif()
endif()

forcenet_add_test(test_resources SOURCES test_resources.cpp LABELS stress)
if(FORCENET_BUILD_APPS)
  target_compile_definitions(test_resources PRIVATE PD_TOOL="$<TARGET_FILE:pd-tool>")
  add_dependencies(test_resources pd-tool)
endif()

# Inputs the fuzzers found (fuzz/regressions/), each refused with a clean error.
forcenet_add_test(test_fuzz_regressions SOURCES test_fuzz_regressions.cpp LABELS stress)

# Durable writes and full disks (issue 12, items 1 and 4), through the
# LD_PRELOAD shim io_shim.c: the order write, fsync, close, rename, fsync(dir)
# of every output, and ENOSPC on a named output for pd-tool and compress-demo.
if(FORCENET_BUILD_APPS)
  enable_language(C)
  add_library(io_shim MODULE io_shim.c)
  target_link_libraries(io_shim PRIVATE ${CMAKE_DL_LIBS} Threads::Threads)
  forcenet_add_test(test_durable_writes SOURCES test_durable_writes.cpp LABELS stress)
  target_compile_definitions(test_durable_writes PRIVATE PD_TOOL="$<TARGET_FILE:pd-tool>"
                                                         IO_SHIM="$<TARGET_FILE:io_shim>")
  add_dependencies(test_durable_writes pd-tool io_shim)
  if(TARGET compress-demo)
    target_compile_definitions(test_durable_writes PRIVATE COMPRESS_DEMO="$<TARGET_FILE:compress-demo>")
    add_dependencies(test_durable_writes compress-demo)
  endif()
endif()

# Soak (issue 12, item 3): pd-tool series over a 10^4-snapshot dump and batch
# over 10^4 files, peak RSS against 10^2, results against one run per input.
if(FORCENET_BUILD_APPS)
  forcenet_add_test(test_soak SOURCES test_soak.cpp LABELS long)
  target_compile_definitions(test_soak PRIVATE PD_TOOL="$<TARGET_FILE:pd-tool>")
  add_dependencies(test_soak pd-tool)
endif()
