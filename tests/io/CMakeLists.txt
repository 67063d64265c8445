forcenet_add_test(test_io SOURCES test_contact_file.cpp test_atomic_file.cpp test_diagram_file.cpp test_csv_table.cpp)
forcenet_add_test(test_io_diagram_json SOURCES test_diagram_json.cpp)
find_package(ZLIB REQUIRED)
forcenet_add_test(test_io_input_file SOURCES test_input_file.cpp LIBS ZLIB::ZLIB)
