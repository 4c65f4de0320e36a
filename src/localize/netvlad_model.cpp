#include "netvlad_model.h"

namespace gprmap::localize::netvlad {

ResidualBlockImpl::ResidualBlockImpl(int channels) {
  a_ = register_module("a", ConvBnRelu(channels, channels, 1));
  b_ = register_module(
      "b",
      torch::nn::Conv2d(torch::nn::Conv2dOptions(channels, channels, 3).padding(1).bias(false)));
  bn_ = register_module("bn", torch::nn::BatchNorm2d(channels));
}

torch::Tensor ResidualBlockImpl::forward(const torch::Tensor& x) {
  return torch::relu(x + bn_(b_(a_(x))));
}

NetVladNetImpl::NetVladNetImpl() {
  backbone_ = register_module(
      "backbone", torch::nn::Sequential(ConvBnRelu(2, 16, 1), ResidualBlock(16),
                                        ConvBnRelu(16, 32, 2), ResidualBlock(32),
                                        ConvBnRelu(32, kFeatures, 2), ResidualBlock(kFeatures)));
  assign_ = register_module("assign",
                            torch::nn::Conv2d(torch::nn::Conv2dOptions(kFeatures, kClusters, 1)));
  centres_ = register_parameter("centres", torch::randn({kClusters, kFeatures}) * 0.1);
}

torch::Tensor NetVladNetImpl::forward(const torch::Tensor& images) {
  const auto n = images.size(0);
  // A second input channel holds each row's depth (-1 at the top, 1 at the bottom), so that the
  // features, and hence the order-less NetVLAD sums, keep where along the trace a pattern is.
  const torch::Tensor depth = torch::linspace(-1.0, 1.0, images.size(2))
                                  .view({1, 1, images.size(2), 1})
                                  .expand({n, 1, images.size(2), images.size(3)});
  torch::Tensor x = backbone_->forward(torch::cat({images, depth}, 1));  // N x D x H x W
  x = torch::nn::functional::normalize(x, torch::nn::functional::NormalizeFuncOptions().dim(1));
  const torch::Tensor a = torch::softmax(assign_(x).view({n, kClusters, -1}), 1);  // N x K x P
  const torch::Tensor f = x.view({n, kFeatures, -1});                              // N x D x P
  // V(k) = sum_i a_k(i) x_i - c_k sum_i a_k(i)
  torch::Tensor v =
      torch::bmm(a, f.transpose(1, 2)) - centres_.unsqueeze(0) * a.sum(2).unsqueeze(2);
  v = torch::nn::functional::normalize(
      v, torch::nn::functional::NormalizeFuncOptions().dim(2));  // intra
  v = v.reshape({n, -1});
  return torch::nn::functional::normalize(v, torch::nn::functional::NormalizeFuncOptions().dim(1));
}

}  // namespace gprmap::localize::netvlad
