gprmap_add_test(test_detect SOURCES test_detect.cpp DEPS gprmap::detect)
