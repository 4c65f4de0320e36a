gprmap_add_test(test_sim_gprmax_input SOURCES test_gprmax_input.cpp DEPS gprmap::sim GTest::gmock)
gprmap_add_test(test_sim_waveform SOURCES test_waveform.cpp DEPS gprmap::sim)
gprmap_add_test(test_sim_fdtd_physics SOURCES test_fdtd_physics.cpp DEPS gprmap::sim)
gprmap_add_test(test_sim_gprmax_agreement SOURCES test_gprmax_agreement.cpp DEPS gprmap::sim)
