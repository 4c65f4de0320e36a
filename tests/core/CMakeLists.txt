gprmap_add_test(test_core SOURCES test_core.cpp DEPS gprmap::core)
