# VTK output (docs/visualization.md): every file is opened by VTK's own
# reader, python3-vtk9 under Debian's python3 (FORCENET_PYTHON3).
forcenet_add_test(test_vtk_stage SOURCES test_vtk_stage.cpp)
target_compile_definitions(test_vtk_stage PRIVATE FORCENET_PYTHON3="${FORCENET_PYTHON3}"
                                                  CHECK_VTK="${CMAKE_CURRENT_SOURCE_DIR}/check_vtk.py")
forcenet_add_test(test_voids SOURCES test_voids.cpp)
if(FORCENET_BUILD_APPS)
  foreach(name test_track test_pd_tool_vtk)
    forcenet_add_test(${name} SOURCES ${name}.cpp)
    target_compile_definitions(${name} PRIVATE PD_TOOL="$<TARGET_FILE:pd-tool>" FORCENET_PYTHON3="${FORCENET_PYTHON3}"
                                               CHECK_VTK="${CMAKE_CURRENT_SOURCE_DIR}/check_vtk.py")
    target_link_libraries(${name} PRIVATE nlohmann_json::nlohmann_json)
    add_dependencies(${name} pd-tool)
  endforeach()
endif()
if(TARGET compress-demo)
  forcenet_add_test(test_compress_demo_vtk SOURCES test_compress_demo_vtk.cpp)
  target_compile_definitions(test_compress_demo_vtk PRIVATE COMPRESS_DEMO="$<TARGET_FILE:compress-demo>"
                             FORCENET_PYTHON3="${FORCENET_PYTHON3}" CHECK_VTK="${CMAKE_CURRENT_SOURCE_DIR}/check_vtk.py")
  add_dependencies(test_compress_demo_vtk compress-demo)
endif()
if(FORCENET_BUILD_APPS)
  add_test(NAME vtk.render_loops_script
           COMMAND ${CMAKE_COMMAND} -DPD_TOOL=$<TARGET_FILE:pd-tool> -DPYTHON=${FORCENET_PYTHON3}
                   -DSCRIPT=${PROJECT_SOURCE_DIR}/scripts/render-loops.py
                   -DNETWORK=${PROJECT_SOURCE_DIR}/examples/packing2d-rho085.contacts
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/render-loops-work
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/render_loops_test.cmake)
  set_tests_properties(vtk.render_loops_script PROPERTIES LABELS "unit")
endif()
