#include "gprmap/detect/labelled_lines.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "gprmap/core/classes.h"
#include "gprmap/core/csv_table.h"
#include "gprmap/core/error.h"
#include "gprmap/core/json_schema.h"
#include "gprmap/detect/bscan_prep.h"
#include "gprmap/io/gpr_file.h"
#include "gprmap/proc/filters.h"

namespace gprmap::detect {
namespace {

ImagePoint keypoint(const nlohmann::json& k, double time_zero_ns) {
  return {k.at("trace").get<double>(), k.at("time_ns").get<double>() + time_zero_ns};
}

/// z of the trajectory's antenna midpoint at every trace (scene frame), from line_NNN.csv.
std::vector<double> trajectoryHeights(const std::filesystem::path& csv) {
  return csv::readColumns(csv, {"z_m"})[0];
}

void loadSurvey(const std::filesystem::path& folder, const std::string& soil,
                std::vector<LabelledLine>& out) {
  const nlohmann::json manifest =
      readValidatedJson((folder / "manifest.json").string(), "survey_manifest.schema.json");
  const nlohmann::json plan =
      readJsonFile((folder / manifest.at("plan").get<std::string>()).string());
  const double height_m = plan.value("antenna", nlohmann::json::object()).value("height_m", 0.02);
  for (const nlohmann::json& entry : manifest.at("lines")) {
    LabelledLine line;
    line.bscan = folder / entry.at("bscan").get<std::string>();
    io::GprFile file = io::readGprFile(line.bscan);
    line.radargram = std::move(file.channels.at(0));
    line.antenna_height_m = height_m;
    line.soil = soil;
    const auto truth_path = folder / entry.at("ground_truth").get<std::string>();
    const nlohmann::json truth = readValidatedJson(truth_path.string(), "ground_truth.schema.json");
    const std::vector<double> z =
        trajectoryHeights(folder / entry.at("trajectory").get<std::string>());
    if (z.size() != line.radargram.traces())
      throw FormatError(fmt::format("{}: {} rows for {} traces", entry.at("trajectory").dump(),
                                    z.size(), line.radargram.traces()));
    line.time_zero_ns = truth.at("time_zero_ns").get<double>();
    const std::vector<double> x_m = proc::traceDistances_m(line.radargram, 0.02);
    for (const nlohmann::json& h : truth.at("hyperbolas")) {
      HyperbolaLabel label;
      label.left = keypoint(h.at("left"), line.time_zero_ns);
      label.apex = keypoint(h.at("apex"), line.time_zero_ns);
      label.right = keypoint(h.at("right"), line.time_zero_ns);
      const nlohmann::json& box = h.at("box");
      label.box = {box.at("trace_min").get<double>(), box.at("trace_max").get<double>(),
                   box.at("time_min_ns").get<double>() + line.time_zero_ns,
                   box.at("time_max_ns").get<double>() + line.time_zero_ns};
      label.class_id = classId(h.at("class").get<std::string>());
      label.object = h.value("object", std::string());
      label.velocity_m_per_ns = h.at("velocity_m_per_ns").get<double>();
      label.apex_in_line = h.value("apex_in_line", true);
      // Where the object is (its top), which in a heterogeneous soil lies a few traces from the
      // B-scan's apex (ground_truth.h): what the depth and horizontal errors are measured against.
      const double object_trace = h.value("object_trace", label.apex.trace);
      const std::size_t top_trace = static_cast<std::size_t>(
          std::clamp(std::lround(object_trace), 0l, static_cast<long>(z.size()) - 1));
      label.depth_m = z[top_trace] - height_m - h.at("apex_point_m").at(2).get<double>();
      label.x_m = distanceAtTrace(x_m, object_trace);
      for (const nlohmann::json& point : h.at("curve"))
        label.curve.push_back(
            {point.at(0).get<double>(), point.at(1).get<double>() + line.time_zero_ns});
      line.hyperbolas.push_back(label);
    }
    out.push_back(std::move(line));
  }
}

}  // namespace

HyperbolaLabel nearApexPart(const HyperbolaLabel& label, double moveout_ns) {
  if (label.curve.empty()) return label;
  const double limit = label.apex.time_ns + moveout_ns;
  // The curve point nearest the apex, then outwards while the curve stays within the limit.
  std::size_t centre = 0;
  for (std::size_t i = 1; i < label.curve.size(); ++i)
    if (std::abs(label.curve[i].trace - label.apex.trace) <
        std::abs(label.curve[centre].trace - label.apex.trace))
      centre = i;
  std::size_t first = centre, last = centre;
  while (first > 0 && label.curve[first - 1].time_ns <= limit) --first;
  while (last + 1 < label.curve.size() && label.curve[last + 1].time_ns <= limit) ++last;
  HyperbolaLabel part = label;
  part.left = label.curve[first];
  part.right = label.curve[last];
  part.box = {part.left.trace, part.right.trace, label.apex.time_ns,
              std::max({label.apex.time_ns, part.left.time_ns, part.right.time_ns})};
  return part;
}

std::vector<DatasetSurvey> datasetSurveys(const std::filesystem::path& folder,
                                          std::uint64_t* dataset_seed) {
  if (dataset_seed) *dataset_seed = 0;
  if (std::filesystem::exists(folder / "dataset.json")) {
    const nlohmann::json index =
        readValidatedJson((folder / "dataset.json").string(), "dataset.schema.json");
    if (dataset_seed) *dataset_seed = index.at("seed").get<std::uint64_t>();
    std::vector<DatasetSurvey> out;
    for (const nlohmann::json& scene : index.at("scenes"))
      out.push_back({folder / scene.at("folder").get<std::string>(),
                     scene.at("seed").get<std::uint64_t>(), scene.at("soil").get<std::string>()});
    return out;
  }
  if (std::filesystem::exists(folder / "manifest.json")) return {{folder, 0, ""}};
  throw IoError(fmt::format("{}: neither a data set (dataset.json) nor a survey (manifest.json)",
                            folder.string()));
}

std::vector<LabelledLine> loadLabelledLines(const std::filesystem::path& folder) {
  std::vector<LabelledLine> out;
  for (const DatasetSurvey& survey : datasetSurveys(folder))
    loadSurvey(survey.folder, survey.soil, out);
  if (out.empty())
    throw FormatError(fmt::format("{}: holds no lines (its surveys list none)", folder.string()));
  return out;
}

double lineFrequency_hz(const LabelledLine& line) {
  const double f = line.radargram.antenna().frequency_hz.value_or(0.0);
  return f > 0 ? f : dominantFrequency_hz(line.radargram);
}

BscanPrepOptions prepOptions(const LabelledLine& line) {
  BscanPrepOptions prep;
  prep.time_zero_ns = line.time_zero_ns;
  // A spacing given replaces the line's own distances: given only where the line has none.
  if (!line.radargram.alongLineDistances_m()) prep.trace_spacing_m = 0.02;
  prep.antenna_height_m = line.antenna_height_m;
  return prep;
}

}  // namespace gprmap::detect
