gprmap_add_test(test_export
  SOURCES test_draco.cpp
  DEPS gprmap::export gprmap::tiles)
