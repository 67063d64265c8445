# The docs' examples run (doc_blocks.hpp): one ctest test per page, docs.PAGE
# (docs.README for README.md, docs.dem for docs/dem.md, ...), plus the
# harness's own tests (docs.harness), the map's (docs.index) and the links'
# (docs.links: every relative link of README.md and docs/ resolves).
add_executable(test_docs test_docs.cpp)
target_link_libraries(test_docs PRIVATE GTest::gtest GTest::gtest_main)
target_include_directories(test_docs PRIVATE "${PROJECT_SOURCE_DIR}/tests/support")
target_compile_definitions(test_docs PRIVATE FORCENET_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             FORCENET_BINARY_DIR="${PROJECT_BINARY_DIR}"
                                             FORCENET_PROJECT_VERSION="${PROJECT_VERSION}")
target_compile_options(test_docs PRIVATE $<$<CONFIG:Release>:-O1>)
# What the pages run: the programs and the Python package.
# (The Python package is added after tests/: the top-level CMakeLists.txt adds
# that dependency.)
foreach(t pd-tool compress-demo repro-report forcenet-plot)
  if(TARGET ${t})
    add_dependencies(test_docs ${t})
  endif()
endforeach()

add_test(NAME docs.harness COMMAND test_docs --gtest_filter=DocBlocks.*)
add_test(NAME docs.index COMMAND test_docs --gtest_filter=DocsIndex.*)
add_test(NAME docs.links COMMAND test_docs --gtest_filter=DocsLinks.*)
set_tests_properties(docs.harness docs.index docs.links PROPERTIES LABELS unit)
if(TARGET compress-demo)
  # docs/dem.md's stage table is what compress-demo writes; empty is "not computed".
  add_test(NAME docs.stage_table COMMAND test_docs --gtest_filter=DemStageTable.*)
  set_tests_properties(docs.stage_table PROPERTIES LABELS unit TIMEOUT 300)
endif()

# The pages' examples need the Python package, which a sanitizer build skips
# (python/CMakeLists.txt), and they check the docs, not memory safety: they
# run in the release build only.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize" OR FORCENET_BUILD_FUZZ)
  message(STATUS "forcenet: docs.PAGE tests skipped in a sanitizer build (the release build runs them)")
  return()
endif()
file(GLOB forcenet_doc_pages CONFIGURE_DEPENDS RELATIVE "${PROJECT_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}/docs/*.md")
foreach(page README.md ${forcenet_doc_pages})
  get_filename_component(stem "${page}" NAME_WE)
  if(page STREQUAL "docs/README.md")
    set(stem docs_README)
  endif()
  add_test(NAME docs.${stem} COMMAND test_docs --gtest_filter=DocPage.ExamplesRun)
  set_tests_properties(docs.${stem} PROPERTIES ENVIRONMENT "FORCENET_DOC_PAGE=${page}" LABELS docs TIMEOUT 1200)
endforeach()
