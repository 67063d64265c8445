# The forcenet Python package (docs/python.md): a pybind11 module over the
# libraries plus a few pure-Python files, assembled in <build>/python/forcenet
# so that PYTHONPATH=<build>/python is enough to import it.
#
# Which interpreter: the one given as -DPython3_EXECUTABLE=..., else the first
# `python3` on PATH that can import NumPy. These machines put a pyenv python3
# without NumPy first on PATH, and CMake's FindPython would take it and then
# fail (or build against a Python that cannot run the package).

# With FORCENET_REQUIRE_TEST_DEPS (the top-level option CI turns on,
# scripts/test.sh), anything that would drop the package or its tests is a
# configure error naming what is missing; without it, one STATUS line and the
# package or its tests are left out. Tested as a plain variable, so that it
# works whether or not the option has been declared.
function(forcenet_python_missing what)
  if(FORCENET_REQUIRE_TEST_DEPS)
    message(FATAL_ERROR "forcenet: FORCENET_REQUIRE_TEST_DEPS is ON and ${what}")
  endif()
  message(STATUS "forcenet: ${what}")
endfunction()

# A sanitizer build's module could only be loaded with the sanitizer runtime
# preloaded into Python; the package is tested in the plain builds. That is a
# choice of build, not a missing dependency, so it never fails the configure.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize" OR FORCENET_BUILD_FUZZ)
  message(STATUS "forcenet: Python package skipped: sanitizer build (CMAKE_CXX_FLAGS has -fsanitize)")
  return()
endif()

if(NOT Python3_EXECUTABLE)
  set(_forcenet_path "$ENV{PATH}")
  string(REPLACE ":" ";" _forcenet_path "${_forcenet_path}")
  foreach(_dir IN LISTS _forcenet_path)
    if(_dir AND EXISTS "${_dir}/python3")
      execute_process(COMMAND "${_dir}/python3" -c "import numpy"
                      RESULT_VARIABLE _forcenet_numpy OUTPUT_QUIET ERROR_QUIET)
      if(_forcenet_numpy EQUAL 0)
        set(Python3_EXECUTABLE "${_dir}/python3" CACHE FILEPATH "The Python the forcenet package is built for")
        break()
      endif()
    endif()
  endforeach()
endif()

find_package(Python3 3.8 QUIET COMPONENTS Interpreter Development.Module NumPy)
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  if(NOT Python3_Interpreter_FOUND)
    set(_why "no Python 3 interpreter (Debian: python3)")
  elseif(NOT Python3_Development.Module_FOUND)
    set(_why "no Python development headers for ${Python3_EXECUTABLE} (Debian: python3-dev)")
  elseif(NOT Python3_NumPy_FOUND)
    set(_why "no NumPy (with its headers) for ${Python3_EXECUTABLE} (Debian: python3-numpy)")
  elseif(NOT Python3_FOUND)
    set(_why "no Python 3 with NumPy and its development headers (Debian: python3-dev python3-numpy)")
  else()
    set(_why "no pybind11 (Debian: pybind11-dev)")
  endif()
  forcenet_python_missing("Python package skipped: ${_why}; -DPython3_EXECUTABLE=... picks an interpreter")
  return()
endif()
message(STATUS "forcenet: Python package for ${Python3_EXECUTABLE} (${Python3_VERSION}, NumPy ${Python3_NumPy_VERSION})")

set(FORCENET_PYTHON_DIR "${CMAKE_BINARY_DIR}/python/forcenet")

pybind11_add_module(forcenet_python MODULE NO_EXTRAS src/module.cpp src/convert.cpp src/network_input.cpp src/analysis.cpp src/dem.cpp src/build_id.cpp)
set_target_properties(forcenet_python PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY "${FORCENET_PYTHON_DIR}")
target_link_libraries(forcenet_python PRIVATE forcenet::frontend forcenet::topology forcenet::io forcenet::ensemble
                                              nlohmann_json::nlohmann_json)
if(TARGET forcenet_dem)
  target_link_libraries(forcenet_python PRIVATE forcenet::dem)
  target_compile_definitions(forcenet_python PRIVATE FORCENET_PYTHON_WITH_DEM)
endif()
forcenet_set_warnings(forcenet_python)
# run.txt of a DEM run names the build, as compress-demo's does.
forcenet_add_build_id(forcenet_python)

# The pure-Python part, copied beside the module at every build.
set(_forcenet_py_sources __init__.py _tables.py dem.py ensemble.py testing.py)
set(_forcenet_py_outputs)
foreach(_f IN LISTS _forcenet_py_sources)
  add_custom_command(OUTPUT "${FORCENET_PYTHON_DIR}/${_f}"
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different "${CMAKE_CURRENT_SOURCE_DIR}/forcenet/${_f}"
                             "${FORCENET_PYTHON_DIR}/${_f}"
                     DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/forcenet/${_f}")
  list(APPEND _forcenet_py_outputs "${FORCENET_PYTHON_DIR}/${_f}")
endforeach()
add_custom_target(forcenet_python_files ALL DEPENDS ${_forcenet_py_outputs})
add_dependencies(forcenet_python forcenet_python_files)

# cmake --install: into the interpreter's site-packages under the prefix
# (lib/pythonX.Y/site-packages, the layout of a venv or `--prefix` install).
if(NOT DEFINED FORCENET_PYTHON_INSTALL_DIR)
  execute_process(
    COMMAND "${Python3_EXECUTABLE}" -c
            "import sysconfig; print(sysconfig.get_path('platlib', 'posix_prefix', vars={'platbase': '.', 'base': '.'})[2:])"
    OUTPUT_VARIABLE _forcenet_site OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(FORCENET_PYTHON_INSTALL_DIR "${_forcenet_site}" CACHE STRING
      "Where cmake --install puts the forcenet package, relative to the prefix")
endif()
install(TARGETS forcenet_python LIBRARY DESTINATION "${FORCENET_PYTHON_INSTALL_DIR}/forcenet" COMPONENT python)
list(TRANSFORM _forcenet_py_sources PREPEND "${CMAKE_CURRENT_SOURCE_DIR}/forcenet/" OUTPUT_VARIABLE _forcenet_py_files)
install(FILES ${_forcenet_py_files} DESTINATION "${FORCENET_PYTHON_INSTALL_DIR}/forcenet" COMPONENT python)

# pytest under ctest (scripts/test.sh runs it through the ci preset).
if(FORCENET_BUILD_TESTS)
  execute_process(COMMAND "${Python3_EXECUTABLE}" -c "import pytest" RESULT_VARIABLE _forcenet_pytest
                  OUTPUT_QUIET ERROR_QUIET)
  if(NOT _forcenet_pytest EQUAL 0)
    forcenet_python_missing("Python tests skipped: ${Python3_EXECUTABLE} has no pytest (Debian: python3-pytest)")
    return()
  endif()
  set(_env "PYTHONPATH=${CMAKE_BINARY_DIR}/python"
           "FORCENET_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
           "FORCENET_BINARY_DIR=${CMAKE_BINARY_DIR}"
           "FORCENET_PYTHON=${Python3_EXECUTABLE}"
           "MPLBACKEND=Agg"
           "PYTHONDONTWRITEBYTECODE=1")
  if(TARGET pd-tool)
    list(APPEND _env "FORCENET_PD_TOOL=$<TARGET_FILE:pd-tool>")
  endif()
  if(TARGET compress-demo)
    list(APPEND _env "FORCENET_COMPRESS_DEMO=$<TARGET_FILE:compress-demo>")
  endif()
  # One ctest per file, so that ctest -j2 spreads them and a failure names its area.
  foreach(_t core cli measures errors threads dem examples install diagrams readers frontends)
    add_test(NAME python_${_t}
             COMMAND "${Python3_EXECUTABLE}" -m pytest -q -p no:cacheprovider
                     "${CMAKE_CURRENT_SOURCE_DIR}/tests/test_${_t}.py"
             WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
    set_tests_properties(python_${_t} PROPERTIES ENVIRONMENT "${_env}" LABELS "python;unit" TIMEOUT 600)
  endforeach()
  set_tests_properties(python_install PROPERTIES LABELS "python;install")
  # FORCENET_REQUIRE_TEST_DEPS turns a missing dependency into a configure
  # error: a configure of this directory alone, pybind11 hidden, must fail
  # naming it when the option is ON and go on when it is OFF.
  foreach(_require ON OFF)
    add_test(NAME python_require_test_deps_${_require}
             COMMAND "${CMAKE_COMMAND}" -S "${CMAKE_CURRENT_SOURCE_DIR}/tests/require_deps"
                     -B "${CMAKE_CURRENT_BINARY_DIR}/require_deps_${_require}"
                     "-DFORCENET_PYTHON_SOURCE=${CMAKE_CURRENT_SOURCE_DIR}"
                     "-DPython3_EXECUTABLE=${Python3_EXECUTABLE}" -DCMAKE_DISABLE_FIND_PACKAGE_pybind11=ON
                     -DFORCENET_REQUIRE_TEST_DEPS=${_require})
  endforeach()
  # CMake wraps an error's text at spaces.
  string(REPLACE " " "[ \n]+" _fatal "FORCENET_REQUIRE_TEST_DEPS is ON and Python package skipped: no pybind11")
  set_tests_properties(python_require_test_deps_ON PROPERTIES LABELS "python;unit" TIMEOUT 120
    PASS_REGULAR_EXPRESSION "${_fatal}")
  set_tests_properties(python_require_test_deps_OFF PROPERTIES LABELS "python;unit" TIMEOUT 120
    PASS_REGULAR_EXPRESSION "forcenet: Python package skipped: no pybind11.*Generating done")

  # pip install . into a fresh venv builds the whole library again: slow.
  add_test(NAME python_pip_install
           COMMAND "${Python3_EXECUTABLE}" -m pytest -q -p no:cacheprovider
                   "${CMAKE_CURRENT_SOURCE_DIR}/tests/test_pip_install.py"
           WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
  set_tests_properties(python_pip_install PROPERTIES ENVIRONMENT "${_env}" LABELS "python;long" TIMEOUT 3600)
endif()
