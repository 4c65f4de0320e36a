gprmap_add_test(test_proc_migration SOURCES test_migration.cpp DEPS gprmap::proc gprmap::io)
gprmap_add_test(test_proc_filters SOURCES test_filters.cpp DEPS gprmap::proc)
gprmap_add_test(test_proc_chain SOURCES test_chain.cpp DEPS gprmap::proc gprmap::io GTest::gmock)
