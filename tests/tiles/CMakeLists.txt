gprmap_add_test(test_tiles
  SOURCES test_tile_store.cpp test_tile_files.cpp
  DEPS gprmap::tiles GeographicLib::GeographicLib octomap octomath)
