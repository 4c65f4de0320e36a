# GDAL (Debian's libgdal-dev): the GIS vector export writes GeoJSON and GeoPackage through OGR.
# Target GDAL::GDAL. Its tools (gdal-bin's ogrinfo) validate what the export writes in the tests.
find_package(GDAL CONFIG REQUIRED PATHS /usr/lib/x86_64-linux-gnu/cmake/gdal)
