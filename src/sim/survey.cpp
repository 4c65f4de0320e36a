#include "gprmap/sim/survey.h"

#include <fmt/format.h>

#include <cmath>

#include "gprmap/core/atomic_file.h"
#include "gprmap/core/error.h"
#include "gprmap/core/interrupt.h"
#include "gprmap/core/json_schema.h"
#include "gprmap/core/parallel.h"
#include "gprmap/core/staged_folder.h"
#include "gprmap/core/units.h"
#include "gprmap/core/version.h"
#include "gprmap/io/gprmax_output.h"
#include "gprmap/sim/ground_truth.h"
#include "gprmap/sim/simulation.h"
#include "gprmap/sim/waveform.h"

namespace gprmap::sim {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr double kWalkingSpeed_m_per_s = 1.0;  // trajectory times of simulated surveys
constexpr double kSurfaceSpacing_m = 0.01;     // of the dense ground-truth clouds

/// Resamples every component to `samples` samples over the same window (linear interpolation of
/// the oversampled FDTD output).
void resample(io::GprMaxOutput& out, int samples, double window_s) {
  const auto old_n = static_cast<std::size_t>(out.iterations);
  const auto traces = static_cast<std::size_t>(out.traces);
  const double new_dt = window_s / samples;
  for (auto& rx : out.rxs) {
    for (auto& [name, values] : rx.components) {
      std::vector<float> v(static_cast<std::size_t>(samples) * traces);
      for (int s = 0; s < samples; ++s) {
        const double x = s * new_dt / out.dt_s;
        const auto i = std::min(static_cast<std::size_t>(x), old_n - 2);
        const double w = std::min(1.0, x - static_cast<double>(i));
        for (std::size_t t = 0; t < traces; ++t) {
          v[static_cast<std::size_t>(s) * traces + t] = static_cast<float>(
              (1.0 - w) * values[i * traces + t] + w * values[(i + 1) * traces + t]);
        }
      }
      values = std::move(v);
    }
  }
  out.iterations = samples;
  out.dt_s = new_dt;
}

/// One FDTD run per trace; positions of the nodes the antennas really sit on, in the scene frame.
io::GprMaxOutput simulateFull(const LineModel& lm, const SurveySimulationOptions& options,
                              Progress* progress) {
  const FdtdModel model = FdtdModel::build(lm.spec, lm.traces, lm.cells);
  SimulationOptions sim_options;
  sim_options.threads = options.threads;
  // Report whole traces to the caller's progress as the line's iterations complete.
  std::size_t reported = 0;
  Progress line_progress("simulate", static_cast<std::size_t>(lm.traces) * model.iterations(),
                         [&](std::size_t done, std::size_t) {
                           const std::size_t traces_done =
                               done / static_cast<std::size_t>(model.iterations());
                           if (progress && traces_done > reported) {
                             progress->advance(traces_done - reported);
                             reported = traces_done;
                           }
                         });
  const SimulationResult result = simulate(model, sim_options, &line_progress);
  io::GprMaxOutput out = toGprMaxOutput(model, result);
  auto scenePosition = [&](GridPoint p) {
    return lm.scenePoint(p.i * model.dx(), p.j * model.dy());
  };
  for (int t = 0; t < lm.traces; ++t) {
    out.srcs[0].positions_m[static_cast<std::size_t>(t)] = scenePosition(model.sourceNode(0, t));
    out.rxs[0].positions_m[static_cast<std::size_t>(t)] = scenePosition(model.receiverNode(0, t));
  }
  out.srcs[0].position_m = out.srcs[0].positions_m.front();
  out.rxs[0].position_m = out.rxs[0].positions_m.front();
  return out;
}

/// The exploding-reflector run: one receiver per trace, assembled into a merged B-scan whose Tx
/// and Rx both sit at the receiver (zero offset).
io::GprMaxOutput simulateFast(const LineModel& lm, Progress* progress) {
  const LineModel erm = explodingReflectorModel(lm);
  const FdtdModel model = FdtdModel::build(erm.spec, 1, erm.cells);
  const SimulationResult result = simulate(model);
  io::GprMaxOutput out;
  out.writer = fmt::format("gprmap {} (exploding-reflector fast mode)", versionString());
  out.title = lm.spec.title + " [fast mode]";
  out.iterations = model.iterations();
  out.traces = lm.traces;
  out.merged = true;
  out.dt_s = model.dt_s();
  out.dx_dy_dz_m = std::array<double, 3>{model.dx(), model.dy(), model.dz()};
  out.nx_ny_nz = std::array<std::int64_t, 3>{model.nx(), model.ny(), 1};
  io::GprMaxSource src;
  src.type = "ExplodingReflector";
  io::GprMaxReceiver rx;
  rx.name = "rx1";
  const auto iters = static_cast<std::size_t>(model.iterations());
  const auto traces = static_cast<std::size_t>(lm.traces);
  std::vector<float> ez(iters * traces);
  for (std::size_t t = 0; t < traces; ++t) {
    const std::vector<float>& rec = result.records[0][t].ez;
    for (std::size_t n = 0; n < iters; ++n) ez[n * traces + t] = rec[n];
    const GridPoint p = model.receiverNode(t, 0);
    const Eigen::Vector3d pos = lm.scenePoint(p.i * model.dx(), p.j * model.dy());
    src.positions_m.push_back(pos);
    rx.positions_m.push_back(pos);
  }
  src.position_m = src.positions_m.front();
  rx.position_m = rx.positions_m.front();
  rx.components.emplace("Ez", std::move(ez));
  out.srcs.push_back(std::move(src));
  out.rxs.push_back(std::move(rx));
  if (progress) progress->advance(traces);
  return out;
}

/// The Ricker pulse's delay after the simulation's time zero: the data's time zero [ns].
double pulseDelay_ns(const SurveyPlan& plan) {
  return Waveform{"p", WaveformType::kRicker, 1.0, plan.antenna.frequency_hz}.onset_s() * 1e9;
}

/// A line's ground truth: a reflection is recorded while its travel time plus the pulse's delay
/// fits the window.
std::vector<HyperbolaTruth> planLineTruth(const Scene& scene, const LineModel& lm,
                                          const SurveyPlan& plan) {
  return lineGroundTruth(scene, lm, plan.model.time_window_s * 1e9 - pulseDelay_ns(plan));
}

/// Writes a line's ground truth file and adds its apexes' reflection points to `sparse`.
void writeLineTruth(const fs::path& path, std::size_t line, double pulse_delay_ns,
                    const std::vector<HyperbolaTruth>& truth,
                    std::vector<io::LabelledPoint>& sparse) {
  writeFileAtomically(
      path, json{{"line", line},
                 {"time_zero_ns", pulse_delay_ns},
                 {"note",
                  "times are two-way travel times from the pulse's departure; in the B-scan "
                  "they lie time_zero_ns later"},
                 {"hyperbolas", toJson(truth)}}
                    .dump(2) +
                "\n");
  for (const HyperbolaTruth& h : truth) {
    sparse.push_back({h.apex_point_m.cast<float>(), static_cast<std::uint8_t>(h.class_id), 1.0f,
                      static_cast<std::int32_t>(h.object)});
  }
}

void writeSparseTruth(const std::vector<io::LabelledPoint>& sparse, const fs::path& folder) {
  io::writePly(sparse, folder / "apexes_sparse.ply",
               "gprmap ground truth: reflection points at the hyperbola apexes of every line, "
               "scene frame (m)");
}

}  // namespace

Geodetic SurveyPlan::toGeodetic(const Eigen::Vector3d& p) const {
  const double h = heading_deg * units::kPi / 180.0;
  const Eigen::Vector3d enu(p.x() * std::sin(h) - p.y() * std::cos(h),
                            p.x() * std::cos(h) + p.y() * std::sin(h), p.z());
  return enuToGeodetic(anchor, enu);
}

SurveyPlan SurveyPlan::fromJson(const json& doc, const Scene& scene, const std::string& what) {
  validateJson(doc, embeddedSchema("survey_plan.schema.json"), what);
  SurveyPlan plan;
  plan.trace_spacing_m = doc.at("trace_spacing_m");
  plan.antenna.frequency_hz = doc.at("frequency_mhz").get<double>() * 1e6;
  plan.antenna.offset_m = doc.value("offset_m", plan.antenna.offset_m);
  plan.antenna.height_m = doc.value("height_m", plan.antenna.height_m);
  plan.model.time_window_s = doc.at("time_window_ns").get<double>() * 1e-9;
  plan.model.cell_m = doc.value("cell_m", 0.0);
  plan.samples = doc.value("samples", 0);
  const json& a = doc.at("anchor");
  plan.anchor = {a.at("latitude_deg").get<double>(), a.at("longitude_deg").get<double>(),
                 a.value("height_m", 0.0)};
  plan.heading_deg = a.value("heading_deg", 0.0);
  if (doc.contains("lines")) {
    for (const json& l : doc.at("lines")) {
      const auto xy = [](const json& v) {
        return Eigen::Vector2d(v[0].get<double>(), v[1].get<double>());
      };
      plan.lines.push_back({xy(l.at("start_m")), xy(l.at("end_m")), plan.trace_spacing_m});
    }
  }
  if (doc.contains("grid")) {
    const json& g = doc.at("grid");
    const double spacing = g.at("spacing_m"), margin = g.value("margin_m", 0.2);
    const json dirs = g.value("directions", json::array({"x", "y"}));
    const double ex = scene.extent_m.x(), ey = scene.extent_m.y();
    for (const json& dir : dirs) {
      const bool along_x = dir == "x";
      const double across = along_x ? ey : ex;
      for (double c = margin; c <= across - margin + 1e-9; c += spacing) {
        if (along_x) {
          plan.lines.push_back(
              {Eigen::Vector2d(margin, c), Eigen::Vector2d(ex - margin, c), plan.trace_spacing_m});
        } else {
          plan.lines.push_back(
              {Eigen::Vector2d(c, margin), Eigen::Vector2d(c, ey - margin), plan.trace_spacing_m});
        }
      }
    }
  }
  if (plan.lines.empty())
    throw ConfigError(fmt::format("{}: the plan has no lines (give lines or grid)", what));
  plan.antenna.validate();
  plan.model.validate();
  for (std::size_t i = 0; i < plan.lines.size(); ++i) {
    try {
      plan.lines[i].validate(scene);
    } catch (const ConfigError& e) {
      throw ConfigError(fmt::format("{}: /lines/{}: {}", what, i, e.what()));
    }
  }
  return plan;
}

SurveyPlan SurveyPlan::load(const fs::path& path, const Scene& scene) {
  return fromJson(readValidatedJson(path.string(), "survey_plan.schema.json"), scene,
                  path.string());
}

json SurveyPlan::defaultPlanJson(const Scene& scene, double spacing_m) {
  if (!(spacing_m > 0.0))
    spacing_m = std::max(0.25, 0.25 * std::min(scene.extent_m.x(), scene.extent_m.y()));
  return {{"grid", {{"spacing_m", spacing_m}, {"directions", {"x", "y"}}, {"margin_m", 0.2}}},
          {"trace_spacing_m", 0.02},
          {"frequency_mhz", 800},
          {"offset_m", 0.05},
          {"height_m", 0.02},
          {"time_window_ns", 25},
          {"samples", 512},
          {"anchor",
           {{"latitude_deg", 52.0},
            {"longitude_deg", 4.37},
            {"height_m", 45.0},
            {"heading_deg", 90.0}}}};
}

std::size_t simulateSurvey(const Scene& scene, const SurveyPlan& plan, const json& plan_json,
                           const fs::path& target, const SurveySimulationOptions& options,
                           Progress* progress) {
  // Written in a staging folder that replaces the target (or an earlier survey there) when done.
  StagedFolder staged(target, "manifest.json");
  const fs::path& folder = staged.path();
  json manifest = {{"format", "gprmap simulated survey"},
                   {"version", 1},
                   {"writer", fmt::format("gprmap {}", versionString())},
                   {"scene", "scene.json"},
                   {"plan", "plan.json"},
                   {"lines", json::array()}};
  const bool fast = options.mode == SurveySimulationOptions::Mode::kFast;
  struct LineOutput {
    json manifest_entry;
    std::vector<io::LabelledPoint> sparse;  // the reflection points at the line's apexes
    std::size_t traces = 0;
  };
  std::vector<LineOutput> lines(plan.lines.size());
  const auto simulateLine = [&](std::size_t l) {
    throwIfInterrupted("simulate");
    const LineSpec& line = plan.lines[l];
    const LineModel lm = buildLineModel(scene, line, plan.antenna, plan.model);
    io::GprMaxOutput out = fast ? simulateFast(lm, progress) : simulateFull(lm, options, progress);
    // A fast line has no direct wave to find time zero from: its file states it.
    if (fast) out.pulse_departure_s = pulseDelay_ns(plan) * 1e-9;
    // Time zero of the data is the simulation's start; the pulse peaks sqrt(2) / f later.
    if (plan.samples > 0) resample(out, plan.samples, (out.iterations - 1) * out.dt_s);
    const std::string stem = fmt::format("line_{:03d}", l);
    io::writeGprMaxOutput(out, folder / (stem + ".out"));

    std::string csv = "trace,time_s,x_m,y_m,z_m,latitude_deg,longitude_deg,height_m,heading_deg\n";
    const Eigen::Vector2d dir = lm.direction;
    const double h = plan.heading_deg * units::kPi / 180.0;
    const double east = dir.x() * std::sin(h) - dir.y() * std::cos(h),
                 north = dir.x() * std::cos(h) + dir.y() * std::sin(h);
    double azimuth = std::atan2(east, north) * 180.0 / units::kPi;
    if (azimuth < 0) azimuth += 360.0;
    for (int t = 0; t < lm.traces; ++t) {
      const Eigen::Vector3d mid = 0.5 * (out.srcs[0].positions_m[static_cast<std::size_t>(t)] +
                                         out.rxs[0].positions_m[static_cast<std::size_t>(t)]);
      const Geodetic g = plan.toGeodetic(mid);
      csv += fmt::format("{},{:.6f},{:.6f},{:.6f},{:.6f},{:.10f},{:.10f},{:.4f},{:.4f}\n", t,
                         t * plan.trace_spacing_m / kWalkingSpeed_m_per_s, mid.x(), mid.y(),
                         mid.z(), g.latitude_deg, g.longitude_deg, g.height_m, azimuth);
    }
    writeFileAtomically(folder / (stem + ".csv"), csv);
    LineOutput& o = lines[l];
    writeLineTruth(folder / (stem + "_truth.json"), l, pulseDelay_ns(plan),
                   planLineTruth(scene, lm, plan), o.sparse);
    o.manifest_entry = {{"id", l},
                        {"bscan", stem + ".out"},
                        {"trajectory", stem + ".csv"},
                        {"ground_truth", stem + "_truth.json"},
                        {"traces", lm.traces},
                        {"start_m", {line.start_m.x(), line.start_m.y()}},
                        {"end_m", {line.end_m.x(), line.end_m.y()}},
                        {"cell_m", lm.cell_m},
                        {"mode", fast ? "fast" : "full"}};
    o.traces = static_cast<std::size_t>(lm.traces);
  };
  // A fast-mode line is one FDTD run on one thread: its lines run side by side. A full-mode line
  // runs its traces in parallel, one line after the other.
  if (fast) {
    parallelFor(static_cast<int>(lines.size()), options.threads,
                [&](int l) { simulateLine(static_cast<std::size_t>(l)); });
  } else {
    for (std::size_t l = 0; l < lines.size(); ++l) simulateLine(l);
  }
  std::size_t total = 0;
  std::vector<io::LabelledPoint> sparse;  // the reflection points at the apexes, all lines
  for (LineOutput& o : lines) {
    manifest["lines"].push_back(std::move(o.manifest_entry));
    sparse.insert(sparse.end(), o.sparse.begin(), o.sparse.end());
    total += o.traces;
  }
  io::writePly(objectSurfacePoints(scene, kSurfaceSpacing_m), folder / "objects_dense.ply",
               "gprmap ground truth: object surfaces, scene frame (m)");
  writeSparseTruth(sparse, folder);
  manifest["dense_truth"] = "objects_dense.ply";
  manifest["sparse_truth"] = "apexes_sparse.ply";
  scene.save(folder / "scene.json");
  writeFileAtomically(folder / "plan.json", plan_json.dump(2) + "\n");
  validateJson(manifest, embeddedSchema("survey_manifest.schema.json"),
               (target / "manifest.json").string());
  writeFileAtomically(folder / "manifest.json", manifest.dump(2) + "\n");
  staged.commit();
  return total;
}

SurveyTruth surveyTruth(const fs::path& folder) {
  const fs::path manifest_path = folder / "manifest.json";
  const json manifest = readValidatedJson(manifest_path.string(), "survey_manifest.schema.json");
  const Scene scene = Scene::load(folder / manifest.at("scene").get<std::string>());
  const SurveyPlan plan = SurveyPlan::load(folder / manifest.at("plan").get<std::string>(), scene);
  const json& lines = manifest.at("lines");
  if (lines.size() != plan.lines.size()) {
    throw FormatError(fmt::format("{}: {} lines, but its plan has {}", manifest_path.string(),
                                  lines.size(), plan.lines.size()));
  }
  SurveyTruth out;
  out.folder = folder;
  out.pulse_delay_ns = pulseDelay_ns(plan);
  for (std::size_t l = 0; l < plan.lines.size(); ++l) {
    const LineModel lm = buildLineModel(scene, plan.lines[l], plan.antenna, plan.model);
    const int traces = lines[l].at("traces").get<int>();
    if (lm.traces != traces) {
      throw FormatError(fmt::format("{}: line {} has {} traces, but its plan gives {}",
                                    manifest_path.string(), l, traces, lm.traces));
    }
    out.files.push_back(lines[l].at("ground_truth").get<std::string>());
    out.lines.push_back(planLineTruth(scene, lm, plan));
  }
  return out;
}

void writeSurveyTruth(const SurveyTruth& truth) {
  std::vector<io::LabelledPoint> sparse;
  for (std::size_t l = 0; l < truth.lines.size(); ++l)
    writeLineTruth(truth.folder / truth.files[l], l, truth.pulse_delay_ns, truth.lines[l], sparse);
  writeSparseTruth(sparse, truth.folder);
}

}  // namespace gprmap::sim
