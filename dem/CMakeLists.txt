add_library(forcenet_dem
  src/units.cpp
  src/contact_model.cpp
  src/simulation.cpp
  src/dispatch_2d.cpp
  src/dispatch_3d.cpp
  src/pair_kernel.cpp
  src/neighbour_list.cpp
  src/walls.cpp
  src/startup_checks.cpp
  src/snapshot.cpp
  src/checkpoint.cpp
  src/packing.cpp
  src/protocol.cpp
  src/run_setup.cpp)
add_library(forcenet::dem ALIAS forcenet_dem)
# Under AddressSanitizer the stepping loops (every Eigen temporary of the
# inlined loop body poisoned and unpoisoned on each iteration) ran the DEM
# tests 20x slower than an optimised build; without use-after-scope checks in
# these two files they run 3.7x faster (DemGolden.HertzGearFrictionless2D:
# 65.5 s -> 17.6 s). UBSan's pointer checks (alignment, null, object size,
# pointer overflow, non-null arguments, vptr) are left out of them too: a bad
# pointer there is ASan's to catch (or a fault it reports), and they made the
# loops 2x slower still (DemGolden.HertzVerlet2D 19.5 s -> 9.7 s) and the two
# files 2x longer to compile. Heap, global and stack-overflow checks stay on,
# and UBSan's checks of values (integer overflow, shifts, bounds, bool and
# enum loads, ...); every other file keeps everything (docs/reliability.md,
# "Sanitizers in CI"). tests/dem uses the same flags for the test files that
# compile the loops or the kernel for themselves.
# (Empty without ASan: tests/dem tests it to know the build is one.)
set(FORCENET_DEM_LOOP_ASAN_FLAGS "" CACHE INTERNAL "")
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=[^ ]*address")
  set(FORCENET_DEM_LOOP_ASAN_FLAGS
      "-fno-sanitize-address-use-after-scope;-fno-sanitize=alignment,null,object-size,vptr,pointer-overflow,nonnull-attribute,returns-nonnull-attribute"
      CACHE INTERNAL "")
  set_source_files_properties(src/dispatch_2d.cpp src/dispatch_3d.cpp
                              PROPERTIES COMPILE_OPTIONS "${FORCENET_DEM_LOOP_ASAN_FLAGS}")
endif()
# The pair kernel (src/pair_kernel.hpp) runs the contact law over blocks of
# contacts that the compiler vectorises. None of these flags changes a value:
# -fno-math-errno lets GCC vectorise std::sqrt (the DEM never reads errno),
# -fno-trapping-math lets it turn the Coulomb cap's division into a select
# (the DEM never enables floating-point traps), and -ffp-contract=off keeps
# every product and sum a separate rounding, so that a build for a CPU with FMA
# (-march=native, x86-64-v3) gives the same trajectory bits as the portable
# default (docs/dem.md, "The pair kernel").
set(FORCENET_DEM_KERNEL_FLAGS -fno-math-errno -fno-trapping-math -ffp-contract=off CACHE INTERNAL "")
target_compile_options(forcenet_dem PRIVATE $<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>:${FORCENET_DEM_KERNEL_FLAGS}>)
set_target_properties(forcenet_dem PROPERTIES EXPORT_NAME dem OUTPUT_NAME forcenet_dem)
target_include_directories(forcenet_dem PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(forcenet_dem PUBLIC cxx_std_20)
# Threads: the team of the threaded stepping loop (SimulationOptions::threads,
# dem/src/threaded_step.hpp), std::thread and atomics only (no TBB).
target_link_libraries(forcenet_dem PUBLIC forcenet::topology Eigen3::Eigen PRIVATE Threads::Threads)
include(ForcenetWarnings)
forcenet_set_warnings(forcenet_dem)
