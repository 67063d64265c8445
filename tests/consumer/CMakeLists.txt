# A project outside forcenet that uses it only through find_package(forcenet).
cmake_minimum_required(VERSION 3.22)
project(forcenet_consumer LANGUAGES CXX)
find_package(forcenet 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE forcenet::ensemble forcenet::io forcenet::topology)
