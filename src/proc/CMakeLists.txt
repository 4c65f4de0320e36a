gprmap_add_module(proc
  SOURCES chain.cpp step_registry.cpp filters.cpp spectral.cpp migration.cpp fft.cpp
  PUBLIC_DEPS gprmap::core
  PRIVATE_DEPS PkgConfig::FFTW3F)
