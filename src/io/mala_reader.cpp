// MALA RD3 (int16) / RD7 (int32) with the RAD text header and the optional COR GPS file.
//
// RAD: "KEY:VALUE" lines; SAMPLES, FREQUENCY (sampling frequency, MHz), TIMEWINDOW (ns),
// LAST TRACE, DISTANCE INTERVAL (m), ANTENNAS (name, e.g. "500_shielded"), ANTENNA SEPARATION (m).
// Samples are stored trace after trace with no trace headers, little-endian.
// COR: one line per fix: trace number (from 1), date, time, latitude, N/S, longitude, E/W,
// altitude, unit, HDOP; tab or blank separated.

#include <fmt/format.h>

#include <cctype>
#include <cmath>
#include <sstream>

#include "byte_reader.h"
#include "gprmap/core/error.h"
#include "gprmap/core/input_file.h"
#include "gprmap/core/logging.h"
#include "nmea.h"
#include "readers.h"

namespace gprmap::io::detail {
namespace fs = std::filesystem;
namespace {

/// First whole number of at least two digits in an antenna name ("500_shielded" -> 500).
std::optional<double> frequencyFromName(const std::string& name) {
  for (std::size_t i = 0; i < name.size(); ++i) {
    if (!std::isdigit(static_cast<unsigned char>(name[i]))) continue;
    std::size_t j = i;
    while (j < name.size() && std::isdigit(static_cast<unsigned char>(name[j]))) ++j;
    if (j - i >= 2) return std::stod(name.substr(i, j - i));
    i = j;
  }
  return std::nullopt;
}

std::vector<TracedFix> readCor(const fs::path& path) {
  std::vector<TracedFix> out;
  std::istringstream in(readWholeFile(path));
  for (std::string line; std::getline(in, line);) {
    for (char& ch : line) {
      if (ch == ',' || ch == ';') ch = ' ';  // some systems separate with commas
    }
    std::istringstream f(line);
    double trace, lat, lon, alt;
    std::string date, time, ns, ew;
    if (!(f >> trace >> date >> time >> lat >> ns >> lon >> ew >> alt)) continue;
    TracedFix fix;
    fix.trace = trace - 1.0;
    fix.fix.latitude_deg = (ns == "S" ? -lat : lat);
    fix.fix.longitude_deg = (ew == "W" ? -lon : lon);
    fix.fix.height_m = alt;
    int hh = 0, mm = 0;
    double ss = 0;
    if (std::sscanf(time.c_str(), "%d:%d:%lf", &hh, &mm, &ss) == 3) {
      fix.fix.time_of_day_s = hh * 3600.0 + mm * 60.0 + ss;
    }
    if (std::abs(fix.fix.latitude_deg) <= 90.0 && std::abs(fix.fix.longitude_deg) <= 180.0) {
      out.push_back(fix);
    }
  }
  return out;
}

}  // namespace

GprFile readMala(const fs::path& path, GprFormat format) {
  const std::string name = path.string();
  const fs::path rad_path = companion(path, {".rad", ".RAD"});
  if (rad_path.empty()) {
    throw IoError(fmt::format("{}: companion header file {} is missing", name,
                              fs::path(path).replace_extension(".rad").filename().string()));
  }
  const KeyValueText rad(readWholeFile(rad_path), ':', rad_path.string());
  const double samples_d = rad.number("SAMPLES");
  if (samples_d < 1 || samples_d > 1e6 || samples_d != std::floor(samples_d)) {
    throw FormatError(fmt::format("{}: SAMPLES must be a whole number from 1 to 1e6, got {}",
                                  rad.name(), samples_d));
  }
  const auto samples = static_cast<std::size_t>(samples_d);
  double window_ns = 0.0;
  if (const auto tw = rad.optionalNumber("TIMEWINDOW")) {
    window_ns = *tw;
    // Both given: they should agree (TIMEWINDOW = SAMPLES / FREQUENCY). Some files' do not, and
    // one of the two times is then wrong by their ratio; the window is used, and the user told.
    const auto sampling_mhz = rad.optionalNumber("FREQUENCY");
    if (sampling_mhz && *sampling_mhz > 0.0 && std::isfinite(*sampling_mhz)) {
      const double from_frequency_ns = samples_d / *sampling_mhz * 1e3;
      if (std::abs(from_frequency_ns - window_ns) > 0.01 * window_ns)
        log::warn(
            "{}: TIMEWINDOW {:g} ns disagrees with SAMPLES / FREQUENCY ({:g} / {:g} MHz = {:.4g} "
            "ns); the times use TIMEWINDOW, a sample every {:.4g} ns (by FREQUENCY: {:.4g} ns)",
            rad.name(), window_ns, samples_d, *sampling_mhz, from_frequency_ns,
            window_ns / samples_d, 1e3 / *sampling_mhz);
    }
  } else {
    window_ns = samples_d / rad.number("FREQUENCY") * 1e3;  // MHz sampling frequency
  }
  if (!(window_ns > 0.0) || !std::isfinite(window_ns)) {
    throw FormatError(fmt::format("{}: time window must be > 0, got {} ns", rad.name(), window_ns));
  }
  const std::size_t bytes_per_sample = format == GprFormat::kRd7 ? 4 : 2;
  const std::vector<std::uint8_t> bytes = readFileBytes(path);
  const ByteReader r(bytes, name);
  const std::size_t trace_bytes = samples * bytes_per_sample;
  if (bytes.empty() || bytes.size() % trace_bytes != 0) {
    throw FormatError(fmt::format("{}: {} bytes are not a whole number of traces of {} samples",
                                  name, bytes.size(), samples));
  }
  const std::size_t traces = bytes.size() / trace_bytes;
  if (const auto last = rad.optionalNumber("LAST TRACE");
      last && *last > static_cast<double>(traces)) {
    throw FormatError(fmt::format("{}: header claims {} traces (LAST TRACE) but the file holds {}",
                                  name, *last, traces));
  }

  Radargram rg(samples, traces, window_ns * 1e-9 / samples_d);
  for (std::size_t t = 0; t < traces; ++t) {
    float* out = rg.trace(t);
    const std::size_t base = t * trace_bytes;
    if (bytes_per_sample == 2) {
      for (std::size_t s = 0; s < samples; ++s)
        out[s] = r.le<std::int16_t>(base + 2 * s, "samples");
    } else {
      for (std::size_t s = 0; s < samples; ++s) {
        out[s] = static_cast<float>(r.le<std::int32_t>(base + 4 * s, "samples"));
      }
    }
  }

  GprFile file;
  GprFileInfo& info = file.info;
  info.format = format;
  info.samples = samples;
  info.traces = traces;
  info.bits = static_cast<int>(bytes_per_sample * 8);
  info.dt_ns = rg.dt_s() * 1e9;
  info.time_window_ns = window_ns;
  info.antenna = rad.has("ANTENNAS") ? rad.text("ANTENNAS") : "";
  info.frequency_mhz = frequencyFromName(info.antenna);
  info.instrument = "MALA";
  const double interval = rad.optionalNumber("DISTANCE INTERVAL").value_or(0.0);
  if (interval > 0.0) info.trace_spacing_m = interval;
  rg.traceSpacing_m() = info.trace_spacing_m;
  rg.antenna().name = info.antenna;
  if (info.frequency_mhz) rg.antenna().frequency_hz = *info.frequency_mhz * 1e6;
  rg.antenna().separation_m = rad.optionalNumber("ANTENNA SEPARATION");
  if (info.trace_spacing_m) {
    rg.positions() =
        positionsAlongLine(*rg.alongLineDistances_m(), rg.antenna().separation_m.value_or(0.0));
  }
  const fs::path cor = companion(path, {".cor", ".COR"});
  if (!cor.empty()) rg.gnss() = fixesPerTrace(readCor(cor), traces);
  info.has_gnss = !rg.gnss().empty();
  rg.provenance() = {name, std::string(formatName(format)), "MALA", ""};
  file.channels.push_back(std::move(rg));
  return file;
}

}  // namespace gprmap::io::detail
