#pragma once
/// \file
/// One pose per trace from a trajectory: positions interpolated linearly, rotations by slerp, the
/// antenna placed by a lever arm. Frames as in trajectory.h.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "gprmap/survey/trajectory.h"

namespace gprmap::survey {

/// Pose of the antennas' midpoint at one trace: x_P = R_P_B * x_B + position_P.
struct Pose {
  Eigen::Vector3d position_P = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_P_B = Eigen::Quaterniond::Identity();
};

struct PoseOptions {
  /// From the trajectory's reference point (the GNSS antenna) to the GPR antennas' midpoint, in the
  /// body frame [m]: forward, left, up.
  Eigen::Vector3d lever_arm_B_m = Eigen::Vector3d::Zero();
  /// For trajectories keyed by time only: the time between traces [s], trace 0 at the first
  /// sample's time. Ignored when the samples carry trace indices.
  std::optional<double> trace_interval_s;
  /// How far (in traces) a trajectory may fall short of either end of the line and still be used
  /// (the nearest pose is held).
  double end_tolerance_traces = 0.5;
  void validate() const;  ///< throws ConfigError
};

/// Poses for traces 0..traces-1. Throws FormatError naming `what` (the line) and the trajectory
/// when the trajectory is shorter than the line, its keys are not strictly increasing, it has
/// fewer than two samples, or a time-keyed trajectory comes without a trace interval.
std::vector<Pose> posesPerTrace(const Trajectory& trajectory, std::size_t traces,
                                const PoseOptions& options, const std::string& what);

}  // namespace gprmap::survey
