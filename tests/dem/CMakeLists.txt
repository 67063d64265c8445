forcenet_add_test(dem_tests
  SOURCES test_units.cpp test_collision.cpp test_contacts.cpp test_protocol.cpp test_sensitivity.cpp test_checkpoint.cpp
          test_readings.cpp
  LIBS forcenet::dem)

# The contact laws as types, and a law defined in the test alone, through the
# library's contact kernel (dem/src headers).
forcenet_add_test(dem_law_tests SOURCES test_contact_laws.cpp LIBS forcenet::dem)
target_include_directories(dem_law_tests PRIVATE ${PROJECT_SOURCE_DIR}/dem/src)
# The same test law through a whole Simulation (the LawDispatch hook of
# dem/src/dispatch_select.hpp compiles the stepping loops for it here).
forcenet_add_test(dem_law_simulation_tests SOURCES test_law_simulation.cpp LIBS forcenet::dem)
target_include_directories(dem_law_simulation_tests PRIVATE ${PROJECT_SOURCE_DIR}/dem/src)
# Under AddressSanitizer the stepping loops compiled here (and the kernel's,
# below) take the flags of the library's dispatch_2d/3d.cpp
# (dem/CMakeLists.txt: no use-after-scope, no UBSan pointer checks): with
# use-after-scope this file alone took 158 s of CPU to compile under ASan,
# 81 s without (docs/reliability.md, "Sanitizers in CI").
set(_forcenet_baseline_goldens "")
if(FORCENET_DEM_LOOP_ASAN_FLAGS)
  set(_forcenet_baseline_goldens --gtest_filter=DemGolden.HertzVerlet2D)
  set_source_files_properties(test_law_simulation.cpp test_pair_kernel.cpp
                              PROPERTIES COMPILE_OPTIONS "${FORCENET_DEM_LOOP_ASAN_FLAGS}")
endif()

# The pair loop's block kernel (dem/src/pair_kernel.hpp) gives the bits of the
# scalar kernel, compiled with the library's kernel flags (dem/CMakeLists.txt).
forcenet_add_test(dem_kernel_tests SOURCES test_pair_kernel.cpp LIBS forcenet::dem)
target_include_directories(dem_kernel_tests PRIVATE ${PROJECT_SOURCE_DIR}/dem/src)
# (-O3 as the library, after forcenet_add_test's -O1: the vectoriser runs at -O3 only.)
target_compile_options(dem_kernel_tests PRIVATE $<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>:${FORCENET_DEM_KERNEL_FLAGS}>
                       $<$<CONFIG:Release>:-O3>)

# Input validation: randomized parameter sets (thousands, fixed seeds), the
# messages, the preset time steps against the stability bound.
forcenet_add_test(dem_validation_tests SOURCES test_dem_validation.cpp LIBS forcenet::dem)

# SimulationOptions::threads: 2 and 3 threads give the bits of one.
forcenet_add_test(dem_thread_tests SOURCES test_threads.cpp LIBS forcenet::dem)
# The threaded step on dense packings: 2, 3 and 4 threads, rows and random
# numbering, uneven run() calls (dem/src/threaded_step.hpp).
forcenet_add_test(dem_thread_range_tests SOURCES test_threads_ranges.cpp LIBS forcenet::dem)

# Trajectories recorded with the binaries the golden README names (tests/data/dem-golden), byte for byte.
forcenet_add_test(dem_golden_tests SOURCES test_dem_golden.cpp LIBS forcenet::dem)
# The same through the baseline (SSE2) block kernel, which a CPU without AVX2
# runs: the same bytes (dem/src/pair_kernel.hpp).
# Under ASan one frictional trajectory is enough: the baseline kernel is the
# scalar contact loop, which the default kernel runs under ASan too (for each
# block's remainder, in every golden); the bytes of all four are compared
# through it in the optimised build.
add_test(NAME dem_golden_baseline_kernel COMMAND dem_golden_tests ${_forcenet_baseline_goldens})
set_tests_properties(dem_golden_baseline_kernel PROPERTIES LABELS unit ENVIRONMENT FORCENET_DEM_KERNEL=baseline)

# Energy without damping: a quick version (unit) and a long one (label long).
forcenet_add_test(dem_energy_tests SOURCES test_dem_energy.cpp LIBS forcenet::dem)
forcenet_add_test(dem_energy_long_tests SOURCES test_dem_energy.cpp LIBS forcenet::dem LABELS long)
target_compile_definitions(dem_energy_long_tests PRIVATE FORCENET_DEM_ENERGY_LONG=1)

# compress-demo: a run stopped after one stage and resumed ends with the same
# final snapshot (contacts and positions, byte for byte) as an uninterrupted run.
if(TARGET compress-demo)
  add_test(NAME compress_demo_resume
           COMMAND ${CMAKE_COMMAND} -DDEMO=$<TARGET_FILE:compress-demo> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/resume
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/resume_test.cmake)
  set_tests_properties(compress_demo_resume PROPERTIES LABELS unit TIMEOUT 300)
  # The binary reproduces the first golden trajectory byte for byte.
  add_test(NAME compress_demo_golden
           COMMAND ${CMAKE_COMMAND} -DDEMO=$<TARGET_FILE:compress-demo> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/golden
                   -DGOLDEN=${PROJECT_SOURCE_DIR}/tests/data/dem-golden -P ${CMAKE_CURRENT_SOURCE_DIR}/golden_cli_test.cmake)
  set_tests_properties(compress_demo_golden PROPERTIES LABELS unit TIMEOUT 300)
  # Bad parameters through the command line: exit 2, one line on stderr, no files.
  forcenet_add_test(compress_demo_cli_tests SOURCES test_compress_demo_cli.cpp)
  target_compile_definitions(compress_demo_cli_tests PRIVATE COMPRESS_DEMO="$<TARGET_FILE:compress-demo>")
  add_dependencies(compress_demo_cli_tests compress-demo)
  # OUT/progress.txt: why a run ended (finished, a signal, killed without warning).
  forcenet_add_test(compress_demo_progress_tests SOURCES test_compress_demo_progress.cpp)
  target_compile_definitions(compress_demo_progress_tests PRIVATE COMPRESS_DEMO="$<TARGET_FILE:compress-demo>")
  add_dependencies(compress_demo_progress_tests compress-demo)
  target_include_directories(compress_demo_progress_tests PRIVATE ${PROJECT_SOURCE_DIR}/apps/compress-demo)
endif()

# compress-demo's time left (apps/compress-demo/eta.cpp) on synthetic stage
# histories: the cost jump at jamming foreseen, priors replaced by measurements.
forcenet_add_test(compress_demo_eta_tests SOURCES test_eta.cpp ${PROJECT_SOURCE_DIR}/apps/compress-demo/eta.cpp
                  LIBS forcenet::dem)
target_include_directories(compress_demo_eta_tests PRIVATE ${PROJECT_SOURCE_DIR}/apps/compress-demo)
