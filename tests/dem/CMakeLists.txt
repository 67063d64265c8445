forcenet_add_test(dem_tests
  SOURCES test_units.cpp test_collision.cpp test_contacts.cpp test_protocol.cpp
  LIBS forcenet::dem)

# compress-demo: a run stopped after one stage and resumed ends with the same
# final snapshot (contacts and positions, byte for byte) as an uninterrupted run.
if(TARGET compress-demo)
  add_test(NAME compress_demo_resume
           COMMAND ${CMAKE_COMMAND} -DDEMO=$<TARGET_FILE:compress-demo> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/resume
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/resume_test.cmake)
  set_tests_properties(compress_demo_resume PROPERTIES LABELS unit TIMEOUT 120)
endif()
