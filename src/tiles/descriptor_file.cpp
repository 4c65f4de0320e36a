#include "descriptor_file.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include "gprmap/core/atomic_file.h"
#include "gprmap/core/error.h"
#include "gprmap/core/input_file.h"

namespace gprmap::tiles::detail {
namespace {

constexpr char kMagic[8] = {'G', 'P', 'R', 'M', 'D', 'S', 'C', '1'};
constexpr std::uint32_t kVersion = 2;  // 1: one dimension for the whole file (still read)

template <typename T>
void put(std::string& out, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));  // little-endian hosts only (x86-64, aarch64)
  out.append(b, sizeof(T));
}

class Reader {
 public:
  Reader(std::string bytes, std::string name) : bytes_(std::move(bytes)), name_(std::move(name)) {}
  template <typename T>
  T get() {
    T v;
    need(sizeof(T));
    std::memcpy(&v, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  std::string string(std::size_t n) {
    need(n);
    std::string s = bytes_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  bool atEnd() const { return pos_ == bytes_.size(); }

 private:
  void need(std::size_t n) const {
    if (pos_ + n > bytes_.size()) {
      throw FormatError(fmt::format("{}: descriptor file truncated at byte {}", name_, pos_));
    }
  }
  std::string bytes_, name_;
  std::size_t pos_ = 0;
};

}  // namespace

void writeDescriptorFile(const std::vector<DescriptorRecord>& records,
                         const Eigen::Vector3d& origin_P, const std::filesystem::path& path) {
  // Per survey its dimension: surveys described differently may share a tile.
  std::map<std::string, std::uint32_t> survey_index;
  std::vector<std::string> surveys;
  std::vector<std::uint32_t> dims;
  for (const DescriptorRecord& r : records) {
    const auto dim = static_cast<std::uint32_t>(r.vector.size());
    const auto [it, added] =
        survey_index.emplace(r.survey, static_cast<std::uint32_t>(surveys.size()));
    if (added) {
      surveys.push_back(r.survey);
      dims.push_back(dim);
    } else if (dims[it->second] != dim) {
      throw ConfigError(fmt::format("{}: survey '{}' has descriptors of lengths {} and {}",
                                    path.string(), r.survey, dims[it->second], dim));
    }
  }
  std::string out(kMagic, sizeof(kMagic));
  put(out, kVersion);
  put(out, static_cast<std::uint64_t>(records.size()));
  put(out, static_cast<std::uint32_t>(surveys.size()));
  for (std::size_t i = 0; i < surveys.size(); ++i) {
    put(out, static_cast<std::uint16_t>(surveys[i].size()));
    out += surveys[i];
    put(out, dims[i]);
  }
  for (const DescriptorRecord& r : records) {
    const Eigen::Vector3f offset = (r.position_P - origin_P).cast<float>();
    put(out, offset.x());
    put(out, offset.y());
    put(out, offset.z());
    put(out, survey_index.at(r.survey));
    put(out, r.line);
    put(out, r.trace);
    for (float v : r.vector) put(out, v);
  }
  writeFileAtomically(path, out);
}

std::vector<DescriptorRecord> readDescriptorFile(const std::filesystem::path& path,
                                                 const Eigen::Vector3d& origin_P) {
  const std::string name = path.string();
  Reader r(readWholeFile(path), name);
  if (r.string(sizeof(kMagic)) != std::string(kMagic, sizeof(kMagic))) {
    throw FormatError(fmt::format("{}: not a gprmap descriptor file (bad magic)", name));
  }
  const auto version = r.get<std::uint32_t>();
  if (version != 1 && version != kVersion) {
    throw FormatError(fmt::format("{}: descriptor format version {} (this gprmap reads 1 and {})",
                                  name, version, kVersion));
  }
  // Version 1: one dimension before the count; version 2: one per survey.
  const std::uint32_t file_dim = version == 1 ? r.get<std::uint32_t>() : 0;
  const auto count = r.get<std::uint64_t>();
  const auto n_surveys = r.get<std::uint32_t>();
  std::vector<std::string> surveys;
  std::vector<std::uint32_t> dims;
  for (std::uint32_t i = 0; i < n_surveys; ++i) {
    surveys.push_back(r.string(r.get<std::uint16_t>()));
    dims.push_back(version == 1 ? file_dim : r.get<std::uint32_t>());
    if (dims.back() > (1u << 20))
      throw FormatError(
          fmt::format("{}: survey {} has descriptors of {} values", name, i, dims.back()));
  }
  std::vector<DescriptorRecord> records;
  for (std::uint64_t i = 0; i < count; ++i) {
    DescriptorRecord d;
    const float x = r.get<float>(), y = r.get<float>(), z = r.get<float>();
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
      throw FormatError(fmt::format("{}: record {} has a position that is not finite", name, i));
    d.position_P = origin_P + Eigen::Vector3d(x, y, z);
    const auto si = r.get<std::uint32_t>();
    if (si >= surveys.size())
      throw FormatError(fmt::format("{}: record {} names survey {}", name, i, si));
    d.survey = surveys[si];
    d.line = r.get<std::int32_t>();
    d.trace = r.get<std::int32_t>();
    d.vector.resize(dims[si]);
    for (float& v : d.vector) v = r.get<float>();
    if (!std::all_of(d.vector.begin(), d.vector.end(), [](float v) { return std::isfinite(v); }))
      throw FormatError(
          fmt::format("{}: record {} has a descriptor value that is not finite (a "
                      "NaN or an infinity)",
                      name, i));
    records.push_back(std::move(d));
  }
  if (!r.atEnd()) throw FormatError(fmt::format("{}: bytes after the last record", name));
  return records;
}

}  // namespace gprmap::tiles::detail
