#pragma once
/// \file
/// The sparse cloud of a survey: one georeferenced point per detected hyperbola apex,
/// (x, y, z) = R_t (0, 0, -d) + P_t in the project CRS (z up, ellipsoidal), with the pose P_t, R_t
/// of the antennas at the apex trace and d the depth of the object's top below them.
///
/// Files: PLY (binary little-endian) and PCD (ASCII, v0.7), both with double x, y, z (UTM
/// coordinates need more than float32's 7 digits) and per point: class (uchar,
/// schemas/classes.json), confidence (float, 0..1), depth_m (float, below the ground surface),
/// line (int), trace (float, the apex trace), radius_m (float, NaN where the fit did not resolve
/// it), object (int, the linked group, classify.h). The header names the CRS ("crs EPSG:32631") and
/// the survey ("survey NAME").

#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "gprmap/core/crs.h"
#include "gprmap/detect/apex_classifier.h"
#include "gprmap/detect/detection.h"
#include "gprmap/survey/poses.h"

namespace gprmap::survey {

struct SparsePoint {
  Eigen::Vector3d position_P = Eigen::Vector3d::Zero();
  double depth_m = 0.0;  ///< of the object's top below the ground surface
  int class_id = 0;
  float confidence = 0.0f;
  int line = 0;
  double trace = 0.0;
  std::optional<double> radius_m;
  /// The apex classifier's probabilities (detect/apex_classifier.h; index = class id - 1); empty
  /// where none ran.
  std::vector<float> class_probability;
  int object = -1;  ///< the linked group it belongs to (classify.h); -1 before classification
  /// Whether the apex classifier classed it: a probability for every one of its classes.
  bool classedFromBscan() const {
    return class_probability.size() >= static_cast<std::size_t>(detect::kApexClasses);
  }
};

struct SparseCloud {
  ProjectedCrs crs{31, true};
  std::string survey_id;
  std::vector<SparsePoint> points;
};

/// Points of one line's detections, whose depths are below the ground surface with the antennas
/// `antenna_height_m` above it (as the detector gives them when told that height): the point lies
/// depth + height below the antennas' pose. `poses` has one pose per trace.
/// Classes are left at 0 (soil) for a classifier to set (classify.h). Detections whose apex lies
/// outside the line are skipped.
std::vector<SparsePoint> pointsFromDetections(const std::vector<detect::Detection>& detections,
                                              const std::vector<Pose>& poses, int line,
                                              double antenna_height_m);

/// The pose at a fractional trace: positions linear, rotations slerped between the neighbours.
Pose poseAtTrace(const std::vector<Pose>& poses, double trace);

/// Writes the cloud atomically as PLY or PCD (by the extension .ply/.pcd); throws ConfigError for
/// another extension and IoError if the file cannot be written.
void writeSparseCloud(const SparseCloud& cloud, const std::filesystem::path& path);

}  // namespace gprmap::survey
