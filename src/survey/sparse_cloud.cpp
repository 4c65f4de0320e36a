#include "gprmap/survey/sparse_cloud.h"

#include <fmt/format.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "gprmap/core/atomic_file.h"
#include "gprmap/core/error.h"
#include "gprmap/core/text.h"

namespace gprmap::survey {
namespace {

template <typename T>
void append(std::string& out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));  // x86-64 and aarch64 are little-endian
  out.append(bytes, sizeof(T));
}

float radiusOrNan(const SparsePoint& p) {
  return p.radius_m ? static_cast<float>(*p.radius_m) : std::numeric_limits<float>::quiet_NaN();
}

std::string plyContent(const SparseCloud& c) {
  std::string out = fmt::format(
      "ply\nformat binary_little_endian 1.0\ncomment gprmap sparse cloud\ncomment crs {}\n"
      "comment survey {}\nelement vertex {}\nproperty double x\nproperty double y\n"
      "property double z\nproperty uchar class\nproperty float confidence\n"
      "property float depth_m\nproperty int line\nproperty float trace\nproperty float radius_m\n"
      "property int object\n"
      "end_header\n",
      c.crs.name(), c.survey_id, c.points.size());
  for (const SparsePoint& p : c.points) {
    append(out, p.position_P.x());
    append(out, p.position_P.y());
    append(out, p.position_P.z());
    append(out, static_cast<std::uint8_t>(p.class_id));
    append(out, p.confidence);
    append(out, static_cast<float>(p.depth_m));
    append(out, static_cast<std::int32_t>(p.line));
    append(out, static_cast<float>(p.trace));
    append(out, radiusOrNan(p));
    append(out, static_cast<std::int32_t>(p.object));
  }
  return out;
}

std::string pcdContent(const SparseCloud& c) {
  std::string out = fmt::format(
      "# .PCD v0.7 - gprmap sparse cloud, crs {}, survey {}\nVERSION 0.7\n"
      "FIELDS x y z class confidence depth_m line trace radius_m object\n"
      "SIZE 8 8 8 1 4 4 4 4 4 4\nTYPE F F F U F F I F F I\nCOUNT 1 1 1 1 1 1 1 1 1 1\n"
      "WIDTH {}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {}\nDATA ascii\n",
      c.crs.name(), c.survey_id, c.points.size(), c.points.size());
  for (const SparsePoint& p : c.points) {
    out +=
        fmt::format("{:.4f} {:.4f} {:.4f} {} {:.4f} {:.4f} {} {:.3f} {} {}\n", p.position_P.x(),
                    p.position_P.y(), p.position_P.z(), p.class_id, p.confidence, p.depth_m, p.line,
                    p.trace, p.radius_m ? fmt::format("{:.4f}", *p.radius_m) : "nan", p.object);
  }
  return out;
}

}  // namespace

Pose poseAtTrace(const std::vector<Pose>& poses, double trace) {
  const double last = static_cast<double>(poses.size()) - 1.0;
  const double t = std::clamp(trace, 0.0, last);
  const std::size_t i = std::min(static_cast<std::size_t>(t), poses.size() - 1);
  if (i + 1 >= poses.size()) return poses[i];
  const double w = t - static_cast<double>(i);
  Pose p;
  p.position_P = (1.0 - w) * poses[i].position_P + w * poses[i + 1].position_P;
  p.q_P_B = poses[i].q_P_B.slerp(w, poses[i + 1].q_P_B).normalized();
  return p;
}

std::vector<SparsePoint> pointsFromDetections(const std::vector<detect::Detection>& detections,
                                              const std::vector<Pose>& poses, int line,
                                              double antenna_height_m) {
  std::vector<SparsePoint> out;
  if (poses.empty()) return out;
  const double last = static_cast<double>(poses.size()) - 1.0;
  for (const detect::Detection& d : detections) {
    if (!(d.apex_trace >= 0.0 && d.apex_trace <= last) || !std::isfinite(d.depth_m)) continue;
    const Pose pose = poseAtTrace(poses, d.apex_trace);
    SparsePoint p;
    const double below_antennas_m = d.depth_m + antenna_height_m;
    p.position_P = pose.q_P_B * Eigen::Vector3d(0.0, 0.0, -below_antennas_m) + pose.position_P;
    p.depth_m = d.depth_m;
    p.confidence = static_cast<float>(std::clamp(d.candidate.score, 0.0, 1.0));
    p.line = line;
    p.trace = d.apex_trace;
    p.radius_m = d.radius_m;
    p.class_probability = d.class_probability;
    out.push_back(p);
  }
  return out;
}

void writeSparseCloud(const SparseCloud& cloud, const std::filesystem::path& path) {
  const std::string ext = text::toLower(path.extension().string());
  if (ext == ".ply") {
    writeFileAtomically(path, plyContent(cloud));
  } else if (ext == ".pcd") {
    writeFileAtomically(path, pcdContent(cloud));
  } else {
    throw ConfigError(
        fmt::format("{}: unknown point-cloud extension '{}' (.ply or .pcd)", path.string(), ext));
  }
}

}  // namespace gprmap::survey
