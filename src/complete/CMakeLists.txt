gprmap_add_module(complete
  SOURCES sparse_synthesis.cpp gprnet_model.cpp gprnet.cpp gprnet_training.cpp metrics.cpp
          primitives.cpp evaluation.cpp
  PUBLIC_DEPS gprmap::core gprmap::io gprmap::sim
  PRIVATE_DEPS gprmap::nn gprmap_pcl)
target_compile_definitions(gprmap_complete PRIVATE GPRMAP_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
