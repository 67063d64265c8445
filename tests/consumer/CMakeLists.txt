# A project outside forcenet that uses it only through find_package(forcenet).
cmake_minimum_required(VERSION 3.22)
project(forcenet_consumer LANGUAGES CXX)
find_package(forcenet 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE forcenet::ensemble forcenet::io forcenet::topology forcenet::core)
# The package's version (forcenet-config-version.cmake) and the installed
# forcenet/version.hpp both come from project(VERSION): main() compares them.
target_compile_definitions(consumer PRIVATE "PACKAGE_VERSION_SEEN=\"${forcenet_VERSION}\"")
