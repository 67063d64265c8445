# The figures library (apps/figures) draws with gnuplot; these tests render the
# fixture ensembles of tests/data/ensemble-fixture/ (2D and 3D).
if(TARGET forcenet_figures)
  forcenet_add_test(test_figures test_figures.cpp LIBS forcenet::figures)
  target_compile_definitions(test_figures PRIVATE FORCENET_PLOT="$<TARGET_FILE:forcenet-plot>")
  add_dependencies(test_figures forcenet-plot)
endif()
