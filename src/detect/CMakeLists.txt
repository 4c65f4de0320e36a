gprmap_add_module(detect
  SOURCES hyperbola_fit.cpp
  PUBLIC_DEPS gprmap::core)
# GCC 12 reports false "may be used uninitialized" warnings inside Eigen's AVX-512 kernels
# (avx512fintrin.h) for the small dynamic least-squares solves of the fit.
set_source_files_properties(hyperbola_fit.cpp PROPERTIES COMPILE_OPTIONS "-Wno-maybe-uninitialized")
