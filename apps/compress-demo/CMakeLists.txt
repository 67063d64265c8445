add_executable(compress-demo main.cpp demo.cpp ensemble_run.cpp eta.cpp run_log.cpp build_id.cpp)
# run.txt names the commit the binary was built from (docs/ensembles.md).
forcenet_add_build_id(compress-demo)
target_link_libraries(compress-demo PRIVATE forcenet::frontend forcenet::dem forcenet::io forcenet::topology forcenet::ensemble CLI11::CLI11)
forcenet_set_warnings(compress-demo)
# Ensembles under mpirun (docs/ensembles.md); without MPI a run under mpirun says so.
if(FORCENET_WITH_MPI)
  if(NOT MPI_CXX_FOUND)
    message(FATAL_ERROR "FORCENET_WITH_MPI is ON but no MPI was found (Debian: apt-get install libopenmpi-dev)")
  endif()
  target_link_libraries(compress-demo PRIVATE MPI::MPI_CXX)
  target_compile_definitions(compress-demo PRIVATE FORCENET_HAVE_MPI)
endif()
# The figures of --analyze (apps/figures, added before this directory).
if(TARGET forcenet_figures)
  target_link_libraries(compress-demo PRIVATE forcenet_figures)
  target_compile_definitions(compress-demo PRIVATE FORCENET_HAVE_FIGURES)
endif()
install(TARGETS compress-demo RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
