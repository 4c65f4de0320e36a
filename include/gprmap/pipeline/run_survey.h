#pragma once
/// \file
/// The main job: a survey folder in, a fused tile store out. Every line is read, prepared and
/// searched for hyperbolas (detect), every apex placed in the project CRS with the line's poses
/// (survey: (x, y, z) = R_t (0, 0, -d) + P_t), the points classified by linking them across lines,
/// and the survey fused into the store (tiles), replacing an earlier ingest of the same survey.
/// Everything is read and checked before the store is touched: bad input leaves it unchanged.

#include <filesystem>
#include <map>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>

#include "gprmap/core/crs.h"
#include "gprmap/core/progress.h"
#include "gprmap/detect/detector.h"
#include "gprmap/survey/classify.h"
#include "gprmap/survey/poses.h"
#include "gprmap/tiles/tile_store.h"

namespace gprmap::pipeline {

struct RunOptions {
  /// "classical" | "parnet" | "truth" (a simulated survey's ground-truth hyperbolas: an oracle
  /// detector, to measure the mapping apart from detection).
  std::string method = "parnet";
  detect::DetectorOptions detector;
  /// Depths from the survey's velocity, pooled from the fits of all its lines ("survey",
  /// detect::applySurveyVelocity), or from each line's ("line"); a given velocity
  /// (detector.fit.velocity_m_per_ns) overrides both.
  std::string velocity_from = "survey";
  std::string survey_id;            ///< empty: the survey folder's name
  std::optional<ProjectedCrs> crs;  ///< for a new store; empty: the UTM zone of the first position
  /// Tile and cell sides of a new store (absent: tiles::TilingScheme's defaults); an existing
  /// store's must be the ones given (ConfigError otherwise), as its CRS must be `crs`.
  std::optional<double> tile_size_m, voxel_size_m;
  tiles::FusionOptions fusion;
  /// A survey already in the store under the same id from another folder is replaced (else that
  /// is a ConfigError before any work; the same folder again always replaces its earlier ingest).
  bool replace_other_source = false;
  survey::PoseOptions poses;
  survey::LinkClassifierOptions classify;
  /// Override what the survey folder says (survey_folder.h).
  std::optional<double> antenna_height_m, time_zero_ns, offset_m, trace_spacing_m;
  /// Completion before fusion: "gprnet" (GPRNet, complete/gprnet.h: the store holds dense,
  /// labelled object surfaces), "primitives" (the PCL baseline) or "none" (the apexes alone, with
  /// the link classifier's classes).
  std::string complete = "gprnet";
  std::filesystem::path gprnet_weights;  ///< empty: models/gprnet.pt
  /// Keep every trace's A-scan descriptor in the store, for the localizer: "netvlad" (the learned
  /// descriptor, localize/netvlad.h), "correlation" (the non-learned baseline,
  /// localize/ascan_descriptor.h) or "none".
  std::string descriptors = "netvlad";
  std::filesystem::path netvlad_weights;  ///< empty: models/netvlad.pt
  std::filesystem::path output_folder;    ///< report.json and sparse.ply; empty: STORE/runs/<id>
  void validate() const;                  ///< throws ConfigError
};

struct StageTimes {
  double read_s = 0, detect_s = 0, describe_s = 0, georeference_s = 0, classify_s = 0,
         complete_s = 0, fuse_s = 0;
};

struct RunReport {
  std::string survey_id;
  std::string crs;
  std::size_t lines = 0, traces = 0, detections = 0, descriptors = 0;
  /// The ids of the lines whose every sample is zero (nothing recorded): neither detected nor
  /// described, the others mapped as usual.
  std::vector<int> silent_lines;
  std::string descriptor_kind;                     ///< of the descriptors kept; empty without
  std::optional<double> survey_velocity_m_per_ns;  ///< where the depths came from it
  std::string completion;                          ///< the method used
  std::size_t dense_points = 0;  ///< completed points fused (0 without completion)
  /// The survey's parallel-line spacing (survey/line_spacing.h), where it has parallel lines, and
  /// the corroboration radius completion used from it (0: none).
  std::optional<double> line_spacing_m;
  double corroboration_radius_m = 0.0;
  /// Every class from the apex classifier (lines farther apart than kSparseLineSpacing_m,
  /// survey::LinkClassifierOptions::apex_classes_for_all).
  bool classes_from_apexes = false;
  std::map<std::string, int> objects_per_class;        ///< linked objects by class name
  std::map<std::string, std::size_t> cells_per_class;  ///< the store's occupied cells afterwards
  tiles::IngestReport ingest;
  StageTimes times;
  std::filesystem::path sparse_cloud, report_file;
  nlohmann::json toJson() const;
};

/// Runs the job. `progress` (if given) counts lines and may cancel before the store is written.
/// Throws IoError, FormatError (naming the file), ConfigError, StoreLockedError.
RunReport runSurvey(const std::filesystem::path& survey_folder, const std::filesystem::path& store,
                    const RunOptions& options, Progress* progress = nullptr);

}  // namespace gprmap::pipeline
