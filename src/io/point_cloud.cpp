#include "gprmap/io/point_cloud.h"

#include <fmt/format.h>

#include <cmath>
#include <cstring>
#include <sstream>

#include "byte_reader.h"
#include "gprmap/core/atomic_file.h"
#include "gprmap/core/classes.h"
#include "gprmap/core/error.h"

namespace gprmap::io {
namespace {

constexpr std::size_t kVertexBytes = 3 * 4 + 1 + 4 + 4;  // x y z, class, confidence, instance

template <typename T>
void append(std::string& out, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  out.append(b, sizeof(T));
}

}  // namespace

void writePly(const std::vector<LabelledPoint>& points, const std::filesystem::path& path,
              const std::string& comment) {
  std::string out = fmt::format(
      "ply\nformat binary_little_endian 1.0\ncomment {}\nelement vertex {}\nproperty float x\n"
      "property float y\nproperty float z\nproperty uchar class\nproperty float confidence\n"
      "property int instance\nend_header\n",
      comment, points.size());
  out.reserve(out.size() + points.size() * kVertexBytes);
  for (const LabelledPoint& p : points) {
    append(out, p.position_m.x());
    append(out, p.position_m.y());
    append(out, p.position_m.z());
    append(out, p.class_id);
    append(out, p.confidence);
    append(out, p.instance);
  }
  writeFileAtomically(path, out);
}

std::vector<LabelledPoint> readPly(const std::filesystem::path& path) {
  const std::string name = path.string();
  const std::vector<std::uint8_t> bytes = detail::readFileBytes(path);
  const std::string text(bytes.begin(), bytes.end());
  const auto end = text.find("end_header\n");
  if (text.rfind("ply\n", 0) != 0 || end == std::string::npos) {
    throw FormatError(fmt::format("{}: not a PLY file (no 'ply' magic or no end_header)", name));
  }
  std::istringstream header(text.substr(0, end));
  std::string line, format;
  std::size_t count = 0;
  std::vector<std::string> properties;
  while (std::getline(header, line)) {
    std::istringstream f(line);
    std::string word;
    f >> word;
    if (word == "format") f >> format;
    if (word == "element") {
      std::string what;
      f >> what >> count;
      if (what != "vertex")
        throw FormatError(fmt::format("{}: element '{}' is not supported", name, what));
    }
    if (word == "property") {
      std::string type, prop;
      f >> type >> prop;
      properties.push_back(prop);
    }
  }
  const std::vector<std::string> expected = {"x", "y", "z", "class", "confidence", "instance"};
  if (properties != expected) {
    throw FormatError(
        fmt::format("{}: vertex properties must be x y z class confidence instance", name));
  }
  const std::size_t data = end + std::strlen("end_header\n");
  // Every vertex takes at least kVertexBytes (binary) or 12 characters (ascii): a header that
  // announces more than the file can hold is refused before anything is allocated.
  const std::size_t smallest_vertex = format == "ascii" ? 12 : kVertexBytes;
  if (count > (bytes.size() - data) / smallest_vertex) {
    throw FormatError(
        fmt::format("{}: the header announces {} vertices, more than the {} bytes "
                    "after it can hold (truncated?)",
                    name, count, bytes.size() - data));
  }
  std::vector<LabelledPoint> points(count);
  if (format == "binary_little_endian") {
    const detail::ByteReader r(bytes, name);
    r.require(data, count * kVertexBytes, "the vertices the header announces");
    for (std::size_t i = 0; i < count; ++i) {
      const std::size_t at = data + i * kVertexBytes;
      points[i].position_m = {r.le<float>(at, "x"), r.le<float>(at + 4, "y"),
                              r.le<float>(at + 8, "z")};
      points[i].class_id = r.le<std::uint8_t>(at + 12, "class");
      points[i].confidence = r.le<float>(at + 13, "confidence");
      points[i].instance = r.le<std::int32_t>(at + 17, "instance");
    }
  } else if (format == "ascii") {
    std::istringstream body(text.substr(data));
    for (std::size_t i = 0; i < count; ++i) {
      int cls = 0;
      if (!(body >> points[i].position_m.x() >> points[i].position_m.y() >>
            points[i].position_m.z() >> cls >> points[i].confidence >> points[i].instance)) {
        throw FormatError(
            fmt::format("{}: vertex {} of {} is missing or malformed", name, i, count));
      }
      if (cls < 0 || cls > 255)
        throw FormatError(fmt::format("{}: vertex {} has class {}, not a class id", name, i, cls));
      points[i].class_id = static_cast<std::uint8_t>(cls);
    }
  } else {
    throw FormatError(fmt::format("{}: PLY format '{}' is not supported", name, format));
  }
  const int classes = static_cast<int>(classList().size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].position_m.allFinite() || !std::isfinite(points[i].confidence))
      throw FormatError(fmt::format("{}: vertex {} has a non-finite value", name, i));
    if (points[i].class_id >= classes)
      throw FormatError(fmt::format("{}: vertex {} has class {}, not a known class id", name, i,
                                    int(points[i].class_id)));
  }
  return points;
}

}  // namespace gprmap::io
