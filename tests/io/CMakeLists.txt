gprmap_add_test(test_io_gprmax_output SOURCES test_gprmax_output.cpp DEPS gprmap::io gprmap_hdf5)
gprmap_add_test(test_io_radargram_image SOURCES test_radargram_image.cpp DEPS gprmap::io)
gprmap_add_test(test_io_gpr_readers SOURCES test_gpr_readers.cpp DEPS gprmap::io)
gprmap_add_test(test_io_point_cloud SOURCES test_point_cloud.cpp DEPS gprmap::io)
