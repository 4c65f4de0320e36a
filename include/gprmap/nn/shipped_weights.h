#pragma once
/// \file
/// Where the weights shipped with gprmap live: models/ of the source tree, or $GPRMAP_MODELS_DIR
/// when set. No libtorch header here.

#include <filesystem>
#include <string>

namespace gprmap::nn {

/// `file` (for example "parnet.pt") in $GPRMAP_MODELS_DIR, else in the source tree's models/.
std::filesystem::path shippedWeights(const std::string& file);

}  // namespace gprmap::nn
