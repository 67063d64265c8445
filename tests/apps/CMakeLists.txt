forcenet_add_test(test_pd_tool SOURCES test_pd_tool.cpp)
target_compile_definitions(test_pd_tool PRIVATE PD_TOOL="$<TARGET_FILE:pd-tool>")
target_link_libraries(test_pd_tool PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(test_pd_tool pd-tool)
