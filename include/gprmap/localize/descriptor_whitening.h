#pragma once
/// \file
/// PCA whitening of learned descriptors with a map's own statistics: a descriptor x becomes
/// W (x - mean), renormalized, where mean and W = (Lambda + epsilon max(Lambda))^(-1/2) U^T come
/// from the eigen-decomposition U Lambda U^T of the covariance of the map's records. Directions in
/// which all places of the map vary together (what a scene's soil and texture make common to
/// every trace) are damped, the rare ones that tell places apart are raised: the usual last step
/// of NetVLAD retrieval. Learned on the map rather than on the training scenes, since it is the
/// map's places that have to be told apart (models/netvlad.md measured both).

#include <Eigen/Core>
#include <string>
#include <vector>

namespace gprmap::localize {

class DescriptorWhitening {
 public:
  /// From `vectors` (evenly subsampled to at most `max_samples`); `epsilon` regularizes the
  /// smallest eigenvalues. Throws ConfigError for fewer than two vectors, unequal lengths or an
  /// epsilon outside (0, 1].
  static DescriptorWhitening estimate(const std::vector<const std::vector<float>*>& vectors,
                                      double epsilon = 0.01, std::size_t max_samples = 8192);
  /// W (x - mean), scaled to unit norm (zero stays zero). Throws ConfigError for another length.
  std::vector<float> apply(const std::vector<float>& x) const;
  std::size_t dim() const { return static_cast<std::size_t>(mean_.size()); }

 private:
  Eigen::VectorXf mean_;
  Eigen::MatrixXf matrix_;
};

/// Whether descriptors of this kind are learned (NetVLAD's "netvlad/..."), hence whitened before
/// matching; the correlation descriptors are matched as they are.
bool isLearnedDescriptorKind(const std::string& kind);

}  // namespace gprmap::localize
