find_package(GTest REQUIRED)
include(GoogleTest)
# forcenet_test_dep_missing and the checks below: with FORCENET_REQUIRE_TEST_DEPS
# (scripts/test.sh) a missing test tool stops the configure step.
include(ForcenetTestDeps)

# Debian's python3 (the one python3-gudhi and python3-vtk9 are installed for),
# not whatever python3 is first on PATH: the GUDHI and distance oracles, the
# VTK checks (tests/vtk, tests/lammps) and scripts/render-loops.py run under it.
find_program(FORCENET_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT FORCENET_PYTHON3)
  set(FORCENET_PYTHON3 /usr/bin/python3)  # the tests that use it then fail and say so
endif()
forcenet_require_python_modules("${FORCENET_PYTHON3}"
  "gudhi=python3-gudhi:the GUDHI oracles (oracle.gudhi_python_matches_pd_tool, oracle.distances_match_hera) would fail"
  "gudhi.hera=python3-gudhi:oracle.distances_match_hera would fail"
  "numpy=python3-numpy:oracle.distances_match_hera would fail"
  "vtk?=python3-vtk9:the VTK file checks (tests/vtk, tests/lammps) and vtk.render_loops_script would fail")
# LAMMPS for tests/lammps (the same cache variable its CMakeLists.txt reads).
forcenet_require_test_program(FORCENET_LMP NAMES lmp lmp_serial lmp_mpi DEB lammps
  FOR "the LAMMPS tests (label lammps) would fail")
if(FORCENET_BUILD_APPS)
  # Found on PATH when the tests run, so looked for on PATH only.
  forcenet_require_test_program(FORCENET_GNUPLOT NAMES gnuplot DEB gnuplot-nox PATH_ONLY
    FOR "the figure tests (test_figures, test_committed_page) and compress-demo --analyze in the ensemble tests would fail")
  forcenet_require_test_program(FORCENET_XVFB_RUN NAMES xvfb-run DEB "xvfb xauth" PATH_ONLY
    FOR "vtk.render_loops_script would fail without an X display")
endif()

# forcenet_add_test(NAME SOURCES... [LIBS libs...] [LABELS labels...])
# One GoogleTest executable; its tests are registered with ctest one by one.
function(forcenet_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE forcenet::topology forcenet::io GTest::gtest GTest::gtest_main ${ARG_LIBS})
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/support" "${PROJECT_SOURCE_DIR}/tests/support")
  target_compile_definitions(${name} PRIVATE
    FORCENET_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
    FORCENET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # The tests' own code is compiled at -O1 in optimised builds: the work they
  # check runs in the libraries and programs (built at -O3), and -O1 cuts a
  # third of the compile time of a test file. Without -ffast-math the
  # optimisation level does not change a floating-point result.
  target_compile_options(${name} PRIVATE $<$<CONFIG:Release>:-O1>)
  set(labels unit)
  if(ARG_LABELS)
    set(labels ${ARG_LABELS})
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${labels}")
  # gtest.h costs about 2 s of compile time in each of the ~50 test files, in
  # every build (release, then ASan in CI): the first test target precompiles
  # it once and the others reuse that copy. GCC falls back to the header
  # itself if a target's flags make the copy unusable.
  if(FORCENET_PRECOMPILED_HEADERS)
    get_property(pch_owner GLOBAL PROPERTY FORCENET_TEST_PCH_OWNER)
    if(pch_owner)
      target_precompile_headers(${name} REUSE_FROM ${pch_owner})
    else()
      target_precompile_headers(${name} PRIVATE <gtest/gtest.h>)
      set_property(GLOBAL PROPERTY FORCENET_TEST_PCH_OWNER ${name})
    endif()
  endif()
endfunction()

add_subdirectory(topology)
add_subdirectory(io)
add_subdirectory(lammps)
add_subdirectory(lammps/protocol)  # the LAMMPS run of the paper protocol (apps/report/lammps-protocol)
add_subdirectory(stress)
if(FORCENET_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/dem/CMakeLists.txt" AND TARGET forcenet_dem)
  add_subdirectory(dem)
endif()

# Independent oracle: python3-gudhi recomputes the diagrams of every real
# network shipped with the project and compares them with pd-tool's.
file(GLOB FORCENET_REAL_NETWORKS CONFIGURE_DEPENDS
     "${PROJECT_SOURCE_DIR}/tests/data/*.contacts" "${PROJECT_SOURCE_DIR}/examples/*.contacts")
add_subdirectory(vtk)  # VTK output and what it shows (docs/visualization.md)
if(FORCENET_BUILD_APPS)
  # The shipped networks: tests/data/small2d and the three examples. The oracle
  # fails when given fewer, so losing them cannot leave it green.
  add_test(NAME oracle.gudhi_python_matches_pd_tool
           COMMAND ${FORCENET_PYTHON3} "${CMAKE_CURRENT_SOURCE_DIR}/oracle/gudhi_oracle.py"
                   $<TARGET_FILE:pd-tool> --at-least 4 ${FORCENET_REAL_NETWORKS})
  set_tests_properties(oracle.gudhi_python_matches_pd_tool PROPERTIES LABELS "oracle")
endif()

# find_package(forcenet) from an installed tree, proven by building a consumer.
add_test(NAME install.find_package_consumer
         COMMAND ${CMAKE_COMMAND}
                 -DFORCENET_BINARY_DIR=${PROJECT_BINARY_DIR}
                 -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer-work
                 -DGENERATOR=${CMAKE_GENERATOR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)
set_tests_properties(install.find_package_consumer PROPERTIES LABELS "install" TIMEOUT 600)

# Diagram distances against python3-gudhi's Hera on random diagrams and on the
# real networks found under tests/data/ and examples/ when the test runs.
if(FORCENET_BUILD_APPS)
  add_test(NAME oracle.distances_match_hera
           COMMAND ${FORCENET_PYTHON3} "${CMAKE_CURRENT_SOURCE_DIR}/oracle/distance_oracle.py"
                   $<TARGET_FILE:pd-tool> "${PROJECT_SOURCE_DIR}" "${CMAKE_CURRENT_BINARY_DIR}")
  set_tests_properties(oracle.distances_match_hera PROPERTIES LABELS "oracle" TIMEOUT 900)
endif()
add_subdirectory(figures)
add_subdirectory(report)
add_subdirectory(docs)  # the docs' examples run (tests/docs)
add_subdirectory(ensemble)
add_subdirectory(frontend)  # forcenet::frontend, the layer the three front-ends share

# The docs name no path of the machine that wrote them.
add_test(NAME docs_have_no_machine_paths
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_no_machine_paths.cmake)
set_tests_properties(docs_have_no_machine_paths PROPERTIES LABELS unit)
