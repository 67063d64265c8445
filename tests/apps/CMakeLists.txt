# pd-tool's end-to-end tests: each runs the built binary (PD_TOOL) through
# tests/support/pd_tool_fixture.hpp.
foreach(name test_pd_tool test_pd_tool_batch test_pd_tool_stats test_pd_tool_distance test_output_targets
             test_pd_tool_signals test_readme test_pd_tool_run test_pd_tool_cli test_pd_tool_fstat)
  forcenet_add_test(${name} SOURCES ${name}.cpp)
  target_compile_definitions(${name} PRIVATE PD_TOOL="$<TARGET_FILE:pd-tool>")
  target_link_libraries(${name} PRIVATE nlohmann_json::nlohmann_json)
  add_dependencies(${name} pd-tool)
endforeach()

# apps/bench/cpu_sampler.sh (docs/performance.md, "Whole protocol"): a shell
# tool, tested here so that it does not rot outside the benchmarks' builds.
add_test(NAME bench.cpu_sampler COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cpu_sampler_test.sh
                                        ${PROJECT_SOURCE_DIR}/apps/bench/cpu_sampler.sh)
set_tests_properties(bench.cpu_sampler PROPERTIES LABELS unit TIMEOUT 60)

# apps/bench/realization_cost.sh (docs/data/README.md, "The cost of a paper-size
# realization"): the table of each realization's steps and CPU.
add_test(NAME bench.realization_cost COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/realization_cost_test.sh
                                            ${PROJECT_SOURCE_DIR}/apps/bench/realization_cost.sh)
set_tests_properties(bench.realization_cost PROPERTIES LABELS unit TIMEOUT 60)
