#pragma once
// ParNet, the keypoint network (private to detect; includes libtorch).
//
// Input: N x 2 x H x W (bscan_prep.h's image; H and W multiples of 32). A small YOLO-style
// backbone (Conv-BN-SiLU, residual blocks) with a top-down feature pyramid gives three output
// grids at strides 8, 16 and 32. Every cell and anchor (two per level) predicts, KAPAO-style,
// kOutputs values: objectness, box (t_x, t_y, t_w, t_h) and three keypoints (left end, apex,
// right end) as (v_x, v_y) each. Decoding (in grid units, cell (i, j), anchor A in grid units):
//   box centre = (2 sigma(t) - 0.5) + cell, box size = A (2 sigma(t))^2,
//   keypoint   = A (4 sigma(v) - 2) + cell,
// so a keypoint may lie up to two anchor sizes from its cell.

#include <torch/torch.h>

#include <array>
#include <vector>

#include "gprmap/nn/conv_block.h"

namespace gprmap::detect::parnet {

inline constexpr int kLevels = 3;
inline constexpr int kAnchorsPerLevel = 2;
inline constexpr int kKeypoints = 3;
inline constexpr int kOutputs = 1 + 4 + 2 * kKeypoints;
inline constexpr std::array<int, kLevels> kStrides = {8, 16, 32};
/// Anchor (width, height) in image pixels (columns = traces, rows), per level.
inline constexpr std::array<std::array<std::array<float, 2>, kAnchorsPerLevel>, kLevels>
    kAnchors_px = {{{{{12.f, 8.f}, {24.f, 14.f}}},
                    {{{44.f, 18.f}, {72.f, 28.f}}},
                    {{{110.f, 36.f}, {170.f, 56.f}}}}};
inline constexpr int kInputChannels = 2;
inline constexpr int kSizeMultiple = 32;

/// Convolution, batch normalization, SiLU (nn/conv_block.h).
inline nn::ConvBnAct ConvBnAct(int in, int out, int kernel, int stride) {
  return nn::ConvBnAct(in, out, kernel, stride, nn::Activation::kSilu);
}

/// Two 3x3 convolutions with a skip connection.
class ResidualImpl : public torch::nn::Module {
 public:
  explicit ResidualImpl(int channels);
  torch::Tensor forward(const torch::Tensor& x);

 private:
  nn::ConvBnAct a_{nullptr}, b_{nullptr};
};
TORCH_MODULE(Residual);

class ParNetImpl : public torch::nn::Module {
 public:
  ParNetImpl();
  /// Raw outputs per level: N x A x H_l x W_l x kOutputs (no activation applied).
  std::vector<torch::Tensor> forward(const torch::Tensor& image);

 private:
  torch::nn::Sequential stem_{nullptr}, stage3_{nullptr}, stage4_{nullptr}, stage5_{nullptr};
  nn::ConvBnAct lateral5_{nullptr}, lateral4_{nullptr}, smooth4_{nullptr}, smooth3_{nullptr};
  std::array<torch::nn::Conv2d, kLevels> heads_{nullptr, nullptr, nullptr};
};
TORCH_MODULE(ParNet);

}  // namespace gprmap::detect::parnet
