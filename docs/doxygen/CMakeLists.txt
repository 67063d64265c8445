# The C++ API reference: `cmake --build build/release --target api-docs`
# writes docs/api/html/index.html under the build tree, from the public
# headers (Doxyfile.in). Only when Doxygen is installed (Debian: doxygen).
find_package(Doxygen QUIET)
if(NOT DOXYGEN_FOUND)
  message(STATUS "forcenet: Doxygen not found, so no api-docs target (Debian: doxygen)")
  return()
endif()
set(FORCENET_API_DOCS_DIR "${PROJECT_BINARY_DIR}/docs/api")
# Every library's public headers: each module that has an include/ directory
# (core holds forcenet/error.hpp; frontend the layer the front-ends share).
set(FORCENET_API_DOCS_INPUT "")
foreach(_module core topology io ensemble dem frontend)
  if(IS_DIRECTORY "${PROJECT_SOURCE_DIR}/${_module}/include")
    string(APPEND FORCENET_API_DOCS_INPUT " \"${PROJECT_SOURCE_DIR}/${_module}/include\"")
  endif()
endforeach()
configure_file(Doxyfile.in "${FORCENET_API_DOCS_DIR}/Doxyfile" @ONLY)
add_custom_target(api-docs
  COMMAND "${CMAKE_COMMAND}" -E make_directory "${FORCENET_API_DOCS_DIR}"
  COMMAND Doxygen::doxygen "${FORCENET_API_DOCS_DIR}/Doxyfile"
  WORKING_DIRECTORY "${FORCENET_API_DOCS_DIR}"
  COMMENT "Doxygen: the C++ API reference in ${FORCENET_API_DOCS_DIR}/html"
  VERBATIM)
if(FORCENET_BUILD_TESTS)
  # The reference builds, and without a single warning (run_doxygen.cmake).
  add_test(NAME docs.api_reference
           COMMAND "${CMAKE_COMMAND}" -DDOXYGEN=$<TARGET_FILE:Doxygen::doxygen>
                   -DDOXYFILE=${FORCENET_API_DOCS_DIR}/Doxyfile -DDIR=${FORCENET_API_DOCS_DIR}
                   -P "${CMAKE_CURRENT_SOURCE_DIR}/run_doxygen.cmake")
  set_tests_properties(docs.api_reference PROPERTIES LABELS docs TIMEOUT 600)
endif()
