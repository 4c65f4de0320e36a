// gprmap plot IN -o OUT.png [--chain CHAIN.json] [--velocity V] [--truth TRUTH.json] [--channel N]
//             [--component Ez]

#include <fmt/format.h>

#include <memory>

#include "commands.h"
#include "gprmap/core/atomic_file.h"
#include "gprmap/core/error.h"
#include "gprmap/core/json_schema.h"
#include "gprmap/io/gpr_file.h"
#include "gprmap/io/gprmax_output.h"
#include "gprmap/io/radargram_image.h"
#include "gprmap/proc/chain.h"

namespace gprmap::cli {
namespace {

struct PlotArgs {
  std::string input;
  std::string output;
  std::string chain;
  std::string truth;
  std::string component = "Ez";
  std::size_t channel = 0;
  double velocity_m_per_ns = 0.0;
  io::RadargramImageOptions image;
};

/// Ground-truth keypoints and curves of a survey line (line_NNN_truth.json) as picture markers, on
/// the B-scan's own time axis (the truth's times plus its time_zero_ns).
std::vector<io::ImageMarker> truthMarkers(const std::string& path) {
  const nlohmann::json doc = readValidatedJson(path, "ground_truth.schema.json");
  const double zero_ns = doc.at("time_zero_ns");
  std::vector<io::ImageMarker> markers;
  auto at = [&](const nlohmann::json& p, io::ImageMarker::Kind kind, std::string label = "") {
    markers.push_back(
        {p.at(0).get<double>(), (p.at(1).get<double>() + zero_ns) * 1e-9, kind, std::move(label)});
  };
  for (const nlohmann::json& h : doc.at("hyperbolas")) {
    for (const nlohmann::json& c : h.at("curve")) at(c, io::ImageMarker::Kind::kCurve);
    at({h["left"]["trace"], h["left"]["time_ns"]}, io::ImageMarker::Kind::kEnd);
    at({h["right"]["trace"], h["right"]["time_ns"]}, io::ImageMarker::Kind::kEnd);
    at({h["apex"]["trace"], h["apex"]["time_ns"]}, io::ImageMarker::Kind::kApex,
       h.at("object").get<std::string>());
  }
  return markers;
}

void runPlot(PlotArgs a) {
  requireOutputFolder(a.output);
  io::requirePngName(a.output);
  const std::optional<proc::Chain> chain =
      a.chain.empty() ? std::nullopt : std::optional<proc::Chain>(proc::Chain::load(a.chain));
  Radargram rg;
  if (io::formatFromExtension(a.input) == io::GprFormat::kGprMax) {
    rg = io::toRadargram(io::readGprMaxOutput(a.input), a.input, a.component);
    rg.requireFiniteSamples(a.input);
  } else {
    io::GprFile file = io::readGprFile(a.input);
    rg = takeChannel(file, a.channel, a.input);
  }
  if (chain) chain->apply(rg);
  if (!a.truth.empty()) a.image.markers = truthMarkers(a.truth);
  if (a.velocity_m_per_ns > 0.0) a.image.velocity_m_per_ns = a.velocity_m_per_ns;
  io::writeRadargramPng(rg, a.output, a.image);
  fmt::print("wrote {}: {} traces x {} samples{}\n", a.output, rg.traces(), rg.samples(),
             chain ? fmt::format(" after {} processing step(s)", chain->size()) : "");
}

}  // namespace

void registerPlot(CLI::App& app) {
  auto args = std::make_shared<PlotArgs>();
  CLI::App* cmd = app.add_subcommand(
      "plot",
      "Draw a radargram (any readable GPR file) as a PNG with distance, time and depth axes");
  cmd->add_option("input", args->input, "GPR file: .dzt, .dt1, .rd3, .rd7, .sgy, gprMax .out")
      ->required();
  cmd->add_option("-o,--output", args->output, "picture to write (.png)")->required();
  cmd->add_option("--chain", args->chain, "process with this chain (JSON) before drawing");
  cmd->add_option("--velocity", args->velocity_m_per_ns, "velocity for a depth axis [m/ns]")
      ->check(numberIn(0.0, 0.3));
  cmd->add_option("--component", args->component, "field component of a gprMax file")
      ->capture_default_str();
  addChannelOption(cmd, args->channel);
  cmd->add_option("--clip-percentile", args->image.clip_percentile,
                  "clip amplitudes at this percentile of |value|")
      ->check(numberIn(1.0, 100.0))
      ->capture_default_str();
  cmd->add_option("--title", args->image.title, "title (default: the file name)");
  cmd->add_option("--truth", args->truth,
                  "draw the ground-truth hyperbolas of a simulated line (line_NNN_truth.json)");
  cmd->callback([args] { runPlot(*args); });
}

}  // namespace gprmap::cli
