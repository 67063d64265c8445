forcenet_add_test(test_io SOURCES test_contact_file.cpp test_atomic_file.cpp test_diagram_file.cpp test_csv_table.cpp)
forcenet_add_test(test_io_diagram_json SOURCES test_diagram_json.cpp)
find_package(ZLIB REQUIRED)
forcenet_add_test(test_io_input_file SOURCES test_input_file.cpp LIBS ZLIB::ZLIB)
# The readers' private helpers (io/src): number parsers against
# std::from_chars.
forcenet_add_test(test_io_detail SOURCES test_text_fields.cpp)
target_include_directories(test_io_detail PRIVATE "${PROJECT_SOURCE_DIR}/io/src")
find_package(FastFloat 3 CONFIG REQUIRED)
target_link_libraries(test_io_detail PRIVATE FastFloat::fast_float)
# ContactNetwork's storage as the readers fill it (huge pages, parts and
# geometry stored only when present).
forcenet_add_test(test_io_network_storage SOURCES test_network_storage.cpp)
# MercuryDPM .fstat files as MercuryDPM writes them (signed fn, non-contact
# lines, single and double listings, walls, both writer versions).
forcenet_add_test(test_io_fstat SOURCES test_fstat.cpp test_contact_table.cpp)
# Header counts cannot make a reader allocate: pd-tool under ulimit -v; and
# pd-tool's reader options.
if(TARGET pd-tool)
  forcenet_add_test(test_io_reader_limits SOURCES test_reader_limits.cpp test_pd_tool_readers.cpp LIBS ZLIB::ZLIB nlohmann_json::nlohmann_json)
  target_compile_definitions(test_io_reader_limits PRIVATE PD_TOOL="$<TARGET_FILE:pd-tool>")
  add_dependencies(test_io_reader_limits pd-tool)
endif()
