gprmap_add_test(test_core SOURCES test_core.cpp DEPS gprmap::core)
gprmap_add_test(test_core_json_schema SOURCES test_json_schema.cpp DEPS gprmap::core GTest::gmock)
gprmap_add_test(test_core_output_folders SOURCES test_output_folders.cpp DEPS gprmap::core)
