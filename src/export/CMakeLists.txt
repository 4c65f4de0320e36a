gprmap_add_module(export
  SOURCES draco_export.cpp
  PUBLIC_DEPS gprmap::core gprmap::tiles
  PRIVATE_DEPS draco::draco)
