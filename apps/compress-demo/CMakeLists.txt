add_executable(compress-demo main.cpp)
target_link_libraries(compress-demo PRIVATE forcenet::dem forcenet::io forcenet::topology CLI11::CLI11)
forcenet_set_warnings(compress-demo)
install(TARGETS compress-demo RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
