gprmap_add_test(test_sim_gprmax_agreement SOURCES test_gprmax_agreement.cpp DEPS gprmap::sim)
