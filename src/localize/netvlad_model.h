#pragma once
// The NetVLAD descriptor network (private to localize; includes libtorch).
//
// Input: N x 1 x 64 x 16, a back-projection image of an A-scan (rows: depth, columns: lateral
// offset), to which the network adds a second channel holding each row's depth (CoordConv: the
// NetVLAD sums below are order-less, and without it the features would not say where along the
// trace a pattern lies; with it wet clay's recall@1 went from 0.78 to 0.85). A small ResNet-style
// CNN (Conv-BN-ReLU stem, residual blocks, two stride-2 stages) gives D = 32 channel features on a
// 16 x 4 grid; NetVLAD aggregates them over K = 8 clusters: soft assignment a_k(i) = softmax_k(w_k
// . x_i + b_k) by a 1x1 convolution, residuals V(k) = sum_i a_k(i) (x_i - c_k), intra-normalization
// of each V(k), flattening and L2 normalization: a K x D = 256 value descriptor whose dot products
// are cosine similarities.

#include <torch/torch.h>

#include "gprmap/nn/conv_block.h"

namespace gprmap::localize::netvlad {

inline constexpr int kImageDepth = 64;
inline constexpr int kImageWidth = 16;
inline constexpr int kFeatures = 32;
inline constexpr int kClusters = 8;
inline constexpr int kDescriptor = kFeatures * kClusters;

/// Convolution (3x3), batch normalization, ReLU (nn/conv_block.h).
inline nn::ConvBnAct ConvBnRelu(int in, int out, int stride) {
  return nn::ConvBnAct(in, out, 3, stride, nn::Activation::kRelu);
}

class ResidualBlockImpl : public torch::nn::Module {
 public:
  explicit ResidualBlockImpl(int channels);
  torch::Tensor forward(const torch::Tensor& x);

 private:
  nn::ConvBnAct a_{nullptr};
  torch::nn::Conv2d b_{nullptr};
  torch::nn::BatchNorm2d bn_{nullptr};
};
TORCH_MODULE(ResidualBlock);

class NetVladNetImpl : public torch::nn::Module {
 public:
  NetVladNetImpl();
  /// N x 1 x kImageDepth x kImageWidth -> N x kDescriptor, unit rows.
  torch::Tensor forward(const torch::Tensor& images);

 private:
  torch::nn::Sequential backbone_{nullptr};
  torch::nn::Conv2d assign_{nullptr};
  torch::Tensor centres_;
};
TORCH_MODULE(NetVladNet);

}  // namespace gprmap::localize::netvlad
