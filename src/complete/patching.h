#pragma once
// Patches of a sparse cloud for GPRNet (private to complete): which points a patch sees and how
// they are normalized. Shared by training and inference so that both cut patches the same way.

#include <Eigen/Core>
#include <cmath>
#include <utility>
#include <vector>

#include "gprmap/complete/gprnet.h"
#include "gprmap/core/random.h"

namespace gprmap::complete {

/// Depth below the ground surface that the patch frame puts at z = 0 [m].
inline constexpr double kReferenceDepth_m = 0.6;

/// A patch's frame: normalized = R(-yaw) ((x, y) - centre, z - z_centre) / kNormalization_m, with
/// z_centre the mean ground height of the patch's apexes less kReferenceDepth_m.
struct PatchFrame {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double z_centre = 0.0;
  double yaw = 0.0;

  Eigen::Vector3d toLocal(const Eigen::Vector3d& p) const {
    const double c = std::cos(yaw), s = std::sin(yaw);
    const double dx = p.x() - centre.x(), dy = p.y() - centre.y();
    return Eigen::Vector3d(c * dx + s * dy, -s * dx + c * dy, p.z() - z_centre) / kNormalization_m;
  }
  Eigen::Vector3d toWorld(const Eigen::Vector3d& q) const {
    const double c = std::cos(yaw), s = std::sin(yaw);
    const Eigen::Vector3d m = q * kNormalization_m;
    return {centre.x() + c * m.x() - s * m.y(), centre.y() + s * m.x() + c * m.y(),
            z_centre + m.z()};
  }
};

/// Half sides of the core and the crop in normalized units.
inline constexpr double kCoreHalf = 0.5 * kCore_m / kNormalization_m;
inline constexpr double kCropHalf = 0.5 * kCrop_m / kNormalization_m;
/// A training patch is kept only with an input point within this margin of its core [normalized].
inline constexpr double kCoreMargin = 0.1 / kNormalization_m;

inline bool inSquare(const Eigen::Vector3d& local, double half) {
  return std::fabs(local.x()) <= half && std::fabs(local.y()) <= half;
}

/// The network's `slots` input points of a patch of `members` points (members > 0): indices into
/// the members, shuffled by `rng` and repeated cyclically, so that each member is seen at least
/// once when they fit (max-pooling makes the repeats harmless).
inline std::vector<std::size_t> inputSlots(std::size_t members, int slots, Rng& rng) {
  std::vector<std::size_t> order(members);
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  for (std::size_t k = order.size(); k > 1; --k)
    std::swap(order[k - 1],
              order[static_cast<std::size_t>(rng.integer(0, static_cast<int>(k) - 1))]);
  std::vector<std::size_t> out(static_cast<std::size_t>(slots));
  for (std::size_t s = 0; s < out.size(); ++s) out[s] = order[s % order.size()];
  return out;
}

}  // namespace gprmap::complete
