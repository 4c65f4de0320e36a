# The C API of HDF5 (gprMax's output format); wrapped in src/io so no other module sees it.
find_package(HDF5 REQUIRED COMPONENTS C)
add_library(gprmap_hdf5 INTERFACE)
target_include_directories(gprmap_hdf5 INTERFACE ${HDF5_INCLUDE_DIRS})
target_link_libraries(gprmap_hdf5 INTERFACE ${HDF5_LIBRARIES})
target_compile_definitions(gprmap_hdf5 INTERFACE ${HDF5_DEFINITIONS})
