# FFTW3, single precision (Debian's libfftw3-dev ships fftw3f and its pkg-config file).
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3F REQUIRED IMPORTED_TARGET fftw3f)
