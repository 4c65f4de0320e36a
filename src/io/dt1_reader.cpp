// Sensors & Software pulseEKKO DT1 + HD (and the GPS companions).
//
// HD: text, "KEY = VALUE" lines (NUMBER OF TRACES, NUMBER OF PTS/TRC, TOTAL TIME WINDOW [ns],
// TIMEZERO AT POINT, STARTING/FINAL POSITION, STEP SIZE USED, POSITION UNITS, NOMINAL FREQUENCY
// [MHz], ANTENNA SEPARATION [position units]).
// DT1: per trace a 128-byte header of 25 little-endian float32 words and a 28-byte comment,
// then the samples: int16, or float32 in the variant whose trace length says 4 bytes per point.
// Header words used (1-based): 1 trace number, 2 position, 3 points per trace, 7 time window [ns].
// GPS: "<stem>.GPS" (pulseEKKO: "Trace #N ..." lines each followed by NMEA $GPGGA) gives per-trace
// fixes. A "GPS.xyz" beside the folder's only DT1 line (projected x, y, z rows of the GNSS track,
// as GPRPy keeps them; one line per folder) gives trace positions: one row per trace, or else a
// track that the traces are spread along by their distance from the line's start (its length
// scaled to the line's). Beside several DT1 lines it could be any one's track and is not used; a
// malformed one is warned about and not used (GprFileInfo::projected_track_problem).

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>

#include "byte_reader.h"
#include "gprmap/core/error.h"
#include "gprmap/core/input_file.h"
#include "gprmap/core/logging.h"
#include "gprmap/core/text.h"
#include "nmea.h"
#include "readers.h"

namespace gprmap::io::detail {
namespace fs = std::filesystem;
namespace {

constexpr std::size_t kTraceHeaderBytes = 128;

double unitToMetres(const std::string& unit, const std::string& name) {
  const std::string u = text::toLower(unit);
  if (u == "m" || u == "metres" || u == "meters") return 1.0;
  if (u == "ft" || u == "feet") return 0.3048;
  if (u == "cm") return 0.01;
  if (u == "mm") return 0.001;
  if (u == "in" || u == "inches") return 0.0254;
  throw FormatError(fmt::format("{}: POSITION UNITS '{}' is not a length unit", name, unit));
}

/// A GPS.xyz's rows, or why they cannot be the line's track (naming the file).
struct XyzTrack {
  std::vector<Eigen::Vector3d> rows;
  std::string problem;
};

/// The projected x, y, z rows of a GPS.xyz: three numbers a row, comma, semicolon, tab or blank
/// separated; blank lines, '#' comments, a byte-order mark and CR line ends are passed over. A
/// row that is not three finite numbers, fewer than two rows, or rows all at one place are a
/// problem.
XyzTrack readXyz(const fs::path& path) {
  XyzTrack out;
  std::string content = readWholeFile(path);
  if (content.rfind("\xEF\xBB\xBF", 0) == 0) content.erase(0, 3);
  std::istringstream in(content);
  int number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string shown = text::trim(line);
    if (shown.empty() || shown.front() == '#') continue;
    for (char& c : line) {
      if (c == ',' || c == ';' || c == '\t') c = ' ';
    }
    std::istringstream fields(line);
    double x, y, z;
    std::string more;
    if (!(fields >> x >> y >> z) || (fields >> more) || !std::isfinite(x) || !std::isfinite(y) ||
        !std::isfinite(z)) {
      out.problem = fmt::format("{}: line {}: expected x, y, z (three numbers), got '{}'",
                                path.string(), number, text::printable(shown.substr(0, 80)));
      return out;
    }
    out.rows.emplace_back(x, y, z);
  }
  if (out.rows.size() < 2) {
    out.problem = fmt::format("{}: {} position(s); a track needs at least two", path.string(),
                              out.rows.size());
  } else if (std::all_of(out.rows.begin(), out.rows.end(), [&](const Eigen::Vector3d& p) {
               return (p - out.rows.front()).head<2>().norm() == 0.0;
             })) {
    out.problem =
        fmt::format("{}: every position is the same place; a track must move", path.string());
  }
  return out;
}

/// Whether `path` is the only DT1 file of its folder.
bool onlyDt1OfFolder(const fs::path& path) {
  std::error_code ec;
  for (const auto& entry :
       fs::directory_iterator(path.parent_path().empty() ? "." : path.parent_path(), ec)) {
    if (text::toLower(entry.path().extension().string()) == ".dt1" && entry.is_regular_file(ec) &&
        !fs::equivalent(entry.path(), path, ec))
      return false;
  }
  return true;
}

/// Points at the given fractions (0..1) of the track's horizontal length, linearly interpolated
/// (fractions in any order).
std::vector<Eigen::Vector3d> alongTrack(const std::vector<Eigen::Vector3d>& track,
                                        const std::vector<double>& fractions) {
  std::vector<double> cumulative(track.size(), 0.0);
  for (std::size_t k = 1; k < track.size(); ++k) {
    cumulative[k] = cumulative[k - 1] + (track[k] - track[k - 1]).head<2>().norm();
  }
  std::vector<Eigen::Vector3d> out;
  for (double f : fractions) {
    const double d = std::clamp(f, 0.0, 1.0) * cumulative.back();
    // The segment [k, k + 1] holding d: the last k with cumulative[k] <= d, below the last row.
    const auto after = std::upper_bound(cumulative.begin(), cumulative.end(), d);
    const std::size_t k = std::min<std::size_t>(
        static_cast<std::size_t>(std::max<std::ptrdiff_t>(after - cumulative.begin() - 1, 0)),
        track.size() - 2);
    const double span = cumulative[k + 1] - cumulative[k];
    const double w = span > 0.0 ? std::clamp((d - cumulative[k]) / span, 0.0, 1.0) : 0.0;
    out.push_back(track[k] + w * (track[k + 1] - track[k]));
  }
  return out;
}

/// The traces' projected positions from the GPS.xyz `xyz` (as `rows`): a row per trace, or else
/// the track with the traces spread along it by their header positions' distance from the first
/// trace's (its length scaled to the line's); or the problem that keeps them from it.
XyzTrack tracePositionsOnTrack(const fs::path& xyz, const std::vector<double>& distance_m,
                               const std::string& name) {
  XyzTrack track = readXyz(xyz);
  if (!track.problem.empty() || track.rows.size() == distance_m.size()) return track;
  const auto [lo, hi] = std::minmax_element(distance_m.begin(), distance_m.end());
  if (!(*hi > *lo)) {
    track.problem = fmt::format(
        "{}: {} positions for {} traces, and the traces' header positions in {} do not say how "
        "far along the track each lies",
        xyz.string(), track.rows.size(), distance_m.size(), name);
    return track;
  }
  // Along the line from its first trace, which lies at the track's start.
  const double first = distance_m.front(), length = std::max(*hi - first, first - *lo);
  std::vector<double> fractions;
  for (double d : distance_m) fractions.push_back(std::abs(d - first) / length);
  track.rows = alongTrack(track.rows, fractions);
  return track;
}

}  // namespace

GprFile readDt1(const fs::path& path) {
  const std::string name = path.string();
  const fs::path hd_path = companion(path, {".HD", ".hd"});
  if (hd_path.empty()) {
    throw IoError(fmt::format("{}: companion header file {} is missing", name,
                              fs::path(path).replace_extension(".HD").filename().string()));
  }
  const std::string hd_text = readWholeFile(hd_path);
  const KeyValueText hd(hd_text, '=', hd_path.string());
  const double n_traces_d = hd.number("NUMBER OF TRACES");
  const double n_samples_d = hd.number("NUMBER OF PTS/TRC");
  const double window_ns = hd.number("TOTAL TIME WINDOW");
  if (n_traces_d < 1 || n_traces_d > 1e8 || n_samples_d < 1 || n_samples_d > 1e6 ||
      n_traces_d != std::floor(n_traces_d) || n_samples_d != std::floor(n_samples_d)) {
    throw FormatError(fmt::format("{}: impossible size: {} traces of {} points", hd_path.string(),
                                  n_traces_d, n_samples_d));
  }
  if (!(window_ns > 0.0)) {
    throw FormatError(
        fmt::format("{}: TOTAL TIME WINDOW must be > 0, got {}", hd_path.string(), window_ns));
  }
  const auto traces = static_cast<std::size_t>(n_traces_d);
  const auto samples = static_cast<std::size_t>(n_samples_d);

  const std::vector<std::uint8_t> bytes = readFileBytes(path);
  const ByteReader r(bytes, name);
  if (bytes.size() % traces != 0 || bytes.size() / traces < kTraceHeaderBytes + 2 * samples) {
    throw FormatError(
        fmt::format("{}: {} bytes cannot hold the {} traces of {} points the header {} announces",
                    name, bytes.size(), traces, samples, hd_path.filename().string()));
  }
  const std::size_t trace_bytes = bytes.size() / traces;
  const std::size_t point_bytes = (trace_bytes - kTraceHeaderBytes) / samples;
  if ((point_bytes != 2 && point_bytes != 4) ||
      trace_bytes != kTraceHeaderBytes + point_bytes * samples) {
    throw FormatError(
        fmt::format("{}: trace length of {} bytes fits neither int16 nor float32 "
                    "samples ({} points)",
                    name, trace_bytes, samples));
  }

  Radargram rg(samples, traces, window_ns * 1e-9 / static_cast<double>(samples));
  const double unit =
      hd.has("POSITION UNITS") ? unitToMetres(hd.text("POSITION UNITS"), hd.name()) : 1.0;
  std::vector<double> distance_m(traces);
  for (std::size_t t = 0; t < traces; ++t) {
    const std::size_t base = t * trace_bytes;
    const auto points = r.le<float>(base + 8, "trace header");
    if (points != static_cast<float>(samples)) {
      throw FormatError(fmt::format("{}: trace {} header says {} points, {} says {}", name, t + 1,
                                    points, hd_path.filename().string(), samples));
    }
    distance_m[t] = static_cast<double>(r.le<float>(base + 4, "trace header")) * unit;
    float* out = rg.trace(t);
    const std::size_t data = base + kTraceHeaderBytes;
    if (point_bytes == 2) {
      for (std::size_t s = 0; s < samples; ++s)
        out[s] = r.le<std::int16_t>(data + 2 * s, "samples");
    } else {
      for (std::size_t s = 0; s < samples; ++s) out[s] = r.le<float>(data + 4 * s, "samples");
    }
  }
  if (const auto tz = hd.optionalNumber("TIMEZERO AT POINT")) {
    // pulseEKKO counts points from 1: time zero at point P means sample 0 is (P - 1) dt early.
    rg.setTimeZero(-(*tz - 1.0) * rg.dt_s());
  }

  GprFile file;
  GprFileInfo& info = file.info;
  info.format = GprFormat::kDt1;
  info.samples = samples;
  info.traces = traces;
  info.bits = static_cast<int>(point_bytes * 8);
  info.dt_ns = rg.dt_s() * 1e9;
  info.time_window_ns = window_ns;
  // 0 stands for "not recorded" (a time-triggered survey has no step); below 0 is impossible.
  const auto positiveOrAbsent = [&](const char* key) -> std::optional<double> {
    const auto v = hd.optionalNumber(key);
    if (!v || *v == 0.0) return std::nullopt;
    if (!(*v > 0 && std::isfinite(*v))) {
      throw FormatError(
          fmt::format("{}: {} = {} is impossible (must be > 0)", hd_path.string(), key, *v));
    }
    return v;
  };
  info.frequency_mhz = positiveOrAbsent("NOMINAL FREQUENCY");
  if (const auto step = positiveOrAbsent("STEP SIZE USED")) info.trace_spacing_m = *step * unit;
  {
    std::istringstream in(hd_text);
    std::string line;
    for (int k = 0; k < 2 && std::getline(in, line); ++k) {
      if (line.find("Data Collected with") != std::string::npos) {
        info.instrument = text::trim(line.substr(line.find("with") + 5));
      }
    }
  }
  rg.traceSpacing_m() = info.trace_spacing_m;
  if (info.frequency_mhz) rg.antenna().frequency_hz = *info.frequency_mhz * 1e6;
  if (const auto sep = hd.optionalNumber("ANTENNA SEPARATION")) {
    // Antennas are centimetres to a few metres apart; 1e308 is a damaged header.
    if (!(*sep >= 0 && *sep * unit <= 100.0))
      throw FormatError(fmt::format("{}: ANTENNA SEPARATION = {} is impossible (0 to 100 m)",
                                    hd_path.string(), *sep));
    rg.antenna().separation_m = *sep * unit;
  }
  rg.antenna().name = info.frequency_mhz ? fmt::format("{:g} MHz", *info.frequency_mhz) : "";
  info.antenna = rg.antenna().name;

  // Positions along the line from the trace headers; projected x, y, z from GPS.xyz if present.
  rg.positions() = positionsAlongLine(distance_m, rg.antenna().separation_m.value_or(0.0));
  const fs::path xyz = path.parent_path() / "GPS.xyz";
  if (fs::is_regular_file(xyz) && onlyDt1OfFolder(path)) {
    const XyzTrack track = tracePositionsOnTrack(xyz, distance_m, name);
    if (track.problem.empty()) {
      for (std::size_t t = 0; t < traces; ++t) rg.positions()[t] = {track.rows[t], track.rows[t]};
      info.projected_track = xyz;
    } else {
      info.projected_track_problem = track.problem;
      log::warn("{} (the line keeps its header positions)", track.problem);
    }
  }
  const fs::path gps = companion(path, {".GPS", ".gps"});
  if (!gps.empty()) {
    rg.gnss() = fixesPerTrace(parseTracedNmea(readWholeFile(gps), gps.string()), traces);
  }
  info.has_gnss = !rg.gnss().empty() || !info.projected_track.empty();
  rg.provenance() = {name, "DT1", info.instrument.empty() ? "pulseEKKO" : info.instrument, ""};
  file.channels.push_back(std::move(rg));
  return file;
}

}  // namespace gprmap::io::detail
