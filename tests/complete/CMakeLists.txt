gprmap_add_test(test_complete
  SOURCES test_complete.cpp
  DEPS gprmap::complete)
