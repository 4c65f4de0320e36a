#pragma once
/// \file
/// Simulated lines with their ground-truth hyperbolas, for training and evaluating detectors:
/// every line of a survey folder (sim/survey.h), or of every survey of a data set folder
/// (`gprmap dataset make`, dataset.json).

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "gprmap/core/radargram.h"
#include "gprmap/detect/bscan_prep.h"
#include "gprmap/detect/detection.h"

namespace gprmap::detect {

struct HyperbolaLabel {
  ImagePoint left, apex, right;  ///< on the data's time axis
  TraceTimeBox box;
  int class_id = 0;
  std::string object;              ///< the scene object's id (one per object across lines)
  double velocity_m_per_ns = 0.0;  ///< of the soil at the object
  double depth_m = 0.0;            ///< of the object's top (apex_point_m) below the ground surface
  double x_m = 0.0;                ///< the object's top along the line (truth's object_trace)
  /// False where the apex lies at or beyond the line's end (the data shows only a flank).
  bool apex_in_line = true;
  /// The reflection's time at every trace of the line (ground truth), on the data's time axis.
  std::vector<ImagePoint> curve;
};

/// The part of a label within `moveout_ns` of its apex time: the contiguous run of its curve
/// around the apex that has not fallen more than that, with the run's ends as the left and right
/// keypoints and the box around it. Far down the flanks a reflection fades into the clutter, so
/// the labelled ends (where the geometric amplitude falls off) are not what the data shows; the
/// near-apex shape is. Returns the label unchanged when it has no curve.
HyperbolaLabel nearApexPart(const HyperbolaLabel& label, double moveout_ns);

struct LabelledLine {
  std::filesystem::path bscan;
  Radargram radargram;
  double time_zero_ns = 0.0;      ///< the pulse's departure on the data's time axis
  double antenna_height_m = 0.0;  ///< above the ground surface
  std::string soil;
  std::vector<HyperbolaLabel> hyperbolas;
};

/// One survey of a data set: its folder, and the scene's seed and soil from dataset.json.
struct DatasetSurvey {
  std::filesystem::path folder;
  std::uint64_t seed = 0;  ///< 0 for a lone survey folder
  std::string soil;        ///< empty for a lone survey folder
};
/// The surveys of a data set folder (dataset.json) or the survey folder itself (manifest.json);
/// `dataset_seed` gets the data set's seed (0 for a lone survey). Throws IoError for a folder that
/// is neither, FormatError for a malformed index.
std::vector<DatasetSurvey> datasetSurveys(const std::filesystem::path& folder,
                                          std::uint64_t* dataset_seed = nullptr);

/// Lines of a survey folder (manifest.json) or of a data set folder (dataset.json). Throws
/// IoError / FormatError naming the file for anything missing or malformed, and FormatError for a
/// folder that holds no lines.
std::vector<LabelledLine> loadLabelledLines(const std::filesystem::path& folder);

/// The line's dominant frequency [Hz]: its antenna's, else the spectrum's peak (bscan_prep.h).
double lineFrequency_hz(const LabelledLine& line);

/// How a labelled line is prepared for detection: with its known time zero and antenna height,
/// and its trace spacing (2 cm where the file has none).
BscanPrepOptions prepOptions(const LabelledLine& line);

}  // namespace gprmap::detect
