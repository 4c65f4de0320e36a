#pragma once
/// \file
/// What a survey folder holds, as the main job reads it:
/// - a simulated survey (`manifest.json` of `gprmap simulate`, sim/survey.h): its lines, their
///   trajectories and ground truth, and the plan's antenna facts (height above the ground, Tx-Rx
///   offset, frequency; time zero at the Ricker pulse's onset, which the simulator delays by
///   sqrt(2)/f);
/// - any other folder: every GPR file in it (.dzt, .dt1, .rd3, .rd7, .sgy, .segy, .out), in name
///   order, each with the trajectory beside it of the same stem (.csv, .nmea or .gps, in that
///   order of preference) or else the GNSS fixes the file carries (a GSSI line's DZG, which io
///   ties to traces).

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace gprmap::pipeline {

struct SurveyLineInput {
  int id = 0;
  std::filesystem::path bscan;
  std::filesystem::path trajectory;    ///< empty: the line's own GNSS fixes
  std::filesystem::path ground_truth;  ///< simulated surveys only
  std::optional<std::size_t> traces;   ///< what a simulated survey's manifest lists
};

struct SurveyInput {
  std::filesystem::path folder;
  bool simulated = false;
  std::filesystem::path scene;  ///< simulated surveys: the scene.json simulated
  std::vector<SurveyLineInput> lines;
  std::optional<double> antenna_height_m;
  std::optional<double> offset_m;
  std::optional<double> frequency_hz;
  std::optional<double> time_zero_ns;
};

/// Throws IoError (no such folder), FormatError (a malformed manifest or plan, a survey without
/// lines, a listed file missing), naming the file.
SurveyInput readSurveyFolder(const std::filesystem::path& folder);

/// The fingerprint of a survey's data (filesFingerprint of its lines' files in line order: each
/// B-scan, the files beside it of the same stem (headers, GNSS fixes), its trajectory and ground
/// truth): the same data copied elsewhere has the same one, a folder refilled with other data
/// another. Throws IoError naming an unreadable file.
std::string surveyFingerprint(const SurveyInput& survey);

}  // namespace gprmap::pipeline
