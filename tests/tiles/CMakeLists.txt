gprmap_add_test(test_tiles
  SOURCES test_tile_store.cpp test_tile_files.cpp test_store_verify.cpp
  DEPS gprmap::tiles GeographicLib::GeographicLib octomap octomath)
