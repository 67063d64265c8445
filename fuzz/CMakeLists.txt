# libFuzzer harnesses (issue 6; docs/reliability.md). Configured only with
# -DFORCENET_BUILD_FUZZ=ON and clang, which then builds the libraries with
# coverage instrumentation and ASan + UBSan as well. scripts/fuzz.sh does it all.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "FORCENET_BUILD_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

set(FORCENET_FUZZERS contacts positions diagram_json lammps fstat persistence)
foreach(name IN LISTS FORCENET_FUZZERS)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE forcenet::io forcenet::topology)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
