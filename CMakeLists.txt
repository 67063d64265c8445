cmake_minimum_required(VERSION 3.22)
project(forcenet VERSION 0.1.0
        DESCRIPTION "Persistent homology of granular force networks"
        LANGUAGES CXX)

# Options default on only when forcenet is the top-level project, so a parent
# project that adds us with add_subdirectory gets the libraries and nothing else.
option(FORCENET_BUILD_TESTS "Build the test suite" ${PROJECT_IS_TOP_LEVEL})
option(FORCENET_BUILD_APPS "Build pd-tool and the other command-line programs" ${PROJECT_IS_TOP_LEVEL})
option(FORCENET_BUILD_BENCH "Build the benchmark programs in apps/bench" OFF)
option(FORCENET_WITH_DEM "Build the built-in DEM front-end (dem/, compress-demo)" ON)
option(FORCENET_BUILD_PYTHON "Build the forcenet Python package (python/; needs Python 3 with NumPy and pybind11)" ${PROJECT_IS_TOP_LEVEL})
option(FORCENET_BUILD_FUZZ "Build the libFuzzer harnesses in fuzz/ (clang; instruments everything)" OFF)
# Tools the tests need: MPI and mpirun, LAMMPS' lmp, python3-gudhi,
# python3-vtk9, gnuplot, xvfb-run (cmake/ForcenetTestDeps.cmake) and the Python
# package's build and test dependencies (python/CMakeLists.txt). Without one,
# by default, configure says so and goes on: its tests then fail when they run,
# or (the Python suite, the mpirun leg of the ensemble test) are left out.
# ON turns each of those into a configure error naming what is missing;
# scripts/test.sh (CI) sets it (docs/reliability.md).
option(FORCENET_REQUIRE_TEST_DEPS "Fail the configure step when a program or module a test needs is missing" OFF)
# Precompiled gtest.h and CLI11: the heaviest headers, compiled once instead of
# in each test file and each of pd-tool's files (CI builds everything twice).
# ccache caches such builds only with `ccache -o sloppiness=pch_defines,time_macros`.
option(FORCENET_PRECOMPILED_HEADERS "Precompile gtest.h for the tests and CLI11 for pd-tool" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(ForcenetDependencies)
include(ForcenetBuildId)

if(FORCENET_BUILD_FUZZ)
  # Coverage for libFuzzer and ASan + UBSan for every target, the libraries included.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(core)
add_subdirectory(topology)
add_subdirectory(io)
add_subdirectory(ensemble)
if(FORCENET_WITH_DEM AND EXISTS "${PROJECT_SOURCE_DIR}/dem/CMakeLists.txt")
  add_subdirectory(dem)
endif()
add_subdirectory(frontend)  # what pd-tool, compress-demo and the Python module share

if(FORCENET_BUILD_APPS)
  # compress-demo spreads ensemble realizations over MPI ranks when MPI is found.
  find_package(MPI COMPONENTS CXX QUIET)
  option(FORCENET_WITH_MPI "compress-demo: run ensembles under mpirun (needs MPI, e.g. libopenmpi-dev)" ${MPI_CXX_FOUND})
  add_subdirectory(apps)
endif()

if(FORCENET_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

if(FORCENET_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
add_subdirectory(docs/doxygen)  # the C++ API reference (target api-docs) when Doxygen is found

# The Python package (docs/python.md): built whenever its dependencies are found.
if(FORCENET_BUILD_PYTHON)
  add_subdirectory(python)
endif()
# The docs' examples import the package, which is added after tests/: the
# dependency can only be stated once both targets exist.
if(TARGET test_docs AND TARGET forcenet_python)
  add_dependencies(test_docs forcenet_python forcenet_python_files)
endif()

include(ForcenetInstall)
