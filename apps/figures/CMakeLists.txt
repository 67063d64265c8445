# forcenet_figures: the paper's figures from ensemble tables, drawn by gnuplot
# (a run-time dependency: gnuplot on PATH, Debian package gnuplot-nox).
add_library(forcenet_figures STATIC
  src/gnuplot.cpp
  src/script.cpp
  src/ensemble_figures.cpp
  src/network_figure.cpp
  src/comparison_figures.cpp)
add_library(forcenet::figures ALIAS forcenet_figures)
target_include_directories(forcenet_figures
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(forcenet_figures PUBLIC forcenet::topology forcenet::io)
target_compile_features(forcenet_figures PUBLIC cxx_std_20)
forcenet_set_warnings(forcenet_figures)

add_executable(forcenet-plot main.cpp)
target_link_libraries(forcenet-plot PRIVATE forcenet::figures CLI11::CLI11)
forcenet_set_warnings(forcenet-plot)
install(TARGETS forcenet-plot RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
