gprmap_add_module(complete
  SOURCES apex_lines.cpp corroboration.cpp dense_cloud.cpp sparse_synthesis.cpp gprnet_model.cpp gprnet.cpp gprnet_training.cpp metrics.cpp pcl_points.cpp
          primitives.cpp evaluation.cpp
  PUBLIC_DEPS gprmap::core gprmap::io gprmap::sim
  PRIVATE_DEPS gprmap::nn gprmap_pcl)
# GCC 12 warns falsely inside Eigen's SelfAdjointEigenSolver with AVX-512 (as in detect, survey).
set_source_files_properties(primitives.cpp PROPERTIES COMPILE_OPTIONS "-Wno-maybe-uninitialized")
