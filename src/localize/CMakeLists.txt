gprmap_add_module(localize
  SOURCES ascan_descriptor.cpp localizer.cpp
  PUBLIC_DEPS gprmap::core gprmap::tiles
  PRIVATE_DEPS gprmap::proc)
