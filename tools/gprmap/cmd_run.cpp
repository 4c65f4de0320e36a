// gprmap run SURVEY_DIR --store STORE [--method classical|parnet|truth] [--survey-id ID]
//            [--complete gprnet|primitives|none] [--gprnet-weights W]
//            [--crs EPSG:326zz] [--tile-size-m S] [--voxel-size-m V] [--antenna-height-m H]
//            [--time-zero-ns T] [--offset-m S] [--trace-spacing-m D] [--trace-interval-s T]
//            [--lever-arm-m F,L,U] [--velocity V] [--weights W] [--classifier-weights W]
//            [--no-classes] [--out DIR] [--replace-survey]
//            [--descriptors netvlad|correlation|none] [--netvlad-weights W] [--json]

#include <fmt/format.h>

#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "gprmap/core/error.h"
#include "gprmap/pipeline/run_survey.h"

namespace gprmap::cli {
namespace {

struct RunArgs {
  std::string survey, store, crs, out, weights, lever_arm, netvlad_weights, classifier_weights;
  bool no_classes = false;
  std::optional<double> trace_interval_s, velocity_m_per_ns;
  bool json = false, no_descriptors = false;
  pipeline::RunOptions options;
};

Eigen::Vector3d parseVector3(const std::string& text, const std::string& flag) {
  Eigen::Vector3d v;
  if (std::sscanf(text.c_str(), "%lf,%lf,%lf", &v.x(), &v.y(), &v.z()) != 3 || !v.allFinite()) {
    throw CLI::ValidationError(flag, fmt::format("must be three numbers F,L,U, got '{}'", text));
  }
  return v;
}

void runRun(RunArgs& a) {
  pipeline::RunOptions& o = a.options;
  if (!a.crs.empty()) o.crs = ProjectedCrs::fromEpsg(a.crs);
  if (!a.lever_arm.empty()) o.poses.lever_arm_B_m = parseVector3(a.lever_arm, "--lever-arm-m");
  o.poses.trace_interval_s = a.trace_interval_s;
  o.detector.parnet_weights = a.weights;
  o.detector.apex_classifier_weights = a.classifier_weights;
  o.detector.classify_apexes = !a.no_classes;
  o.detector.fit.velocity_m_per_ns = a.velocity_m_per_ns;
  o.output_folder = a.out;
  if (a.no_descriptors) o.descriptors = "none";
  o.netvlad_weights = a.netvlad_weights;
  const pipeline::RunReport r = pipeline::runSurvey(a.survey, a.store, o, nullptr);
  if (a.json) {
    fmt::print("{}\n", r.toJson().dump(2));
    return;
  }
  fmt::print("survey {} ({} line(s), {} traces, {}): {} hyperbola(s)\n", r.survey_id, r.lines,
             r.traces, r.crs, r.detections);
  if (!r.silent_lines.empty())
    fmt::print("  line(s) {} recorded no signal (every sample zero): not detected or described\n",
               fmt::join(r.silent_lines, ", "));
  if (r.survey_velocity_m_per_ns)
    fmt::print("  depths at the survey's velocity {:.4f} m/ns\n", *r.survey_velocity_m_per_ns);
  if (r.classes_from_apexes)
    fmt::print("  lines {:.2f} m apart: every class from the apex classifier\n",
               r.line_spacing_m.value_or(0.0));
  for (const auto& [name, n] : r.objects_per_class) fmt::print("  {:6s} {} object(s)\n", name, n);
  const std::string descriptors =
      r.descriptors == 0 ? std::string("0") : fmt::format("{} {}", r.descriptors, o.descriptors);
  fmt::print("store {}: {} tile(s) written, {} observation(s) fused, {} descriptor(s){}\n", a.store,
             r.ingest.tiles_written, r.ingest.observations, descriptors,
             r.ingest.replaced ? " (replacing the survey's earlier ingest)" : "");
  for (const auto& [name, n] : r.cells_per_class) fmt::print("  {:6s} {} cell(s)\n", name, n);
  if (r.completion != "none")
    fmt::print("completion {}: {} dense point(s) fused\n", r.completion, r.dense_points);
  fmt::print(
      "seconds: read {:.2f}, detect {:.2f}, describe {:.2f}, georeference {:.3f}, classify {:.3f}, "
      "complete {:.2f}, fuse {:.2f}\n",
      r.times.read_s, r.times.detect_s, r.times.describe_s, r.times.georeference_s,
      r.times.classify_s, r.times.complete_s, r.times.fuse_s);
  fmt::print("wrote {} and {}\n", r.sparse_cloud.string(), r.report_file.string());
}

}  // namespace

void registerRun(CLI::App& app) {
  auto a = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand(
      "run",
      "The main job: detect every line of a survey, georeference and fuse it into a tile store");
  cmd->add_option("survey", a->survey,
                  "survey folder (gprmap simulate's, or GPR files + trajectories)")
      ->required();
  cmd->add_option("--store", a->store, "tile store folder (created if missing)")->required();
  cmd->add_option(
         "--method", a->options.method,
         "detector; truth = a simulated survey's ground truth (to measure the mapping alone)")
      ->check(CLI::IsMember({"classical", "parnet", "truth"}))
      ->capture_default_str();
  cmd->add_option("--weights", a->weights, "ParNet weights (default: models/parnet.pt)");
  addApexClassifierOptions(cmd, a->classifier_weights, a->no_classes);
  cmd->add_option("--complete", a->options.complete,
                  "completion before fusion: gprnet (dense, labelled objects), primitives (the PCL "
                  "baseline) or none (the apexes alone)")
      ->check(CLI::IsMember({"gprnet", "primitives", "none"}))
      ->capture_default_str();
  cmd->add_option("--gprnet-weights", a->options.gprnet_weights,
                  "GPRNet weights (default: models/gprnet.pt)");
  cmd->add_option("--survey-id", a->options.survey_id,
                  "the survey's id in the store (default: folder name)");
  cmd->add_option("--crs", a->crs,
                  "CRS of a new store, EPSG:326zz / EPSG:327zz (default: UTM zone of the survey; "
                  "a DT1 line's GPS.xyz track is projected and needs it)");
  cmd->add_option("--tile-size-m", a->options.tile_size_m,
                  fmt::format("tile side of a new store (default {}; an existing store's must be "
                              "this)",
                              tiles::TilingScheme{}.tile_size_m))
      ->check(kPositiveNumber);
  cmd->add_option("--voxel-size-m", a->options.voxel_size_m,
                  fmt::format("cell side of a new store (default {}; an existing store's must be "
                              "this)",
                              tiles::TilingScheme{}.voxel_size_m))
      ->check(kPositiveNumber);
  cmd->add_flag("--replace-survey", a->options.replace_other_source,
                "replace a survey of the same id from another folder (by default refused)");
  cmd->add_option("--antenna-height-m", a->options.antenna_height_m,
                  "antenna height above the ground (default: the survey plan's, else 0)")
      ->check(numberIn(0.0, 10.0));
  cmd->add_option("--time-zero-ns", a->options.time_zero_ns,
                  "time of the pulse's departure (default: the plan's pulse, else the direct wave)")
      ->check(kNonNegativeNumber);
  cmd->add_option("--offset-m", a->options.offset_m, "Tx-Rx separation")
      ->check(numberIn(0.0, 100.0));
  cmd->add_option("--trace-spacing-m", a->options.trace_spacing_m,
                  "trace spacing where files have none")
      ->check(kTraceSpacing);
  cmd->add_option("--trace-interval-s", a->trace_interval_s,
                  "time between traces, for trajectories keyed by time only")
      ->check(kPositiveNumber);
  cmd->add_option("--lever-arm-m", a->lever_arm,
                  "GNSS antenna to GPR antennas in the cart frame: forward,left,up [m]");
  cmd->add_option("--velocity", a->velocity_m_per_ns, "known soil velocity [m/ns]")
      ->check(numberIn(0.01, 0.3));
  cmd->add_option("--velocity-from", a->options.velocity_from,
                  "without --velocity: depths from the survey's velocity (the fits of all lines "
                  "pooled) or from each line's")
      ->check(CLI::IsMember({"survey", "line"}))
      ->capture_default_str();
  cmd->add_option("--out", a->out,
                  "folder for report.json and sparse.ply (default: STORE/runs/ID)");
  cmd->add_option("--descriptors", a->options.descriptors,
                  "the traces' A-scan descriptors kept in the store for the localizer: netvlad "
                  "(learned), correlation (the non-learned baseline) or none")
      ->check(CLI::IsMember({"netvlad", "correlation", "none"}))
      ->capture_default_str();
  cmd->add_option("--netvlad-weights", a->netvlad_weights,
                  "NetVLAD weights (default: models/netvlad.pt)");
  cmd->add_flag("--no-descriptors", a->no_descriptors, "the same as --descriptors none");
  cmd->add_flag("--json", a->json, "print the report as JSON");
  cmd->callback([a] { runRun(*a); });
}

}  // namespace gprmap::cli
