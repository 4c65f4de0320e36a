gprmap_add_test(test_localize
  SOURCES test_localize.cpp
  DEPS gprmap::localize gprmap::pipeline)
