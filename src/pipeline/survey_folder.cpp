#include "gprmap/pipeline/survey_folder.h"

#include <fmt/format.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <set>

#include "gprmap/core/error.h"
#include "gprmap/core/file_checksum.h"
#include "gprmap/core/json_schema.h"
#include "gprmap/core/text.h"
#include "gprmap/core/units.h"
#include "gprmap/sim/survey_line.h"
#include "gprmap/sim/waveform.h"

namespace gprmap::pipeline {
namespace fs = std::filesystem;
namespace {

bool isGprFile(const fs::path& p) {
  static const char* kExtensions[] = {".dzt", ".dt1", ".rd3", ".rd7", ".sgy", ".segy", ".out"};
  const std::string ext = text::toLower(p.extension().string());
  return std::any_of(std::begin(kExtensions), std::end(kExtensions),
                     [&](const char* e) { return ext == e; });
}

fs::path requireFile(const fs::path& folder, const std::string& name, const fs::path& listed_in) {
  const fs::path p = folder / name;
  if (!fs::exists(p)) {
    throw FormatError(
        fmt::format("{}: lists {}, which does not exist", listed_in.string(), p.string()));
  }
  return p;
}

SurveyInput readSimulated(const fs::path& folder) {
  const fs::path manifest_path = folder / "manifest.json";
  const nlohmann::json manifest =
      readValidatedJson(manifest_path.string(), "survey_manifest.schema.json");
  SurveyInput in;
  in.folder = folder;
  in.simulated = true;
  in.scene = requireFile(folder, manifest.at("scene"), manifest_path);
  const fs::path plan_path = requireFile(folder, manifest.at("plan"), manifest_path);
  const nlohmann::json plan = readValidatedJson(plan_path.string(), "survey_plan.schema.json");
  const sim::AntennaSpec defaults;
  in.antenna_height_m = plan.value("height_m", defaults.height_m);
  in.offset_m = plan.value("offset_m", defaults.offset_m);
  in.frequency_hz = units::mhzToHz(plan.at("frequency_mhz").get<double>());
  in.time_zero_ns = units::sToNs(
      sim::Waveform{"pulse", sim::WaveformType::kRicker, 1.0, *in.frequency_hz}.onset_s());
  std::set<int> ids;
  std::set<fs::path> bscans;
  for (const nlohmann::json& l : manifest.at("lines")) {
    SurveyLineInput line;
    line.id = l.at("id");
    line.bscan = requireFile(folder, l.at("bscan"), manifest_path);
    line.trajectory = requireFile(folder, l.at("trajectory"), manifest_path);
    line.ground_truth = requireFile(folder, l.at("ground_truth"), manifest_path);
    line.traces = l.at("traces").get<std::size_t>();
    if (!ids.insert(line.id).second)
      throw FormatError(
          fmt::format("{}: two lines have the id {}", manifest_path.string(), line.id));
    if (!bscans.insert(fs::weakly_canonical(line.bscan)).second)
      throw FormatError(fmt::format("{}: two lines name the B-scan {}", manifest_path.string(),
                                    line.bscan.string()));
    in.lines.push_back(line);
  }
  if (in.lines.empty())
    throw FormatError(fmt::format("{}: the survey has no lines", manifest_path.string()));
  return in;
}

}  // namespace

SurveyInput readSurveyFolder(const fs::path& folder) {
  if (!fs::is_directory(folder)) {
    throw IoError(fmt::format("{}: no such survey folder", folder.string()));
  }
  if (fs::exists(folder / "manifest.json")) return readSimulated(folder);
  SurveyInput in;
  in.folder = folder;
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(folder)) {
    if (entry.is_regular_file() && isGprFile(entry.path())) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  int id = 0;
  for (const fs::path& f : files) {
    SurveyLineInput line;
    line.id = id++;
    line.bscan = f;
    for (const char* ext : {".csv", ".nmea", ".gps"}) {
      fs::path candidate = f;
      candidate.replace_extension(ext);
      if (fs::exists(candidate)) {
        line.trajectory = candidate;
        break;
      }
    }
    in.lines.push_back(line);
  }
  if (in.lines.empty()) {
    throw FormatError(fmt::format(
        "{}: the survey has no lines (no manifest.json and no GPR files .dzt/.dt1/.rd3/.sgy/.out)",
        folder.string()));
  }
  return in;
}

std::string surveyFingerprint(const SurveyInput& survey) {
  std::vector<fs::path> files;
  std::set<fs::path> taken;
  const auto take = [&](const fs::path& f) {
    if (!f.empty() && taken.insert(f).second) files.push_back(f);
  };
  for (const SurveyLineInput& line : survey.lines) {
    // The B-scan and its companions of the same stem, which the readers take with it (a DZT's
    // DZG fixes, a DT1's HD header and GPS, an RD3's RAD and COR), in name order.
    std::vector<fs::path> same_stem;
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(line.bscan.parent_path(), ec))
      if (entry.is_regular_file(ec) && entry.path().stem() == line.bscan.stem())
        same_stem.push_back(entry.path());
    std::sort(same_stem.begin(), same_stem.end());
    take(line.bscan);
    for (const fs::path& f : same_stem) take(f);
    // A DT1's track in projected coordinates, which its reader takes from the folder.
    const fs::path xyz = line.bscan.parent_path() / "GPS.xyz";
    if (text::toLower(line.bscan.extension().string()) == ".dt1" && fs::is_regular_file(xyz, ec))
      take(xyz);
    take(line.trajectory);
    take(line.ground_truth);
  }
  return filesFingerprint(files);
}

}  // namespace gprmap::pipeline
