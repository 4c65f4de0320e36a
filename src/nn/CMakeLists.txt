gprmap_add_module(nn
  SOURCES threads.cpp checkpoint.cpp conv_block.cpp shipped_weights.cpp
  PUBLIC_DEPS gprmap::core torch)
# Where the shipped weights live (models/ of the source tree; $GPRMAP_MODELS_DIR overrides).
target_compile_definitions(gprmap_nn PRIVATE GPRMAP_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
