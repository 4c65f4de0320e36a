# OpenVDB (Debian's libopenvdb-dev) for the tile files. TBB's own config comes first: OpenVDB's
# FindTBB otherwise defines TBB targets that PCL's later find_package trips over.
find_package(TBB CONFIG REQUIRED)
list(APPEND CMAKE_MODULE_PATH /usr/lib/x86_64-linux-gnu/cmake/OpenVDB)
find_package(OpenVDB REQUIRED)
