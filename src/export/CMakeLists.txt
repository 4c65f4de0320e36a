gprmap_add_module(export
  SOURCES draco_export.cpp gdal_support.cpp glb_container.cpp las_export.cpp mapped_objects.cpp
    tiles3d_export.cpp vector_export.cpp
  PUBLIC_DEPS gprmap::core gprmap::tiles
  PRIVATE_DEPS draco::draco GDAL::GDAL)
# GCC 12 reports false "may be used uninitialized" warnings inside Eigen's AVX-512 kernels
# (avx512fintrin.h) for the 2x2 eigen-solve of an object's principal direction.
set_source_files_properties(mapped_objects.cpp PROPERTIES COMPILE_OPTIONS "-Wno-maybe-uninitialized")
