#pragma once
/// \file
/// Labelled point clouds as PLY files (binary little-endian, readable by PCL, CloudCompare and
/// MeshLab): per vertex float x, y, z, uchar class (schemas/classes.json), float confidence and
/// int instance (object id, -1 for none). Coordinates in the frame the caller states in the
/// header comment (e.g. the scene frame).

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace gprmap::io {

struct LabelledPoint {
  Eigen::Vector3f position_m = Eigen::Vector3f::Zero();
  std::uint8_t class_id = 0;
  float confidence = 1.0f;
  std::int32_t instance = -1;
};

/// Writes `points` atomically; `comment` (one line) names the frame and origin. Throws IoError.
void writePly(const std::vector<LabelledPoint>& points, const std::filesystem::path& path,
              const std::string& comment);

/// Reads a PLY written by writePly (binary little-endian or ASCII with the same properties).
/// Throws IoError or FormatError naming the file and the problem.
std::vector<LabelledPoint> readPly(const std::filesystem::path& path);

}  // namespace gprmap::io
