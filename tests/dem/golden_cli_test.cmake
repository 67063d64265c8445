# Runs the compress-demo binary on the first golden case of
# tests/data/dem-golden/README.md and requires the recorded last-stage files
# byte for byte: the trajectories of the binary itself (not only of the
# library) stay those the golden files were recorded with (their README says
# which binary). Arguments: DEMO, WORK, GOLDEN.
file(REMOVE_RECURSE "${WORK}")
execute_process(COMMAND "${DEMO}" --preset 2d-hertz --size small --seed 3 --rho-max 0.84 --relax-window 2000
                        --no-topology --out-dir "${WORK}"
                RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "compress-demo failed (${rc}): ${err}")
endif()
foreach(ext contacts positions)
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files "${WORK}/stage-017.${ext}" "${GOLDEN}/2d-hertz-verlet.${ext}"
                  RESULT_VARIABLE diff)
  if(NOT diff EQUAL 0)
    message(FATAL_ERROR "stage-017.${ext} differs from the golden 2d-hertz-verlet.${ext}")
  endif()
endforeach()
file(REMOVE_RECURSE "${WORK}")
