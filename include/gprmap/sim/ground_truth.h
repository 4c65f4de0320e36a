#pragma once
/// \file
/// Ground truth of a simulated line, from geometry (never from the radar data): for every object
/// the line's plane cuts, the hyperbola its reflection draws in the B-scan.
///
/// Travel times follow straight rays from the antennas to the object's cross-section in the line
/// plane (the part the 2D simulation sees), with the air part at c and the soil part at the mean
/// index sqrt(eps_r) along the ray of the soil's index averaged over about a wavelength (the
/// model's heterogeneous permittivity and layers, which the simulated waves cross and average over
/// their Fresnel zone; to first order a smooth field's travel time is the straight ray's). The
/// velocity reported is the soil's over the column above the object's top, c / mean sqrt(eps_r)
/// there. Times are two-way travel times from the moment the
/// pulse leaves the Tx (the Ricker peak, at sqrt(2) / f after the simulation's time zero).
/// The apex is the trace of shortest time (fractional: a parabola through the minimum and its
/// neighbours). The ends are where the reflection leaves the time window or its amplitude, modelled
/// by 2D spreading 1 / sqrt(path) and the soil's attenuation, falls below `kEndAmplitude` of the
/// apex's, or the line ends.

#include <string>
#include <vector>

#include "gprmap/io/point_cloud.h"
#include "gprmap/sim/scene.h"
#include "gprmap/sim/survey_line.h"

namespace gprmap::sim {

/// Relative amplitude at which a hyperbola's ends are placed.
inline constexpr double kEndAmplitude = 0.1;

struct HyperbolaTruth {
  int object = -1;  ///< index into Scene::objects
  std::string object_id;
  int class_id = 0;
  /// Fractional trace index: the middle of the traces whose time lies within a twentieth of a
  /// period of the earliest (a hyperbola's vertex; the middle of a flat reflector's top).
  double apex_trace = 0.0;
  /// False where those traces reach the line's first or last one: the apex lies at or beyond the
  /// line's end, and the data shows only a flank.
  bool apex_in_line = true;
  double apex_time_ns = 0.0;
  double left_trace = 0.0, left_time_ns = 0.0;
  double right_trace = 0.0, right_time_ns = 0.0;
  /// Bounding box in (trace, time): [left, right] x [apex time, latest end time].
  double box_trace_min = 0.0, box_trace_max = 0.0, box_time_min_ns = 0.0, box_time_max_ns = 0.0;
  /// Two-way time of the reflection at every trace of the line [ns] (also outside the ends).
  std::vector<double> curve_time_ns;
  double velocity_m_per_ns = 0.0;  ///< of the soil at the object
  /// Fractional trace of the object's top (the apex of the times at the column's velocity alone,
  /// by the same convention): where the object is along the line; apex_trace is where the data's
  /// apex is, a few traces away in a heterogeneous soil.
  double object_trace = 0.0;
  /// Scene point of the reflection at the apex, from the times at the column's velocity alone
  /// (where the object is: its top, whatever the field does to the times and to the B-scan's
  /// apex above).
  Eigen::Vector3d apex_point_m = Eigen::Vector3d::Zero();
};

/// Hyperbolas of every object the line model's plane cuts; `time_window_ns` is the longest travel
/// time recorded (the B-scan's window less the pulse's delay).
std::vector<HyperbolaTruth> lineGroundTruth(const Scene& scene, const LineModel& line,
                                            double time_window_ns);

nlohmann::json toJson(const std::vector<HyperbolaTruth>& truth);

/// The dense ground truth of a scene: points on every object's outer surface about `spacing_m`
/// apart, in the scene frame, labelled with the object's class and index (instance).
std::vector<io::LabelledPoint> objectSurfacePoints(const Scene& scene, double spacing_m);

}  // namespace gprmap::sim
