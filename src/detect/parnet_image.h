#pragma once
// Between prepared B-scans and ParNet's tensors (private to detect; libtorch): cropping and
// padding the image to the network's size multiple, and decoding outputs to pixel candidates.

#include <torch/torch.h>

#include <array>
#include <vector>

#include "gprmap/detect/bscan_prep.h"

namespace gprmap::detect::parnet {

struct PaddedImage {
  torch::Tensor tensor;  ///< 2 x H x W, H and W multiples of 32, zero beyond the data
};

/// The window rows [row0, row0 + rows) x cols [col0, col0 + cols) of the image (parts outside the
/// image are zero), padded up to multiples of 32.
PaddedImage padImage(const PreparedBscan& b, int row0, int rows, int col0, int cols);

struct PixelCandidate {
  double cu = 0, cv = 0, w = 0, h = 0;  ///< box centre and size, pixels
  std::array<std::array<double, 2>, 3> keypoints{};
  double score = 0;
};

/// Every cell and anchor of image `index` of the batch whose objectness reaches the threshold.
std::vector<PixelCandidate> decode(const std::vector<torch::Tensor>& outputs, int64_t index,
                                   double score_threshold);

}  // namespace gprmap::detect::parnet
