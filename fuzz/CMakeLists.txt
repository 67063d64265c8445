# libFuzzer harnesses (issues 6 and 12; docs/reliability.md). Configured only
# with -DFORCENET_BUILD_FUZZ=ON and clang, which then builds the libraries with
# coverage instrumentation and ASan + UBSan as well. scripts/fuzz.sh does it all.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "FORCENET_BUILD_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

set(FORCENET_FUZZERS contacts positions diagram_json lammps fstat persistence input_file python_convert)
foreach(name IN LISTS FORCENET_FUZZERS)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE forcenet::io forcenet::topology)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
find_package(ZLIB REQUIRED)
target_link_libraries(fuzz_input_file PRIVATE ZLIB::ZLIB)
# The core of the Python package's argument conversion, without Python.
target_sources(fuzz_python_convert PRIVATE ${PROJECT_SOURCE_DIR}/python/src/network_input.cpp)
target_include_directories(fuzz_python_convert PRIVATE ${PROJECT_SOURCE_DIR}/python/src)

# The DEM checkpoint reader (the DEM builds with clang as well).
if(TARGET forcenet_dem)
  add_executable(fuzz_checkpoint fuzz_checkpoint.cpp)
  target_link_libraries(fuzz_checkpoint PRIVATE forcenet::dem)
  target_link_options(fuzz_checkpoint PRIVATE -fsanitize=fuzzer)
endif()
