#include "gprmap/nn/shipped_weights.h"

#include <cstdlib>

namespace gprmap::nn {

std::filesystem::path shippedWeights(const std::string& file) {
  if (const char* dir = std::getenv("GPRMAP_MODELS_DIR")) return std::filesystem::path(dir) / file;
  return std::filesystem::path(GPRMAP_MODELS_DIR) / file;
}

}  // namespace gprmap::nn
