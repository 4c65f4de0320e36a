# zlib (Debian zlib1g-dev, which libdraco-dev and libopenvdb-dev bring): CRC-32 checksums of the
# store's files and of network weights (core/file_checksum.h). Target ZLIB::ZLIB.
find_package(ZLIB REQUIRED)
