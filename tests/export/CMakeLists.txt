gprmap_add_test(test_export
  SOURCES test_draco.cpp test_las.cpp test_tiles3d.cpp test_vector_export.cpp
  DEPS gprmap::export gprmap::tiles GDAL::GDAL GeographicLib::GeographicLib)
