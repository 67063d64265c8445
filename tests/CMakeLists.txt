find_package(GTest REQUIRED)
include(GoogleTest)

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
  set(labels unit)
  if(ARG_LABELS)
    set(labels ${ARG_LABELS})
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${labels}")
endfunction()

add_subdirectory(topology)
add_subdirectory(io)
if(FORCENET_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/dem/CMakeLists.txt" AND TARGET forcenet_dem)
  add_subdirectory(dem)
endif()
