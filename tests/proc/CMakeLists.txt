gprmap_add_test(test_proc_migration SOURCES test_migration.cpp DEPS gprmap::proc gprmap::io)
