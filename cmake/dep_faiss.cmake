# FAISS (Debian's libfaiss-dev, a static library with OpenMP and the system BLAS): the
# approximate nearest-neighbour index over a tile's A-scan descriptors. Target "faiss"; only
# localize links it, privately.
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(faiss CONFIG REQUIRED PATHS /usr/lib/x86_64-linux-gnu/cmake/faiss)
