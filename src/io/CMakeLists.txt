gprmap_add_module(io
  SOURCES gprmax_output.cpp radargram_image.cpp
  PUBLIC_DEPS gprmap::core
  PRIVATE_DEPS gprmap_hdf5 PNG::PNG)
