gprmap_add_module(io
  SOURCES gprmax_output.cpp gprmax_child_read.cpp radargram_image.cpp gpr_file.cpp byte_reader.cpp nmea.cpp
          dzt_reader.cpp dt1_reader.cpp mala_reader.cpp segy.cpp point_cloud.cpp
  PUBLIC_DEPS gprmap::core
  PRIVATE_DEPS gprmap_hdf5 gprmap_opencv)
