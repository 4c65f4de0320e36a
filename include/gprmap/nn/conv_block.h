#pragma once
/// \file
/// The convolution block the networks share: a 2D convolution without bias ("same" padding),
/// batch normalization and an activation. Submodules "conv" and "bn", so weights files name
/// their parameters "<block>.conv.weight", "<block>.bn.running_mean", ... Includes libtorch: for
/// the networks' private model files only.

#include <torch/torch.h>

namespace gprmap::nn {

enum class Activation { kRelu, kSilu };

class ConvBnActImpl : public torch::nn::Module {
 public:
  ConvBnActImpl(int in, int out, int kernel, int stride, Activation activation);
  torch::Tensor forward(const torch::Tensor& x);

 private:
  torch::nn::Conv2d conv_{nullptr};
  torch::nn::BatchNorm2d bn_{nullptr};
  Activation activation_;
};
TORCH_MODULE(ConvBnAct);

}  // namespace gprmap::nn
