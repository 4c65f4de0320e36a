#pragma once
/// \file
/// Simulated surveys: a plan (`schemas/survey_plan.schema.json`) of lines over a scene, each line
/// simulated as a 2D model (survey_line.h), written as a survey folder:
///
///   SURVEY_DIR/manifest.json          what is here (lines, files, plan, scene, gprmap version)
///   SURVEY_DIR/scene.json, plan.json  the inputs, as used
///   SURVEY_DIR/line_NNN.out           B-scan, gprMax merged HDF5 layout, Tx/Rx positions per trace
///                                     in the scene frame (/srcs/src1/Positions,
///                                     /rxs/rx1/Positions)
///   SURVEY_DIR/line_NNN.csv           trajectory: trace, time_s, x_m, y_m, z_m (scene frame, the
///                                     Tx-Rx midpoint), latitude_deg, longitude_deg, height_m,
///                                     heading_deg
///   SURVEY_DIR/line_NNN_truth.json    ground truth hyperbolas of the line (ground_truth.h)
///   SURVEY_DIR/objects_dense.ply      every object's surface, points 1 cm apart, class + instance
///   SURVEY_DIR/apexes_sparse.ply      the reflection points at the apexes of all lines: the
///                                     sparse cloud a perfect detector would give
///
/// Every file is written atomically; the manifest last.

#include <filesystem>
#include <string>
#include <vector>

#include "gprmap/core/geodesy.h"
#include "gprmap/core/progress.h"
#include "gprmap/sim/ground_truth.h"
#include "gprmap/sim/scene.h"
#include "gprmap/sim/survey_line.h"

namespace gprmap::sim {

struct SurveyPlan {
  std::vector<LineSpec> lines;  ///< explicit lines and the expanded grid
  AntennaSpec antenna;
  LineModelOptions model;
  double trace_spacing_m = 0.02;
  int samples = 0;  ///< samples per trace after resampling; 0 = keep the FDTD time step
  Geodetic anchor;
  double heading_deg = 0.0;  ///< azimuth of the scene's +x axis

  /// Reads and validates a plan (schema, then lines against the scene).
  static SurveyPlan load(const std::filesystem::path& path, const Scene& scene);
  static SurveyPlan fromJson(const nlohmann::json& doc, const Scene& scene,
                             const std::string& what);
  /// The default plan covering a scene: lines both ways every `spacing_m` (0: a quarter of the
  /// scene's shorter side, at least 0.25 m), from 0.2 m inside the edges; 800 MHz, 25 ns.
  static nlohmann::json defaultPlanJson(const Scene& scene, double spacing_m = 0.0);

  /// Geodetic position of a scene-frame point.
  Geodetic toGeodetic(const Eigen::Vector3d& scene_point) const;
};

struct SurveySimulationOptions {
  /// kFull: one 2D FDTD run per trace. kFast: the exploding-reflector model, one run per line
  /// (explodingReflectorModel; its departure from kFull is measured in BENCHMARKS.md).
  enum class Mode { kFull, kFast };
  Mode mode = Mode::kFull;
  int threads = 0;  ///< full mode: the traces of a line run in parallel; fast mode: its lines
};

/// Simulates every line of `plan` and writes the survey folder, staged (core/staged_folder.h):
/// it appears whole once every line is written, replacing an earlier survey there (a folder
/// holding a manifest.json) or an empty folder; any other existing folder is refused. `progress`,
/// if given, counts traces (its total should be the plan's traces) and may cancel. Returns the
/// number of traces.
std::size_t simulateSurvey(const Scene& scene, const SurveyPlan& plan,
                           const nlohmann::json& plan_json, const std::filesystem::path& folder,
                           const SurveySimulationOptions& options, Progress* progress = nullptr);

/// The ground truth of every line of a survey folder computed again from its scene.json and
/// plan.json, without simulating (`gprmap dataset relabel`: for data made before a change of
/// ground_truth.h). Throws where the folder's manifest, scene or plan are unreadable or disagree
/// (another line count, another trace count).
struct SurveyTruth {
  std::filesystem::path folder;
  std::vector<std::string> files;  ///< each line's truth file, relative to the folder
  std::vector<std::vector<HyperbolaTruth>> lines;
  double pulse_delay_ns = 0.0;
  std::size_t hyperbolas() const {
    std::size_t n = 0;
    for (const auto& l : lines) n += l.size();
    return n;
  }
};
SurveyTruth surveyTruth(const std::filesystem::path& folder);
/// Writes each line's truth file and apexes_sparse.ply (atomically, file by file).
void writeSurveyTruth(const SurveyTruth& truth);

}  // namespace gprmap::sim
