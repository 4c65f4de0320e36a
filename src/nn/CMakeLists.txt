gprmap_add_module(nn
  SOURCES threads.cpp checkpoint.cpp conv_block.cpp
  PUBLIC_DEPS gprmap::core torch)
