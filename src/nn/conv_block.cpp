#include "gprmap/nn/conv_block.h"

namespace gprmap::nn {

ConvBnActImpl::ConvBnActImpl(int in, int out, int kernel, int stride, Activation activation)
    : activation_(activation) {
  conv_ = register_module("conv", torch::nn::Conv2d(torch::nn::Conv2dOptions(in, out, kernel)
                                                        .stride(stride)
                                                        .padding(kernel / 2)
                                                        .bias(false)));
  bn_ = register_module("bn", torch::nn::BatchNorm2d(out));
}

torch::Tensor ConvBnActImpl::forward(const torch::Tensor& x) {
  const torch::Tensor y = bn_->forward(conv_->forward(x));
  return activation_ == Activation::kSilu ? torch::silu(y) : torch::relu(y);
}

}  // namespace gprmap::nn
