#include "gprmap/localize/descriptor_whitening.h"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>

#include "gprmap/core/error.h"

namespace gprmap::localize {

DescriptorWhitening DescriptorWhitening::estimate(
    const std::vector<const std::vector<float>*>& vectors, double epsilon,
    std::size_t max_samples) {
  if (vectors.size() < 2)
    throw ConfigError(
        fmt::format("whitening needs at least 2 descriptors, got {}", vectors.size()));
  if (!(epsilon > 0.0 && epsilon <= 1.0))
    throw ConfigError(fmt::format("whitening epsilon must be in (0, 1], got {}", epsilon));
  const std::size_t dim = vectors.front()->size();
  const std::size_t n = std::min(vectors.size(), std::max<std::size_t>(max_samples, 2));
  Eigen::MatrixXd x(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(dim));
  for (std::size_t i = 0; i < n; ++i) {
    const std::vector<float>& v = *vectors[i * vectors.size() / n];
    if (v.size() != dim)
      throw ConfigError(fmt::format("whitening: descriptors of {} and {} values", dim, v.size()));
    for (std::size_t j = 0; j < dim; ++j)
      x(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = v[j];
  }
  const Eigen::VectorXd mean = x.colwise().mean().transpose();
  x.rowwise() -= mean.transpose();
  const Eigen::MatrixXd covariance = x.transpose() * x / static_cast<double>(n);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(covariance);
  const double floor = epsilon * std::max(eigen.eigenvalues().maxCoeff(), 1e-30);
  const Eigen::VectorXd scale = (eigen.eigenvalues().array().max(0.0) + floor).rsqrt();
  DescriptorWhitening w;
  w.mean_ = mean.cast<float>();
  w.matrix_ = (scale.asDiagonal() * eigen.eigenvectors().transpose()).cast<float>();
  return w;
}

std::vector<float> DescriptorWhitening::apply(const std::vector<float>& x) const {
  if (x.size() != dim())
    throw ConfigError(
        fmt::format("whitening: a descriptor of {} values, the map's {}", x.size(), dim()));
  const Eigen::VectorXf y =
      matrix_ * (Eigen::Map<const Eigen::VectorXf>(x.data(), mean_.size()) - mean_);
  const float norm = y.norm();
  std::vector<float> out(y.data(), y.data() + y.size());
  if (norm > 0.0f)
    for (float& v : out) v /= norm;
  return out;
}

bool isLearnedDescriptorKind(const std::string& kind) { return kind.rfind("netvlad/", 0) == 0; }

}  // namespace gprmap::localize
