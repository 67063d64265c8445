# forcenet::frontend, the layer pd-tool, compress-demo and the Python module
# share. That the three front-ends give the same thresholds and the same
# messages for the same spec is python/tests/test_frontends.py (it runs all three).
forcenet_add_test(test_frontend SOURCES test_frontend.cpp LIBS forcenet::frontend)
if(TARGET forcenet_dem)
  target_compile_definitions(test_frontend PRIVATE FORCENET_FRONTEND_WITH_DEM)
endif()
