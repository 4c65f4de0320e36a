#include "gprmap/io/gpr_file.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <sstream>

#include "gprmap/core/error.h"
#include "gprmap/core/input_file.h"
#include "gprmap/core/text.h"
#include "gprmap/io/gprmax_output.h"
#include "readers.h"

namespace gprmap::io {
namespace fs = std::filesystem;

namespace {

GprFile readGprMaxFile(const fs::path& path) {
  const GprMaxOutput out = readGprMaxOutput(path);
  GprFile file;
  file.channels.push_back(toRadargram(out, path.string(), "Ez", 0));
  const Radargram& rg = file.channels.front();
  GprFileInfo& info = file.info;
  info.format = GprFormat::kGprMax;
  info.samples = rg.samples();
  info.traces = rg.traces();
  info.channels = 1;
  info.bits = 32;
  info.dt_ns = rg.dt_s() * 1e9;
  info.time_window_ns = rg.timeWindow_s() * 1e9;
  info.antenna = rg.antenna().name;
  info.instrument = rg.provenance().software;
  if (rg.positions().size() >= 2) {
    info.trace_spacing_m = (rg.positions()[1].midpoint_m() - rg.positions()[0].midpoint_m()).norm();
  }
  return file;
}

}  // namespace

std::string_view formatName(GprFormat format) {
  switch (format) {
    case GprFormat::kGprMax:
      return "gprMax HDF5";
    case GprFormat::kDzt:
      return "DZT";
    case GprFormat::kDt1:
      return "DT1";
    case GprFormat::kRd3:
      return "RD3";
    case GprFormat::kRd7:
      return "RD7";
    case GprFormat::kSegy:
      return "SEG-Y";
  }
  return "unknown";
}

GprFormat formatFromExtension(const fs::path& path) {
  const std::string ext = text::toLower(path.extension().string());
  if (ext == ".out" || ext == ".h5" || ext == ".hdf5") return GprFormat::kGprMax;
  if (ext == ".dzt") return GprFormat::kDzt;
  if (ext == ".dt1") return GprFormat::kDt1;
  if (ext == ".rd3") return GprFormat::kRd3;
  if (ext == ".rd7") return GprFormat::kRd7;
  if (ext == ".sgy" || ext == ".segy") return GprFormat::kSegy;
  throw FormatError(fmt::format(
      "{}: unknown GPR file type '{}' (expected .dzt, .dt1, .rd3, .rd7, .sgy/.segy or gprMax "
      ".out/.h5)",
      path.string(), ext));
}

GprFile readGprFile(const fs::path& path) {
  requireRegularFile(path);
  const GprFormat format = formatFromExtension(path);
  GprFile file;
  switch (format) {
    case GprFormat::kGprMax:
      file = readGprMaxFile(path);
      break;
    case GprFormat::kDzt:
      file = detail::readDzt(path);
      break;
    case GprFormat::kDt1:
      file = detail::readDt1(path);
      break;
    case GprFormat::kRd3:
    case GprFormat::kRd7:
      file = detail::readMala(path, format);
      break;
    case GprFormat::kSegy:
      file = detail::readSegy(path);
      break;
  }
  for (const Radargram& rg : file.channels) rg.validate(path.string());
  return file;
}

void writeGprFile(const Radargram& rg, const fs::path& path, GprFormat format) {
  rg.validate(path.string());
  if (format == GprFormat::kSegy) {
    detail::writeSegy(rg, path);
    return;
  }
  if (format != GprFormat::kGprMax) {
    throw ConfigError(fmt::format("{}: gprmap writes gprMax HDF5 or SEG-Y, not {}", path.string(),
                                  formatName(format)));
  }
  GprMaxOutput out;
  out.writer = "gprmap";
  out.title = rg.provenance().title;
  out.iterations = static_cast<std::int64_t>(rg.samples());
  out.traces = static_cast<std::int64_t>(rg.traces());
  out.merged = rg.traces() > 1;
  out.dt_s = rg.dt_s();
  out.pulse_departure_s = rg.antenna().pulse_departure_s;
  GprMaxReceiver rx;
  rx.name = "rx1";
  std::vector<float> values(rg.samples() * rg.traces());
  for (std::size_t t = 0; t < rg.traces(); ++t) {
    for (std::size_t s = 0; s < rg.samples(); ++s) values[s * rg.traces() + t] = rg.at(s, t);
  }
  rx.components.emplace("Ez", std::move(values));
  GprMaxSource src;
  src.type = rg.antenna().name;
  for (const TracePosition& p : rg.positions()) {
    src.positions_m.push_back(p.tx_m);
    rx.positions_m.push_back(p.rx_m);
  }
  if (!rg.positions().empty()) {
    src.position_m = rg.positions().front().tx_m;
    rx.position_m = rg.positions().front().rx_m;
  }
  out.srcs.push_back(std::move(src));
  out.rxs.push_back(std::move(rx));
  writeGprMaxOutput(out, path);
}

namespace detail {

KeyValueText::KeyValueText(const std::string& text, char separator, std::string name)
    : name_(std::move(name)) {
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    const auto pos = line.find(separator);
    if (pos == std::string::npos) continue;
    const std::string key = text::toUpper(text::trim(line.substr(0, pos)));
    if (!key.empty()) entries_.emplace_back(key, text::trim(line.substr(pos + 1)));
  }
}

bool KeyValueText::has(const std::string& key) const {
  return std::any_of(entries_.begin(), entries_.end(),
                     [&](const auto& e) { return e.first == key; });
}

const std::string& KeyValueText::text(const std::string& key) const {
  for (const auto& e : entries_) {
    if (e.first == key) return e.second;
  }
  throw FormatError(fmt::format("{}: header field '{}' is missing", name_, key));
}

std::optional<double> KeyValueText::optionalNumber(const std::string& key) const {
  if (!has(key)) return std::nullopt;
  return number(key);
}

double KeyValueText::number(const std::string& key) const {
  const std::string& s = text(key);
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  while (end && *end == ' ') ++end;
  if (end == s.c_str() || errno == ERANGE || !std::isfinite(v)) {
    throw FormatError(fmt::format("{}: header field '{}' is not a number: '{}'", name_, key, s));
  }
  return v;
}

std::vector<TracePosition> positionsAlongLine(const std::vector<double>& distances_m,
                                              double separation_m) {
  std::vector<TracePosition> out;
  out.reserve(distances_m.size());
  for (double d : distances_m) {
    out.push_back({Eigen::Vector3d(d - 0.5 * separation_m, 0, 0),
                   Eigen::Vector3d(d + 0.5 * separation_m, 0, 0)});
  }
  return out;
}

fs::path companion(const fs::path& path, std::initializer_list<const char*> extensions) {
  for (const char* ext : extensions) {
    for (const std::string& e : {std::string(ext), text::toLower(ext), text::toUpper(ext)}) {
      fs::path candidate = path;
      candidate.replace_extension(e);
      if (fs::is_regular_file(candidate)) return candidate;
    }
  }
  return {};
}

}  // namespace detail
}  // namespace gprmap::io
