#include "gprmap/pipeline/detected_completion.h"

#include <fmt/format.h>

#include <memory>
#include <nlohmann/json.hpp>

#include "gprmap/core/atomic_file.h"
#include "gprmap/core/csv_table.h"
#include "gprmap/core/error.h"
#include "gprmap/core/json_schema.h"
#include "gprmap/core/options.h"
#include "gprmap/core/staged_folder.h"
#include "gprmap/core/version.h"
#include "gprmap/detect/labelled_lines.h"
#include "gprmap/io/gpr_file.h"
#include "gprmap/io/point_cloud.h"
#include "gprmap/pipeline/survey_folder.h"
#include "gprmap/sim/scene.h"
#include "gprmap/survey/sparse_cloud.h"

namespace gprmap::pipeline {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

/// Antenna positions per trace in the scene frame: the x_m, y_m, z_m columns of a trajectory that
/// `gprmap simulate` wrote. A level cart: the pose's rotation leaves (0, 0, -d) as it is.
std::vector<survey::Pose> scenePoses(const fs::path& csv) {
  const std::vector<std::vector<double>> xyz = csv::readColumns(csv, {"x_m", "y_m", "z_m"});
  std::vector<survey::Pose> poses(xyz[0].size());
  for (std::size_t i = 0; i < poses.size(); ++i)
    poses[i].position_P = {xyz[0][i], xyz[1][i], xyz[2][i]};
  return poses;
}

/// The dense truth point nearest `p` within `within_m`, if any.
const io::LabelledPoint* truthNear(const std::vector<io::LabelledPoint>& dense,
                                   const Eigen::Vector3d& p, double within_m) {
  double best = within_m * within_m;
  const io::LabelledPoint* nearest = nullptr;
  for (const io::LabelledPoint& q : dense) {
    const double d = (q.position_m.cast<double>() - p).squaredNorm();
    if (d <= best) best = d, nearest = &q;
  }
  return nearest;
}

struct Example {
  detect::DatasetSurvey survey;
  sim::Scene scene;
  std::vector<io::LabelledPoint> sparse, dense;
  int lines = 0, silent_lines = 0;
};

/// The detector's apexes of every line, read and prepared as the main job does (survey_folder.h:
/// the plan's time zero, offset, frequency and antenna height), depths at the survey's velocity,
/// placed with the poses. Counts the lines and the silent ones among them.
std::vector<io::LabelledPoint> detectedApexes(const fs::path& folder,
                                              const detect::HyperbolaDetector& detector,
                                              const DetectedCompletionOptions& options,
                                              const std::vector<io::LabelledPoint>& dense,
                                              int& line_count, int& silent_count) {
  const SurveyInput in = readSurveyFolder(folder);
  detect::BscanPrepOptions prep;
  prep.time_zero_ns = in.time_zero_ns;
  prep.offset_m = in.offset_m;
  prep.frequency_hz = in.frequency_hz;
  prep.antenna_height_m = in.antenna_height_m.value_or(0.0);
  std::vector<detect::DetectionResult> results;
  std::vector<std::size_t> traces;
  for (const SurveyLineInput& line : in.lines) {
    io::GprFile file = io::readGprFile(line.bscan);
    const Radargram& rg = file.channels.at(0);
    traces.push_back(rg.traces());
    // A line that recorded nothing (every sample zero) saw no object: no apexes, as in the run.
    const bool silent = !detect::hasSignal(rg);
    silent_count += silent;
    results.push_back(silent ? detect::DetectionResult{}
                             : detector.detect(rg, prep, line.bscan.string()));
  }
  std::vector<detect::DetectionResult*> pooled;
  for (detect::DetectionResult& r : results) pooled.push_back(&r);
  detector.applySurveyVelocity(pooled);
  std::vector<io::LabelledPoint> out;
  for (std::size_t k = 0; k < in.lines.size(); ++k) {
    const std::vector<survey::Pose> poses = scenePoses(in.lines[k].trajectory);
    if (poses.size() != traces[k])
      throw FormatError(fmt::format("{}: {} rows for {} traces", in.lines[k].trajectory.string(),
                                    poses.size(), traces[k]));
    for (const survey::SparsePoint& s : survey::pointsFromDetections(
             results[k].detections, poses, in.lines[k].id, prep.antenna_height_m)) {
      // Labelled as the synthetic sets are: the class and instance of the object the apex lies
      // on (what training learns to segment), soil and -1 for a false detection.
      io::LabelledPoint p;
      p.position_m = s.position_P.cast<float>();
      p.confidence = s.confidence;
      if (const io::LabelledPoint* t = truthNear(dense, s.position_P, options.instance_match_m)) {
        p.class_id = t->class_id;
        p.instance = t->instance;
      }
      out.push_back(p);
    }
  }
  line_count = static_cast<int>(in.lines.size());
  return out;
}

Example surveyExample(const detect::DatasetSurvey& entry, const detect::HyperbolaDetector* detector,
                      const DetectedCompletionOptions& options) {
  Example e;
  e.survey = entry;
  const json manifest =
      readValidatedJson((entry.folder / "manifest.json").string(), "survey_manifest.schema.json");
  e.scene = sim::Scene::load(entry.folder / "scene.json");
  e.dense = io::readPly(entry.folder / manifest.value("dense_truth", "objects_dense.ply"));
  if (detector) {
    e.sparse = detectedApexes(entry.folder, *detector, options, e.dense, e.lines, e.silent_lines);
  } else {
    e.sparse = io::readPly(entry.folder / manifest.value("sparse_truth", "apexes_sparse.ply"));
    e.lines = static_cast<int>(manifest.at("lines").size());
  }
  return e;
}

}  // namespace

void DetectedCompletionOptions::validate() const {
  options::requireInRange("dataset completion", "instance_match_m", instance_match_m, 0.0, 10.0);
}

DetectedCompletionSummary writeDetectedCompletionDataset(const fs::path& surveys,
                                                         const fs::path& output,
                                                         const DetectedCompletionOptions& options) {
  options.validate();
  StagedFolder staged(output, "completion_set.json");  // refused now, or appears whole when done
  std::uint64_t seed = 0;
  const std::vector<detect::DatasetSurvey> entries = detect::datasetSurveys(surveys, &seed);
  std::unique_ptr<detect::HyperbolaDetector> detector;
  if (!options.truth_apexes) {
    detect::DetectorOptions detector_options = options.detector;
    detector_options.defer_to_survey_velocity = true;  // surveyExample applies the survey's
    detector = std::make_unique<detect::HyperbolaDetector>(detector_options);
  }
  // Everything is read and detected before the first file is written.
  std::vector<Example> examples;
  for (const detect::DatasetSurvey& entry : entries)
    examples.push_back(surveyExample(entry, detector.get(), options));
  const std::string source =
      options.truth_apexes ? "truth" : detect::detectMethodName(options.detector.method);

  DetectedCompletionSummary summary;
  json index = {{"writer", fmt::format("gprmap {}", versionString())},
                {"seed", seed},
                {"options",
                 {{"surveys", fs::absolute(surveys).string()},
                  {"apexes", source},
                  {"instance_match_m", options.instance_match_m}}},
                {"examples", json::array()}};
  for (std::size_t i = 0; i < examples.size(); ++i) {
    const Example& e = examples[i];
    const std::string name = fmt::format("scene_{:04d}", i);
    const fs::path dir = staged.path() / name;
    fs::create_directories(dir);
    e.scene.save(dir / "scene.json");
    const std::string frame = "scene frame (x, y horizontal, z up), metres";
    io::writePly(e.sparse, dir / "sparse.ply", frame + "; apexes: " + source);
    io::writePly(e.dense, dir / "dense.ply", frame);
    index["examples"].push_back(
        {{"folder", name},
         {"seed", e.survey.seed},
         {"objects", e.scene.objects.size()},
         {"soil", e.survey.soil.empty() ? e.scene.soil.preset : e.survey.soil},
         {"sparse_points", e.sparse.size()},
         {"dense_points", e.dense.size()}});
    ++summary.scenes;
    summary.lines += e.lines;
    summary.silent_lines += e.silent_lines;
    summary.apexes += static_cast<int>(e.sparse.size());
    for (const io::LabelledPoint& p : e.sparse) summary.matched += p.instance >= 0;
  }
  writeFileAtomically(staged.path() / "completion_set.json", index.dump(2) + "\n");
  staged.commit();
  return summary;
}

}  // namespace gprmap::pipeline
