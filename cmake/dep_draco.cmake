# Draco (Debian's libdraco-dev): compressed point tiles for export. Target draco::draco.
find_package(draco CONFIG REQUIRED PATHS /usr/lib/x86_64-linux-gnu/cmake/draco)
