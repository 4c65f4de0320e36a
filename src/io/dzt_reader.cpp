// GSSI DZT (+ DZG GNSS log).
//
// One 1024-byte header block per channel (little-endian): 0 u16 rh_tag,
// 2 u16 rh_data, 4 u16 rh_nsamp, 6 u16 rh_bits, 10 f32 rhf_sps (scans/s), 14 f32 rhf_spm
// (scans/m), 26 f32 rhf_range (ns), 52 u16 rh_nchan, 54 f32 rhf_epsr, 98 char[14] rh_antname,
// 113 u8 version (& 7) and system code (>> 3).
// Data start: 1024 * rh_data when 0 < rh_data < 1024, else 1024 * rh_nchan. Scans follow one
// another, each holding channel 0's samples, then channel 1's, ...; 8- and 16-bit samples are
// unsigned (centred here by subtracting 2^(bits-1)), 32-bit ones signed. The first two samples of
// each scan hold GSSI's scan number and user marks, not radar data (readgssi, RGPR and ImpDAR
// agree); they are replaced by the third sample, as ImpDAR does, so that they cannot pass for the
// direct wave. Nothing else is changed.
// dt = rhf_range / rh_nsamp. rh_zero is not used for time zero: sources disagree on its meaning.
// DZG: NMEA with a "$GSSIS,<scan>,..." line before each $GPGGA; fixes are interpolated per trace.

#include <fmt/format.h>

#include <cmath>
#include <cstring>

#include "byte_reader.h"
#include "gprmap/core/error.h"
#include "gprmap/core/input_file.h"
#include "gprmap/core/logging.h"
#include "nmea.h"
#include "readers.h"

namespace gprmap::io::detail {
namespace fs = std::filesystem;
namespace {

constexpr std::size_t kBlock = 1024;

struct AntennaModel {
  const char* name;
  double mhz;
};
// GSSI antenna model names (text before the first 'x' of rh_antname) and their centre frequency.
constexpr AntennaModel kAntennas[] = {
    {"3207", 100},     {"3207AP", 100},   {"5106", 200},    {"5106A", 200},      {"50300", 300},
    {"D50300", 300},   {"350", 350},      {"350HS", 350},   {"D400HS", 350},     {"50270", 270},
    {"50270S", 270},   {"5103", 400},     {"5103A", 400},   {"50400", 400},      {"50400S", 400},
    {"800", 800},      {"D50800", 800},   {"3101", 900},    {"3101A", 900},      {"51600", 1600},
    {"51600S", 1600},  {"SS MINI", 1600}, {"62000", 2000},  {"62000-003", 2000}, {"62300", 2300},
    {"62300XT", 2300}, {"52600", 2600},   {"52600S", 2600}, {"3102", 500},       {"3100", 1000},
    {"3105", 300},     {"3205", 300},     {"3112", 80},     {"3110", 120},       {"3020", 120},
    {"4208", 1000},    {"4205", 2500}};

std::optional<double> antennaFrequency(const std::string& antname) {
  std::string model = antname.substr(0, antname.find('x'));
  for (const AntennaModel& a : kAntennas) {
    if (model == a.name) return a.mhz;
  }
  // "400MHz", "1600 MHz", "D50800": the leading digits once GSSI's D5/D6 prefixes are removed.
  if (model.rfind("D5", 0) == 0 || model.rfind("D6", 0) == 0) model = model.substr(1);
  std::size_t n = 0;
  while (n < model.size() && std::isdigit(static_cast<unsigned char>(model[n]))) ++n;
  if (n >= 2) {
    const double v = std::stod(model.substr(0, n));
    if (v >= 10.0 && v <= 10000.0) return v;
  }
  return std::nullopt;
}

}  // namespace

GprFile readDzt(const fs::path& path) {
  const std::string name = path.string();
  const std::vector<std::uint8_t> bytes = readFileBytes(path);
  const ByteReader r(bytes, name);
  r.require(0, kBlock, "the DZT header");
  // rh_tag varies between systems (0x00ff, 0x0700, ...): the sanity checks below decide.
  const auto rh_data = r.le<std::uint16_t>(2, "rh_data");
  const auto samples = r.le<std::uint16_t>(4, "rh_nsamp");
  const auto bits = r.le<std::uint16_t>(6, "rh_bits");
  const auto sps = r.le<float>(10, "rhf_sps");
  const auto spm = r.le<float>(14, "rhf_spm");
  const auto range_ns = r.le<float>(26, "rhf_range");
  const auto nchan = r.le<std::uint16_t>(52, "rh_nchan");
  const auto system = static_cast<int>(r.le<std::uint8_t>(113, "rh_version") >> 3);
  if (samples == 0) throw FormatError(fmt::format("{}: header gives 0 samples per trace", name));
  if (bits != 8 && bits != 16 && bits != 32) {
    throw FormatError(fmt::format("{}: {} bits per sample is not 8, 16 or 32", name, bits));
  }
  if (nchan < 1 || nchan > 8) {
    throw FormatError(fmt::format("{}: {} channels is impossible (1 to 8)", name, nchan));
  }
  if (!(range_ns > 0.0f) || !std::isfinite(range_ns) || range_ns > 1e6f) {
    throw FormatError(fmt::format("{}: time range of {} ns is impossible", name, range_ns));
  }
  // rh_data counts 1024-byte blocks when below 1024 (0 in some files: the header blocks alone).
  const std::size_t offset = rh_data == 0 || rh_data >= kBlock ? kBlock * nchan : kBlock * rh_data;
  if (offset < kBlock * nchan || offset > bytes.size()) {
    throw FormatError(
        fmt::format("{}: data offset {} (rh_data {}, {} channels) lies outside the "
                    "{}-byte file",
                    name, offset, rh_data, nchan, bytes.size()));
  }
  const std::size_t sample_bytes = bits / 8;
  const std::size_t scan_bytes = static_cast<std::size_t>(nchan) * samples * sample_bytes;
  const std::size_t traces = (bytes.size() - offset) / scan_bytes;
  if (traces == 0) {
    throw FormatError(fmt::format("{}: holds no complete trace ({} data bytes, {} per scan)", name,
                                  bytes.size() - offset, scan_bytes));
  }

  GprFile file;
  GprFileInfo& info = file.info;
  info.format = GprFormat::kDzt;
  info.samples = samples;
  info.traces = traces;
  info.trailing_bytes = (bytes.size() - offset) % scan_bytes;
  if (info.trailing_bytes > 0) {
    log::warn(
        "{}: ends {} bytes into a trace of {} (a recording cut short?); that part is left out",
        name, info.trailing_bytes, scan_bytes);
  }
  info.channels = nchan;
  info.bits = bits;
  info.dt_ns = static_cast<double>(range_ns) / samples;
  info.time_window_ns = range_ns;
  info.antenna = r.text(98, 14, "rh_antname");
  info.frequency_mhz = antennaFrequency(info.antenna);
  if (system == 14) info.frequency_mhz = 2700.0;  // StructureScan Mini XT: fixed 2.7 GHz
  if (spm > 0.0f && std::isfinite(spm)) info.trace_spacing_m = 1.0 / spm;
  if (const auto epsr = r.le<float>(54, "rhf_epsr"); epsr >= 1.0f && epsr <= 100.0f)
    info.relative_permittivity = epsr;
  const char* systems[] = {
      "",       "",       "SIR-2000",           "SIR-3000",       "TerraVision",
      "",       "SIR-20", "StructureScan Mini", "SIR-4000",       "SIR-30",
      "SIR-30", "",       "UtilityScan DF",     "UtilityScan HS", "StructureScan Mini XT"};
  info.instrument = system >= 0 && system < 15 && systems[system][0] ? systems[system] : "GSSI";
  if (sps > 0.0f && std::isfinite(sps)) info.scans_per_second = sps;

  std::vector<GnssFix> fixes;
  const fs::path dzg = companion(path, {".DZG", ".dzg"});
  if (!dzg.empty())
    fixes = fixesPerTrace(parseTracedNmea(readWholeFile(dzg), dzg.string()), traces);
  info.has_gnss = !fixes.empty();

  const float centre = bits == 32 ? 0.0f : static_cast<float>(1u << (bits - 1));
  for (std::size_t c = 0; c < nchan; ++c) {
    Radargram rg(samples, traces, info.dt_ns * 1e-9);
    for (std::size_t t = 0; t < traces; ++t) {
      const std::size_t base = offset + t * scan_bytes + c * samples * sample_bytes;
      float* out = rg.trace(t);
      for (std::size_t s = 0; s < samples; ++s) {
        const std::size_t at = base + s * sample_bytes;
        switch (bits) {
          case 8:
            out[s] = static_cast<float>(bytes[at]) - centre;
            break;
          case 16:
            out[s] = static_cast<float>(r.le<std::uint16_t>(at, "samples")) - centre;
            break;
          default:
            out[s] = static_cast<float>(r.le<std::int32_t>(at, "samples"));
            break;
        }
      }
      if (samples > 2) out[0] = out[1] = out[2];
    }
    // Channel c's own header block names its antenna.
    const std::string antenna = c == 0 ? info.antenna : r.text(c * kBlock + 98, 14, "rh_antname");
    rg.antenna().name = antenna;
    if (const auto f = antennaFrequency(antenna)) rg.antenna().frequency_hz = *f * 1e6;
    if (c == 0 && info.frequency_mhz) rg.antenna().frequency_hz = *info.frequency_mhz * 1e6;
    rg.traceSpacing_m() = info.trace_spacing_m;
    if (info.trace_spacing_m) rg.positions() = positionsAlongLine(*rg.alongLineDistances_m(), 0.0);
    rg.gnss() = fixes;
    rg.provenance() = {name, "DZT", info.instrument, fmt::format("channel {}", c)};
    file.channels.push_back(std::move(rg));
  }
  return file;
}

}  // namespace gprmap::io::detail
