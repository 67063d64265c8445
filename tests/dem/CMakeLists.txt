forcenet_add_test(dem_tests
  SOURCES test_units.cpp test_collision.cpp test_contacts.cpp test_protocol.cpp
  LIBS forcenet::dem)
