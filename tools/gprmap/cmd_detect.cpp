// gprmap detect FILE [--method classical|parnet] [--weights W] [--classifier-weights W]
//               [--no-classes] [--trace-spacing-m D]
//               [--velocity V] [--time-zero-ns T] [--antenna-height-m H] [--pick-lag-periods P]
//               [--frequency-mhz F]
//               [--keep-echoes] [--channel N] [--json] [--overlay OUT.png]

#include <fmt/format.h>

#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "gprmap/core/atomic_file.h"
#include "gprmap/core/classes.h"
#include "gprmap/core/error.h"
#include "gprmap/core/logging.h"
#include "gprmap/core/units.h"
#include "gprmap/detect/detector.h"
#include "gprmap/io/gpr_file.h"
#include "gprmap/io/radargram_image.h"

namespace gprmap::cli {
namespace {

struct DetectArgs {
  std::string input;
  std::string method = "parnet";  // ahead of the classical detector (models/parnet.md)
  std::string weights, classifier_weights;
  bool no_classes = false;
  std::string overlay;
  std::size_t channel = 0;
  bool json = false;
  int threads = 1;
  double score_threshold = detect::ParNetOptions{}.score_threshold;
  bool keep_echoes = false;
  std::optional<double> trace_spacing_m, velocity_m_per_ns, time_zero_ns, frequency_mhz, offset_m;
  double antenna_height_m = 0.0;
  double pick_lag_periods = detect::BscanPrepOptions{}.pick_lag_periods;
};

std::vector<io::ImageMarker> detectionMarkers(const detect::DetectionResult& r,
                                              const Radargram& rg) {
  std::vector<io::ImageMarker> markers;
  const double zero = rg.timeZero_s();
  for (std::size_t k = 0; k < r.detections.size(); ++k) {
    const detect::Detection& d = r.detections[k];
    for (const detect::ImagePoint& p : d.curve)
      markers.push_back(
          {p.trace, zero + units::nsToS(p.time_ns), io::ImageMarker::Kind::kCurve, ""});
    for (const detect::ImagePoint& p : d.candidate.keypoints)
      markers.push_back({p.trace, zero + units::nsToS(p.time_ns), io::ImageMarker::Kind::kEnd, ""});
    markers.push_back({d.apex_trace, zero + units::nsToS(d.apex_time_ns),
                       io::ImageMarker::Kind::kApex, fmt::format("{} {:.2f} m", k + 1, d.depth_m)});
  }
  return markers;
}

/// The detections' times moved from the detector's axis (from the first sample) to the data's
/// (the file's own, on which --time-zero-ns is given and the overlay is drawn): `zero_ns`, the
/// recording time of the first sample, is added to each.
nlohmann::json onDataAxis(nlohmann::json detections, double zero_ns) {
  for (nlohmann::json& d : detections) {
    d["apex_time_ns"] = d["apex_time_ns"].get<double>() + zero_ns;
    for (const int k : {2, 3}) d["box"][k] = d["box"][k].get<double>() + zero_ns;
    for (nlohmann::json& p : d["keypoints"]) p[1] = p[1].get<double>() + zero_ns;
  }
  return detections;
}

/// A warning when the velocity the depths use, fitted on this line, lies more than 30 % from the
/// one the header's permittivity gives (GSSI files: the operator's setting). One fit to a dipping
/// reflector or a flank can set a line's velocity; the header is no measurement either, so the
/// user is told both and how to choose.
void warnAgainstHeaderVelocity(const std::vector<detect::Detection>& detections,
                               const io::GprFileInfo& info, const std::string& path) {
  if (!info.relative_permittivity) return;
  const double header =
      units::kSpeedOfLight_m_per_s * 1e-9 / std::sqrt(*info.relative_permittivity);
  for (const detect::Detection& d : detections) {
    if (d.velocity_source != detect::VelocitySource::kLine &&
        d.velocity_source != detect::VelocitySource::kOwnFit)
      continue;
    if (std::abs(d.velocity_m_per_ns - header) <= 0.3 * header) return;
    log::warn(
        "{}: the depths use the fitted velocity {:.4f} m/ns, {:+.0f} % from the {:.4f} m/ns of the "
        "header's permittivity {:g}; if the fit is wrong (a dipping reflector, a flank), give "
        "--velocity",
        path, d.velocity_m_per_ns, 100.0 * (d.velocity_m_per_ns / header - 1.0), header,
        *info.relative_permittivity);
    return;
  }
}

/// Tells the user when --trace-spacing-m replaces a spacing the file gives (its header's, or the
/// median step of its positions or GNSS fixes) that differs from it by more than 1 %.
void noteReplacedSpacing(const Radargram& rg, double given_m, const std::string& path) {
  const std::optional<std::vector<double>> own = detect::fileAlongLineDistances_m(rg);
  if (!own) return;
  const double median = detect::medianSpacing(*own);
  if (median > 0.0 && std::abs(given_m - median) > 0.01 * median)
    log::info("{}: --trace-spacing-m {:g} m replaces the file's {:.4g} m", path, given_m, median);
}

void runDetect(const DetectArgs& a) {
  if (!a.overlay.empty()) {
    requireOutputFolder(a.overlay);
    io::requirePngName(a.overlay);
  }
  io::GprFile file = io::readGprFile(a.input);
  const Radargram rg = takeChannel(file, a.channel, a.input);
  if (a.trace_spacing_m) noteReplacedSpacing(rg, *a.trace_spacing_m, a.input);
  detect::DetectorOptions options;
  options.method = detect::detectMethodFromName(a.method);
  options.parnet_weights = a.weights;
  options.apex_classifier_weights = a.classifier_weights;
  options.classify_apexes = !a.no_classes;
  options.parnet.threads = a.threads;
  options.parnet.score_threshold = a.score_threshold;
  options.fit.velocity_m_per_ns = a.velocity_m_per_ns;
  if (a.keep_echoes) options.echo_traces = 0.0;
  const detect::HyperbolaDetector detector(options);
  detect::BscanPrepOptions prep;
  prep.trace_spacing_m = a.trace_spacing_m;
  const double zero_ns = units::sToNs(rg.timeZero_s());  // the data axis's time of sample 0
  if (a.time_zero_ns) {
    if (*a.time_zero_ns < zero_ns)
      throw ConfigError(
          fmt::format("{}: a time zero of {:g} ns (--time-zero-ns) lies before the "
                      "record, which starts at {:.3g} ns",
                      a.input, *a.time_zero_ns, zero_ns));
    prep.time_zero_ns = *a.time_zero_ns - zero_ns;
  }
  prep.offset_m = a.offset_m;
  prep.antenna_height_m = a.antenna_height_m;
  prep.pick_lag_periods = a.pick_lag_periods;
  if (a.frequency_mhz) prep.frequency_hz = units::mhzToHz(*a.frequency_mhz);
  const detect::DetectionResult r = detector.detect(rg, prep, a.input);
  warnAgainstHeaderVelocity(r.detections, file.info, a.input);
  for (std::size_t k = 0; k < r.detections.size(); ++k)
    if (r.detections[k].depth_m < 1e-6)  // the depth search's floor: no depth explains the time
      log::warn(
          "{}: detection {} (trace {:.1f}) arrives no later than a reflection from the surface "
          "would with an offset of {:.3f} m at {:.4f} m/ns: depth 0; check --offset-m and "
          "--time-zero-ns",
          a.input, k + 1, r.detections[k].apex_trace, r.bscan.offset_m,
          r.detections[k].velocity_m_per_ns);
  if (!a.overlay.empty()) {
    io::RadargramImageOptions image;
    image.markers = detectionMarkers(r, rg);
    image.title =
        fmt::format("{}: {} hyperbola(s), {}", std::filesystem::path(a.input).filename().string(),
                    r.detections.size(), a.method);
    io::writeRadargramPng(rg, a.overlay, image);
  }
  if (a.json) {
    fmt::print("{}\n", onDataAxis(detect::toJson(r.detections), zero_ns).dump(2));
    return;
  }
  fmt::print("{}: {} hyperbola(s) by {} (time zero {:.3f} ns, {:.0f} MHz, offset {:.3f} m)\n",
             a.input, r.detections.size(), a.method, units::sToNs(r.bscan.time_zero_s) + zero_ns,
             units::hzToMhz(r.bscan.frequency_hz), r.bscan.offset_m);
  if (!r.detections.empty())
    fmt::print("  #  apex trace  time ns     x m  depth m  v m/ns  radius m  score  class\n");
  for (std::size_t k = 0; k < r.detections.size(); ++k) {
    const detect::Detection& d = r.detections[k];
    std::string cls = "-";
    if (!d.class_probability.empty()) {
      const std::size_t best = detect::mostProbableIndex(d.class_probability);
      cls = fmt::format("{} {:.2f}", className(static_cast<int>(best) + 1),
                        d.class_probability[best]);
    }
    fmt::print("{:3d}  {:10.2f}  {:7.3f}  {:6.3f}  {:7.3f}  {:6.4f}  {:>8}  {:5.2f}  {}\n", k + 1,
               d.apex_trace, d.apex_time_ns + zero_ns, d.x_m, d.depth_m, d.velocity_m_per_ns,
               d.radius_m ? fmt::format("{:.3f}", *d.radius_m) : "-", d.candidate.score, cls);
  }
  if (!a.overlay.empty()) fmt::print("wrote {}\n", a.overlay);
}

}  // namespace

void registerDetect(CLI::App& app) {
  auto args = std::make_shared<DetectArgs>();
  CLI::App* cmd = app.add_subcommand(
      "detect", "Find reflection hyperbolas in a B-scan and fit depth, velocity and radius");
  cmd->add_option("input", args->input, "GPR file: .dzt, .dt1, .rd3, .rd7, .sgy, gprMax .out")
      ->required();
  cmd->add_option("--method", args->method, "detector (models/parnet.md compares them)")
      ->check(CLI::IsMember({"parnet", "classical"}))
      ->capture_default_str();
  cmd->add_option("--weights", args->weights, "ParNet weights (default: models/parnet.pt)");
  addApexClassifierOptions(cmd, args->classifier_weights, args->no_classes);
  cmd->add_option("--trace-spacing-m", args->trace_spacing_m,
                  "trace spacing, replacing the file's (default: the file's positions or "
                  "spacing, else its GNSS fixes; gprMax merged outputs have none)")
      ->check(kTraceSpacing);
  cmd->add_option("--velocity", args->velocity_m_per_ns,
                  "known velocity [m/ns]: fit only position and depth")
      ->check(numberIn(0.01, 0.3));
  cmd->add_option(
         "--time-zero-ns", args->time_zero_ns,
         "time of the pulse's departure on the data's axis (default: the file's, else from the "
         "direct wave)")
      ->check(kNonNegativeNumber);
  cmd->add_option("--offset-m", args->offset_m,
                  "Tx-Rx separation (default: the file's antenna or positions, else 0)")
      ->check(numberIn(0.0, 100.0));
  cmd->add_option("--antenna-height-m", args->antenna_height_m, "antenna height above the ground")
      ->check(numberIn(0.0, 10.0))
      ->capture_default_str();
  cmd->add_option("--pick-lag-periods", args->pick_lag_periods,
                  "how much later than a reflection's arrival its envelope peaks [periods]")
      ->check(numberIn(0.0, 1.0))
      ->capture_default_str();
  cmd->add_option("--frequency-mhz", args->frequency_mhz,
                  "dominant frequency (default: the file's antenna, else the spectrum's peak)")
      ->check(kPositiveNumber);
  cmd->add_option("--score-threshold", args->score_threshold, "ParNet objectness threshold")
      ->check(numberIn(0.0, 1.0))
      ->capture_default_str();
  addKeepEchoesFlag(cmd, args->keep_echoes);
  addChannelOption(cmd, args->channel);
  cmd->add_option("--threads", args->threads, "ParNet threads (0 = all cores)")
      ->check(CLI::Range(0, 1024))
      ->capture_default_str();
  cmd->add_flag("--json", args->json, "print the detections as JSON");
  cmd->add_option("--overlay", args->overlay, "draw the detections over the B-scan (.png)");
  cmd->callback([args] { runDetect(*args); });
}

}  // namespace gprmap::cli
