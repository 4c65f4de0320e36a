gprmap_add_module(survey
  SOURCES trajectory.cpp poses.cpp sparse_cloud.cpp classify.cpp run_tracking.cpp line_spacing.cpp
  PUBLIC_DEPS gprmap::core gprmap::detect
  PRIVATE_DEPS gprmap::io)
# GCC 12's false "may be used uninitialized" inside Eigen's AVX-512 kernels (as in detect).
set_source_files_properties(classify.cpp PROPERTIES COMPILE_OPTIONS "-Wno-maybe-uninitialized")
