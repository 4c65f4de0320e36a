gprmap_add_module(nn
  SOURCES threads.cpp checkpoint.cpp
  PUBLIC_DEPS gprmap::core torch)
