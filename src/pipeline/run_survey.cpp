#include "gprmap/pipeline/run_survey.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "gprmap/complete/gprnet.h"
#include "gprmap/complete/primitives.h"
#include "gprmap/core/atomic_file.h"
#include "gprmap/core/classes.h"
#include "gprmap/core/error.h"
#include "gprmap/core/interrupt.h"
#include "gprmap/core/json_schema.h"
#include "gprmap/core/options.h"
#include "gprmap/core/staged_folder.h"
#include "gprmap/core/text.h"
#include "gprmap/core/units.h"
#include "gprmap/io/gpr_file.h"
#include "gprmap/localize/scan_describer.h"
#include "gprmap/pipeline/survey_folder.h"
#include "gprmap/survey/line_spacing.h"
#include "gprmap/survey/sparse_cloud.h"
#include "gprmap/survey/trajectory.h"

namespace gprmap::pipeline {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

class Stopwatch {
 public:
  double lap_s() {
    const auto now = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(now - start_).count();
    start_ = now;
    return s;
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

/// Radii of a simulated scene's cylinders and spheres by object id (what the oracle detector
/// knows of each reflector).
std::map<std::string, double> objectRadii(const fs::path& scene_path) {
  const json scene = readValidatedJson(scene_path.string(), "scene.schema.json");
  std::map<std::string, double> radii;
  for (const json& o : scene.at("objects")) {
    if (o.contains("id") && o.contains("radius_m")) radii[o.at("id")] = o.at("radius_m");
  }
  return radii;
}

/// The ground-truth hyperbolas of a simulated line as detections (the oracle detector): apex trace,
/// the depth of the reflection point below the mean ground surface and the object's radius.
std::vector<detect::Detection> truthDetections(const fs::path& truth_path,
                                               const std::map<std::string, double>& radii) {
  const json doc = readValidatedJson(truth_path.string(), "ground_truth.schema.json");
  std::vector<detect::Detection> out;
  for (const json& h : doc.at("hyperbolas")) {
    detect::Detection d;
    d.apex_trace = h.at("apex").at("trace");
    d.apex_time_ns = h.at("apex").at("time_ns");
    d.depth_m = -h.at("apex_point_m").at(2).get<double>();
    const auto r = radii.find(h.value("object", std::string()));
    if (r != radii.end()) d.radius_m = r->second;
    d.candidate.score = 1.0;
    out.push_back(d);
  }
  return out;
}

/// Whether `path` is `folder` or lies inside it, after links, `.` and `..` (parts that do not
/// exist yet are taken as written).
bool isWithin(const fs::path& path, const fs::path& folder) {
  std::error_code ec;
  const fs::path p = fs::weakly_canonical(fs::absolute(path), ec);
  const fs::path f = fs::weakly_canonical(fs::absolute(folder), ec);
  const fs::path relative = p.lexically_relative(f);
  return !relative.empty() && *relative.begin() != "..";
}

/// A line whose file states neither positions nor a trace spacing (a MALA line with only its GNSS
/// log) gets its trace positions from the poses, in metres from the first trace, so that the
/// detector knows the distances along the line.
void giveTracePositionsFromPoses(Radargram& line, const std::vector<survey::Pose>& poses) {
  line.positions().resize(line.traces());
  for (std::size_t t = 0; t < line.traces(); ++t) {
    const Eigen::Vector3d local = poses[t].position_P - poses.front().position_P;
    line.positions()[t].tx_m = line.positions()[t].rx_m = local;
  }
}

/// Checks a line with neither a trajectory file nor GNSS fixes, which only its own projected
/// positions can place: the reason its GPS.xyz was not used (the file's problem, which the reader
/// only warned about, or the folder's other DT1 lines), and, where it was, that the CRS it is in
/// was given (`crs_given`).
void requirePlaceableByOwnPositions(const io::GprFileInfo& info, const fs::path& bscan,
                                    bool crs_given) {
  if (!info.projected_track_problem.empty()) throw FormatError(info.projected_track_problem);
  const fs::path xyz = bscan.parent_path() / "GPS.xyz";
  if (info.format == io::GprFormat::kDt1 && info.projected_track.empty() &&
      fs::is_regular_file(xyz)) {
    fs::path own = bscan;
    throw FormatError(fmt::format(
        "{}: the line has no trajectory beside it and no GNSS fixes; {} is not used, the folder "
        "holding other DT1 lines too (give the line its own {})",
        bscan.string(), xyz.string(), own.replace_extension(".csv").filename().string()));
  }
  if (!info.projected_track.empty() && !crs_given)
    throw ConfigError(
        fmt::format("{}: positions are projected in a CRS the file does not state; give it (--crs "
                    "EPSG:326zz, for an existing store the store's)",
                    info.projected_track.string()));
}

/// The CRS for a new store: the UTM zone where the survey starts.
ProjectedCrs crsForSurvey(const SurveyInput& in) {
  const SurveyLineInput& first = in.lines.front();
  if (!first.trajectory.empty()) {
    if (auto g = survey::firstGeodeticPosition(first.trajectory)) return ProjectedCrs::utmFor(*g);
    throw FormatError(
        fmt::format("{}: positions are projected; give the store's CRS (--crs EPSG:326zz)",
                    first.trajectory.string()));
  }
  io::GprFile file = io::readGprFile(first.bscan);
  if (file.channels.empty() || file.channels[0].gnss().empty()) {
    requirePlaceableByOwnPositions(file.info, first.bscan, /*crs_given=*/false);
    throw FormatError(fmt::format("{}: the line has no trajectory beside it and no GNSS fixes",
                                  first.bscan.string()));
  }
  const GnssFix& f = file.channels[0].gnss().front();
  return ProjectedCrs::utmFor({f.latitude_deg, f.longitude_deg, f.height_m});
}

/// The class a dense point is fused with: the completion's, except where the nearest apex says
/// more. An apex classed soil by the completion gives its own class. An apex of a utility run (a
/// pipe or cable linked straight across several lines, classify.h) is no stone, board or void,
/// whatever the completion's patch-sized view of it suggests, so the run's class wins over those;
/// between pipe and cable the run decides where its apexes were classed from the B-scan or its
/// apex's fit resolved a radius (the completion sees neither, only depth and shape).
/// With `apex_classes_win` (lines too far apart for the completion's segmentation to know better:
/// kSparseLineSpacing_m) an apex classed from the B-scan gives its class whatever it is.
int fusedClass(int completed, const survey::SparsePoint& apex, bool apex_classes_win) {
  static const int pipe = classId("pipe"), cable = classId("cable");
  if (completed == 0) return apex.class_id;
  if (apex_classes_win && apex.classedFromBscan()) return apex.class_id;
  const bool apex_utility = apex.class_id == pipe || apex.class_id == cable;
  const bool completed_utility = completed == pipe || completed == cable;
  const bool apex_evidence = apex.radius_m || apex.classedFromBscan();
  if (apex_utility && (!completed_utility || apex_evidence)) return apex.class_id;
  return completed;
}

/// Parallel lines farther apart than this [m] cross most objects once or twice: too few apexes
/// for their geometry (the link classifier's runs, GPRNet's segmentation) to tell the classes, so
/// the apex classifier's B-scan evidence decides them all (survey::LinkClassifierOptions::
/// apex_classes_for_all). Between the surveys the choice was made on (models/apex_classifier.md,
/// "Groups that are no run"): 0.15-0.3 m apart, where GPRNet's classes are the better, and 0.87 m,
/// where the classifier's are.
constexpr double kSparseLineSpacing_m = 0.5;

/// Parallel lines this far apart or more [m] cross a utility a spacing or more apart, beyond the
/// link classifier's default reach (1 m): there the link reaches kWideLinkSpacings spacings, so
/// that a utility crossing them is one object, not one a line. Chosen under a rule written first on
/// simulated surveys with lines 1.3 m apart, and kept off nearer lines, where a longer link merged
/// neighbouring objects (models/apex_classifier.md, "Linking across lines a metre apart").
constexpr double kWideLineSpacing_m = 0.95;
constexpr double kWideLinkSpacings = 1.2;

double linkDistanceFor(double link_distance_m, const std::optional<double>& spacing_m) {
  if (!spacing_m || *spacing_m < kWideLineSpacing_m) return link_distance_m;
  return std::max(link_distance_m, kWideLinkSpacings * *spacing_m);
}

/// How far completion looks for another apex to corroborate one (complete/corroboration.h): an
/// object crossed by a survey whose parallel lines are `spacing` apart is seen by neighbouring
/// lines within about twice that, and never nearer than the data sets the rule was chosen on
/// (kCorroborationRadius_m, lines 0.15-0.3 m apart). A survey without parallel lines (one line, a
/// star) cannot corroborate anything: 0, no rule.
double corroborationRadiusFor(const std::optional<double>& spacing_m) {
  if (!spacing_m) return 0.0;
  return std::max(complete::kCorroborationRadius_m, 2.0 * *spacing_m);
}

/// What is fused: the apexes themselves, or the dense points a completion method makes of them.
/// A dense point takes its depth below the surface and its line from the nearest apex, and its
/// class from both (fusedClass; every class from the apexes with `classes_from_apexes`).
std::vector<tiles::Observation> completedObservations(
    const std::vector<survey::SparsePoint>& points, const RunOptions& options,
    const complete::GprNet* gprnet, double corroboration_radius_m, bool classes_from_apexes) {
  std::vector<tiles::Observation> out;
  if (options.complete == "none") {
    for (const survey::SparsePoint& p : points) {
      tiles::Observation o;
      o.position_P = p.position_P;
      o.class_id = p.class_id;
      o.confidence = p.confidence;
      o.depth_m = static_cast<float>(p.depth_m);
      o.line = p.line;
      out.push_back(o);
    }
    return out;
  }
  if (points.empty()) return out;
  std::vector<complete::SparseApex> sparse;
  for (const survey::SparsePoint& p : points) sparse.push_back({p.position_P, p.depth_m});
  complete::PrimitiveOptions fitting;
  fitting.corroboration_radius_m = corroboration_radius_m;
  const complete::DenseCloud dense =
      gprnet ? gprnet->complete(sparse, complete::kSupportRadius_m, corroboration_radius_m)
             : complete::completeWithPrimitives(sparse, fitting);
  const std::vector<std::size_t> nearest = complete::nearestApex(dense, sparse);
  for (std::size_t i = 0; i < dense.size(); ++i) {
    const Eigen::Vector3d& p = dense.positions[i];
    const survey::SparsePoint& apex = points[nearest[i]];
    tiles::Observation o;
    o.position_P = p;
    o.class_id = fusedClass(dense.class_id[i], apex, classes_from_apexes);
    o.confidence = dense.confidence[i] * apex.confidence;
    o.depth_m = static_cast<float>(std::max(0.0, apex.depth_m + (apex.position_P.z() - p.z())));
    o.line = apex.line;
    out.push_back(o);
  }
  return out;
}

}  // namespace

void RunOptions::validate() const {
  if (method != "classical" && method != "parnet" && method != "truth") {
    throw ConfigError(fmt::format("method must be classical, parnet or truth, got '{}'", method));
  }
  if (complete != "gprnet" && complete != "primitives" && complete != "none") {
    throw ConfigError(
        fmt::format("completion must be gprnet, primitives or none, got '{}'", complete));
  }
  if (descriptors != "none") localize::descriptorFamilyFromName(descriptors);
  if (velocity_from != "survey" && velocity_from != "line")
    throw ConfigError(
        fmt::format("velocity must come from survey or line, got '{}'", velocity_from));
  // The sizes alone here: whether they make a tiling is checked for a new store (runSurvey), an
  // existing store's own being the one that counts otherwise.
  if (tile_size_m) options::requirePositive("run", "tile_size_m", *tile_size_m);
  if (voxel_size_m) options::requirePositive("run", "voxel_size_m", *voxel_size_m);
  fusion.validate();
  poses.validate();
  classify.validate();
  if (antenna_height_m && !(*antenna_height_m >= 0.0)) {
    throw ConfigError(fmt::format("antenna height must be >= 0 m, got {}", *antenna_height_m));
  }
}

json RunReport::toJson() const {
  return {{"survey", survey_id},
          {"crs", crs},
          {"lines", lines},
          {"traces", traces},
          {"detections", detections},
          {"silent_lines", silent_lines},
          {"survey_velocity_m_per_ns",
           survey_velocity_m_per_ns ? json(*survey_velocity_m_per_ns) : json(nullptr)},
          {"descriptors", descriptors},
          {"descriptor_kind", descriptor_kind.empty() ? json(nullptr) : json(descriptor_kind)},
          {"completion", completion},
          {"dense_points", dense_points},
          {"line_spacing_m", line_spacing_m ? json(*line_spacing_m) : json(nullptr)},
          {"corroboration_radius_m", corroboration_radius_m},
          {"classes_from_apexes", classes_from_apexes},
          {"objects_per_class", objects_per_class},
          {"store_cells_per_class", cells_per_class},
          {"tiles_written", ingest.tiles_written},
          {"tiles_removed", ingest.tiles_removed},
          {"observations_fused", ingest.observations},
          {"observations_outside_vertical_range", ingest.outside_vertical_range},
          {"replaced_earlier_ingest", ingest.replaced},
          {"sparse_cloud", sparse_cloud.string()},
          {"seconds",
           {{"read", times.read_s},
            {"detect", times.detect_s},
            {"describe", times.describe_s},
            {"georeference", times.georeference_s},
            {"classify", times.classify_s},
            {"complete", times.complete_s},
            {"fuse", times.fuse_s}}}};
}

RunReport runSurvey(const fs::path& survey_folder, const fs::path& store_folder,
                    const RunOptions& options, Progress* progress) {
  options.validate();
  // Cancellation (the caller's Progress, which includes an interruption) or Ctrl-C.
  const auto stopIfAsked = [progress] {
    if (progress)
      progress->checkCancelled();
    else
      throwIfInterrupted("run");
  };
  RunReport report;
  Stopwatch clock;
  const SurveyInput in = readSurveyFolder(survey_folder);
  if (options.method == "truth" && !in.simulated) {
    throw ConfigError(fmt::format("{}: --method truth needs a simulated survey (its ground truth)",
                                  survey_folder.string()));
  }
  // The network's weights are checked before any line is read.
  std::optional<complete::GprNet> gprnet;
  if (options.complete == "gprnet") gprnet.emplace(options.gprnet_weights);
  report.survey_id = options.survey_id;
  if (report.survey_id.empty()) {
    report.survey_id = fs::absolute(survey_folder).lexically_normal().filename().string();
    if (report.survey_id.empty())
      report.survey_id = fs::absolute(survey_folder).parent_path().filename().string();
  }
  // The id names the run's folder in the store: one plain name, never a path.
  if (!text::isPlainName(report.survey_id)) {
    throw ConfigError(fmt::format(
        "survey id '{}' is not a plain name (no '/', '\\', control characters or leading '.'; "
        "at most 200 characters): give --survey-id",
        text::printable(report.survey_id)));
  }
  // The store's CRS wins; a new store takes the requested one or the survey's UTM zone.
  const bool store_exists = fs::exists(store_folder / "tileset.json");
  std::optional<tiles::TileStore> existing;
  if (store_exists) existing.emplace(tiles::TileStore::open(store_folder));
  // A new store is built in a staging folder and appears whole, or not at all.
  std::optional<StagedFolder> new_store;
  if (!existing) new_store.emplace(store_folder, "");
  const fs::path store_written = new_store ? new_store->path() : store_folder;
  // The run's report is written after the store's commit: a folder it cannot be written to fails
  // the run now, before the store changes.
  const fs::path run_folder = fs::path("runs") / report.survey_id;
  if (!options.output_folder.empty() && isWithin(options.output_folder, store_folder / "tiles"))
    throw ConfigError(fmt::format(
        "{}: lies in the store's tiles/ folder, whose files the manifest does not name are "
        "removed by a later write; give another --out",
        options.output_folder.string()));
  requireCreatableFolder(options.output_folder.empty() ? store_written / run_folder
                                                       : options.output_folder);
  const ProjectedCrs crs =
      existing ? existing->options().crs : (options.crs ? *options.crs : crsForSurvey(in));
  if (existing && options.crs && *options.crs != crs) {
    throw ConfigError(fmt::format("{}: the store is in {}, not {}", store_folder.string(),
                                  crs.name(), options.crs->name()));
  }
  tiles::TilingScheme tiling = existing ? existing->options().tiling : tiles::TilingScheme{};
  if (existing) {
    const auto requireStores = [&](const std::optional<double>& given, double stores,
                                   const char* what) {
      if (given && *given != stores)
        throw ConfigError(fmt::format("{}: the store has {} m {}, not {} m", store_folder.string(),
                                      stores, what, *given));
    };
    requireStores(options.tile_size_m, tiling.tile_size_m, "tiles");
    requireStores(options.voxel_size_m, tiling.voxel_size_m, "cells");
  } else {
    if (options.tile_size_m) tiling.tile_size_m = *options.tile_size_m;
    if (options.voxel_size_m) tiling.voxel_size_m = *options.voxel_size_m;
    tiling.validate();
  }
  std::error_code canonical_error;  // the folder was read above: it exists
  const fs::path canonical = fs::canonical(survey_folder, canonical_error);
  const tiles::SurveySource source{
      (canonical_error ? fs::absolute(survey_folder).lexically_normal() : canonical).string(),
      surveyFingerprint(in)};
  if (existing) existing->requireSameSource(report.survey_id, source, options.replace_other_source);
  report.crs = crs.name();
  report.times.read_s += clock.lap_s();

  detect::DetectorOptions detector_options = options.detector;
  if (options.method != "truth")
    detector_options.method = detect::detectMethodFromName(options.method);
  const bool survey_velocity =
      options.velocity_from == "survey" && !detector_options.fit.velocity_m_per_ns;
  detector_options.defer_to_survey_velocity = survey_velocity;
  std::optional<detect::HyperbolaDetector> detector;
  if (options.method != "truth") detector.emplace(detector_options);
  const double antenna_height_m =
      options.antenna_height_m.value_or(in.antenna_height_m.value_or(0.0));

  const std::map<std::string, double> radii =
      options.method == "truth" ? objectRadii(in.scene) : std::map<std::string, double>{};
  // Each line's detections with what placing them needs; they are placed once every line is
  // detected, so that depths can come from the survey's velocity.
  struct DetectedLine {
    int id = 0;
    std::vector<survey::Pose> poses;
    detect::DetectionResult result;  ///< its B-scan without data (detect::withoutData)
  };
  std::vector<DetectedLine> detected;
  std::optional<localize::ScanDescriber> describer;
  if (options.descriptors != "none")
    describer.emplace(localize::descriptorFamilyFromName(options.descriptors),
                      options.netvlad_weights);
  std::vector<tiles::DescriptorRecord> descriptor_records;
  std::string descriptor_kind;
  for (const SurveyLineInput& line : in.lines) {
    stopIfAsked();
    const std::string what = line.bscan.string();
    io::GprFile file = io::readGprFile(line.bscan);
    if (file.channels.empty()) throw FormatError(fmt::format("{}: no channels", what));
    Radargram& rg = file.channels[0];
    if (line.traces && *line.traces != rg.traces())
      throw FormatError(fmt::format("{}: {} traces, but the survey's manifest.json lists {}", what,
                                    rg.traces(), *line.traces));
    // A trajectory file beside the line, else its own fixes, else its projected positions, in the
    // CRS --crs states (an existing store refuses another than its own, above).
    const bool by_projected_track = line.trajectory.empty() && rg.gnss().empty();
    if (by_projected_track)
      requirePlaceableByOwnPositions(file.info, line.bscan, options.crs.has_value());
    const survey::Trajectory trajectory =
        !line.trajectory.empty() ? survey::readTrajectory(line.trajectory, crs)
        : by_projected_track && !file.info.projected_track.empty()
            ? survey::trajectoryFromProjectedPositions(rg, file.info.projected_track.string())
            : survey::trajectoryFromGnss(rg, crs, what);
    std::vector<survey::Pose> poses =
        survey::posesPerTrace(trajectory, rg.traces(), options.poses, what);
    if (!rg.alongLineDistances_m()) giveTracePositionsFromPoses(rg, poses);
    report.times.read_s += clock.lap_s();

    DetectedLine& d = detected.emplace_back();
    d.id = line.id;
    double time_zero_s = units::nsToS(options.time_zero_ns.value_or(in.time_zero_ns.value_or(0.0)));
    // A line that recorded nothing at all (every sample zero) has no reflections to detect and no
    // A-scans to describe: it is listed in the report, the others are mapped. (The oracle reads
    // the ground truth, not the data.)
    const bool silent = !detect::hasSignal(rg);
    if (silent) report.silent_lines.push_back(line.id);
    if (options.method == "truth") {
      d.result.detections = truthDetections(line.ground_truth, radii);
    } else if (!silent) {
      detect::BscanPrepOptions prep;
      if (!rg.alongLineDistances_m()) prep.trace_spacing_m = options.trace_spacing_m;
      prep.time_zero_ns = options.time_zero_ns ? options.time_zero_ns : in.time_zero_ns;
      prep.offset_m = options.offset_m ? options.offset_m : in.offset_m;
      prep.frequency_hz = in.frequency_hz;
      prep.antenna_height_m = antenna_height_m;
      d.result = detector->detect(rg, prep, what);
      const auto& found = d.result.detections;
      const bool waits = std::any_of(found.begin(), found.end(), [](const detect::Detection& x) {
        return x.velocity_source == detect::VelocitySource::kNone;
      });
      d.result.bscan = detect::withoutData(std::move(d.result.bscan), waits);
      d.result.candidates.clear();
      time_zero_s = d.result.bscan.time_zero_s;
    }
    report.times.detect_s += clock.lap_s();

    if (describer && !silent) {
      // In the first line's kind where this line can be (its time zero a little otherwise).
      const auto described = descriptor_kind.empty()
                                 ? describer->describe(rg, time_zero_s, what)
                                 : describer->describeAs(rg, time_zero_s, what, descriptor_kind);
      if (!descriptor_kind.empty() && described.kind != descriptor_kind) {
        throw FormatError(
            fmt::format("{}: its A-scan descriptors ({}) differ from the survey's first line ({})",
                        what, described.kind, descriptor_kind));
      }
      descriptor_kind = described.kind;
      const auto& vectors = described.vectors;
      for (std::size_t t = 0; t < vectors.size(); ++t) {
        tiles::DescriptorRecord r;
        r.position_P = poses[t].position_P;
        r.line = line.id;
        r.trace = static_cast<std::int32_t>(t);
        r.vector = vectors[t];
        descriptor_records.push_back(std::move(r));
      }
    }
    d.poses = std::move(poses);
    report.times.describe_s += clock.lap_s();
    ++report.lines;
    report.traces += rg.traces();
    if (progress) progress->advance();
  }
  if (detector && survey_velocity) {
    std::vector<detect::DetectionResult*> results;
    for (DetectedLine& d : detected) results.push_back(&d.result);
    report.survey_velocity_m_per_ns = detector->applySurveyVelocity(results);
  }
  for (const DetectedLine& d : detected) report.detections += d.result.detections.size();
  report.times.detect_s += clock.lap_s();
  std::vector<survey::SparsePoint> points;
  for (const DetectedLine& d : detected) {
    const auto line_points =
        survey::pointsFromDetections(d.result.detections, d.poses, d.id, antenna_height_m);
    points.insert(points.end(), line_points.begin(), line_points.end());
  }
  report.times.georeference_s += clock.lap_s();

  std::vector<survey::PlanSegment> plan;
  for (const DetectedLine& d : detected)
    if (!d.poses.empty())
      plan.push_back({d.poses.front().position_P.head<2>(), d.poses.back().position_P.head<2>()});
  report.line_spacing_m = survey::parallelLineSpacing_m(plan);
  survey::LinkClassifierOptions classify = options.classify;
  classify.apex_classes_for_all =
      classify.apex_classes_for_all ||
      (report.line_spacing_m && *report.line_spacing_m > kSparseLineSpacing_m);
  report.classes_from_apexes = classify.apex_classes_for_all;
  classify.link_distance_m = linkDistanceFor(classify.link_distance_m, report.line_spacing_m);
  survey::classifyByLinking(points, classify);
  std::map<std::string, std::set<int>> objects;
  for (const survey::SparsePoint& p : points) objects[className(p.class_id)].insert(p.object);
  for (const auto& [name, ids] : objects)
    report.objects_per_class[name] = static_cast<int>(ids.size());
  report.times.classify_s += clock.lap_s();

  stopIfAsked();

  report.completion = options.complete;
  report.corroboration_radius_m = corroborationRadiusFor(report.line_spacing_m);
  const std::vector<tiles::Observation> observations =
      completedObservations(points, options, gprnet ? &*gprnet : nullptr,
                            report.corroboration_radius_m, report.classes_from_apexes);
  if (options.complete != "none") report.dense_points = observations.size();
  report.times.complete_s += clock.lap_s();
  stopIfAsked();  // the store is not touched yet
  tiles::StoreOptions store_options;
  store_options.crs = crs;
  store_options.tiling = tiling;
  store_options.fusion = options.fusion;
  tiles::TileStore store =
      existing ? std::move(*existing) : tiles::TileStore::create(store_written, store_options);
  // Cells and descriptors in one commit.
  const tiles::SurveyDescriptors descriptors{std::move(descriptor_records), descriptor_kind};
  report.ingest = store.ingest(report.survey_id, source, observations, nullptr,
                               describer ? &descriptors : nullptr, options.replace_other_source);
  report.descriptors = describer ? descriptors.records.size() : 0;
  if (describer) report.descriptor_kind = descriptors.kind;
  for (const tiles::TileInfo& t : store.tiles()) {
    for (const tiles::Cell& c : store.cellsOfTile(t.key))
      ++report.cells_per_class[className(c.class_id)];
  }
  report.times.fuse_s += clock.lap_s();

  survey::SparseCloud cloud;
  cloud.crs = crs;
  cloud.survey_id = report.survey_id;
  cloud.points = points;
  // The run's folder is made once the store holds the survey, so that a failed run leaves none.
  const fs::path out_folder =
      options.output_folder.empty() ? store_folder / run_folder : options.output_folder;
  // An --out inside a new store is written into its staging folder, so that it moves with it.
  fs::path out_written = options.output_folder.empty() ? store_written / run_folder : out_folder;
  if (new_store && !options.output_folder.empty()) {
    const fs::path inside =
        fs::absolute(out_folder).lexically_normal().lexically_relative(new_store->target());
    if (!inside.empty() && *inside.begin() != "..") out_written = store_written / inside;
  }
  std::error_code ec;
  fs::create_directories(out_written, ec);
  if (ec)
    throw IoError(fmt::format("{}: cannot create folder: {}", out_folder.string(), ec.message()));
  report.sparse_cloud = out_folder / "sparse.ply";
  survey::writeSparseCloud(cloud, out_written / "sparse.ply");
  report.report_file = out_folder / "report.json";
  writeFileAtomically(out_written / "report.json", report.toJson().dump(2) + "\n");
  if (new_store && fs::exists(store_folder / "tileset.json"))
    throw IoError(fmt::format(
        "{}: another job made a store here while this run worked; run again to add survey {} to "
        "it",
        store_folder.string(), report.survey_id));
  if (new_store) new_store->commit();
  // A report the store kept of this survey's earlier ingest describes what it no longer holds.
  if (existing && !isWithin(out_folder, store_folder / run_folder))
    fs::remove_all(store_folder / run_folder, ec);
  return report;
}

}  // namespace gprmap::pipeline
