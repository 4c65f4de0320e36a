// SEG-Y rev 1 as GPR software uses it: 3200-byte textual header (EBCDIC, or ASCII), 400-byte
// binary header, then traces of a 240-byte header and samples, big-endian.
//
// The standard's sample interval (binary header bytes 3217-3218, trace header 117-118) is a
// 16-bit count of microseconds, too coarse for radar. gprmap writes it in picoseconds (the usual
// GPR convention) and records the exact dt and time zero in the textual header
// ("GPRMAP DT_S <seconds>", "GPRMAP TIME_ZERO_S <seconds>"), which its reader prefers. Without
// that line the interval field is read in picoseconds, as ImpDAR and Seismic Unix's dt1tosu
// write it: a whole number of microseconds is never a radar sample interval.
// Samples: written IEEE float32 (format 5); read: 1 (IBM float), 2 (int32), 3 (int16),
// 5 (IEEE float), 8 (int8); little-endian files are recognized by their format code.
// Coordinates: source x/y (73-80) = Tx, group x/y (81-88) = Rx, scalar (71-72), units (89-90):
// 1 = metres (trace positions), 2 = arc seconds (lon/lat of GNSS fixes when there are no
// positions).

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

#include "byte_reader.h"
#include "gprmap/core/atomic_file.h"
#include "gprmap/core/error.h"
#include "gprmap/core/version.h"
#include "readers.h"

namespace gprmap::io::detail {
namespace fs = std::filesystem;
namespace {

constexpr std::size_t kTextBytes = 3200, kBinaryBytes = 400, kTraceHeaderBytes = 240;
constexpr std::size_t kDataStart = kTextBytes + kBinaryBytes;

// EBCDIC (code page 037) for the printable ASCII range 0x20..0x7e.
constexpr std::uint8_t kAsciiToEbcdic[95] = {
    0x40, 0x5a, 0x7f, 0x7b, 0x5b, 0x6c, 0x50, 0x7d, 0x4d, 0x5d, 0x5c, 0x4e, 0x6b, 0x60, 0x4b, 0x61,
    0xf0, 0xf1, 0xf2, 0xf3, 0xf4, 0xf5, 0xf6, 0xf7, 0xf8, 0xf9, 0x7a, 0x5e, 0x4c, 0x7e, 0x6e, 0x6f,
    0x7c, 0xc1, 0xc2, 0xc3, 0xc4, 0xc5, 0xc6, 0xc7, 0xc8, 0xc9, 0xd1, 0xd2, 0xd3, 0xd4, 0xd5, 0xd6,
    0xd7, 0xd8, 0xd9, 0xe2, 0xe3, 0xe4, 0xe5, 0xe6, 0xe7, 0xe8, 0xe9, 0xba, 0xe0, 0xbb, 0xb0, 0x6d,
    0x79, 0x81, 0x82, 0x83, 0x84, 0x85, 0x86, 0x87, 0x88, 0x89, 0x91, 0x92, 0x93, 0x94, 0x95, 0x96,
    0x97, 0x98, 0x99, 0xa2, 0xa3, 0xa4, 0xa5, 0xa6, 0xa7, 0xa8, 0xa9, 0xc0, 0x4f, 0xd0, 0xa1};

char ebcdicToAscii(std::uint8_t e) {
  for (int k = 0; k < 95; ++k) {
    if (kAsciiToEbcdic[k] == e) return static_cast<char>(0x20 + k);
  }
  return ' ';
}

std::string decodeText(const std::uint8_t* p) {
  // ASCII headers start with 'C' (0x43); EBCDIC ones with 0xC3.
  const bool ebcdic = p[0] == 0xC3 || (p[0] != 0x43 && p[0] >= 0x80);
  std::string out(kTextBytes, ' ');
  for (std::size_t k = 0; k < kTextBytes; ++k) {
    out[k] = ebcdic ? ebcdicToAscii(p[k])
                    : (p[k] >= 0x20 && p[k] < 0x7f ? static_cast<char>(p[k]) : ' ');
  }
  return out;
}

double ibmToDouble(std::uint32_t v) {
  if ((v & 0x7fffffffu) == 0) return 0.0;
  const int sign = (v >> 31) ? -1 : 1;
  const int exponent = static_cast<int>((v >> 24) & 0x7f) - 64;
  const double mantissa = static_cast<double>(v & 0x00ffffffu) / 16777216.0;
  return sign * mantissa * std::pow(16.0, exponent);
}

/// Value of "GPRMAP <KEY> <number>" in the textual header, if written by gprmap.
std::optional<double> textValue(const std::string& text, const std::string& key) {
  const std::string tag = "GPRMAP " + key + " ";
  const auto pos = text.find(tag);
  if (pos == std::string::npos) return std::nullopt;
  char* end = nullptr;
  const std::string rest = text.substr(pos + tag.size(), 40);
  const double v = std::strtod(rest.c_str(), &end);
  if (end == rest.c_str() || !std::isfinite(v)) return std::nullopt;
  return v;
}

class Endian {
 public:
  Endian(const ByteReader& r, bool big) : r_(r), big_(big) {}
  template <typename T>
  T get(std::size_t offset, const char* what) const {
    return big_ ? r_.be<T>(offset, what) : r_.le<T>(offset, what);
  }

 private:
  const ByteReader& r_;
  bool big_;
};

bool validFormat(int code) { return code == 1 || code == 2 || code == 3 || code == 5 || code == 8; }
std::size_t formatBytes(int code) { return code == 3 ? 2 : code == 8 ? 1 : 4; }

// ----- writing -----------------------------------------------------------------------------------

class BigEndianBuffer {
 public:
  explicit BigEndianBuffer(std::size_t size) : bytes_(size, 0) {}
  template <typename T>
  void put(std::size_t offset, T value) {
    std::uint8_t b[sizeof(T)];
    std::memcpy(b, &value, sizeof(T));
    for (std::size_t k = 0; k < sizeof(T); ++k) bytes_[offset + k] = b[sizeof(T) - 1 - k];
  }
  std::vector<std::uint8_t>& bytes() { return bytes_; }

 private:
  std::vector<std::uint8_t> bytes_;
};

/// The finest of the SEG-Y scalars -1000, -100, -10, 1 at which every value fits an int32.
std::int16_t coordinateScalar(const std::vector<double>& values) {
  double m = 0.0;
  for (double v : values) m = std::max(m, std::fabs(v));
  for (std::int16_t s : {std::int16_t(-1000), std::int16_t(-100), std::int16_t(-10)}) {
    if (m * -s < 2.0e9) return s;
  }
  return 1;
}

}  // namespace

GprFile readSegy(const fs::path& path) {
  const std::string name = path.string();
  const std::vector<std::uint8_t> bytes = readFileBytes(path);
  const ByteReader r(bytes, name);
  r.require(0, kDataStart, "the SEG-Y textual and binary headers");
  const std::string text = decodeText(bytes.data());

  bool big = true;
  int code = r.be<std::int16_t>(3224, "binary header");
  if (!validFormat(code)) {
    const int le_code = r.le<std::int16_t>(3224, "binary header");
    if (!validFormat(le_code)) {
      throw FormatError(
          fmt::format("{}: unsupported SEG-Y sample format code {} (bytes 3225-3226)", name, code));
    }
    big = false;
    code = le_code;
  }
  const Endian e(r, big);
  const int extended = e.get<std::int16_t>(3504, "binary header");
  const int revision = e.get<std::uint16_t>(3500, "binary header") >> 8;
  std::size_t offset = kDataStart;
  if (revision >= 1 && extended > 0) offset += static_cast<std::size_t>(extended) * kTextBytes;
  const int samples_bin = e.get<std::uint16_t>(3220, "binary header");
  r.require(offset, kTraceHeaderBytes, "the first trace header");
  const int samples_tr = e.get<std::uint16_t>(offset + 114, "trace header");
  const int samples = samples_bin > 0 ? samples_bin : samples_tr;
  if (samples <= 0)
    throw FormatError(fmt::format("{}: SEG-Y file gives 0 samples per trace", name));
  const std::size_t sample_bytes = formatBytes(code);
  const std::size_t trace_bytes =
      kTraceHeaderBytes + static_cast<std::size_t>(samples) * sample_bytes;
  const std::size_t payload = bytes.size() - offset;
  if (payload % trace_bytes != 0) {
    throw FormatError(
        fmt::format("{}: {} bytes of traces are not a whole number of {}-byte traces "
                    "({} samples): truncated or not fixed-length",
                    name, payload, trace_bytes, samples));
  }
  const std::size_t traces = payload / trace_bytes;
  if (traces == 0) throw FormatError(fmt::format("{}: SEG-Y file holds no traces", name));

  const int interval = e.get<std::uint16_t>(3216, "binary header");
  const int interval_tr = e.get<std::uint16_t>(offset + 116, "trace header");
  const int raw_interval = interval > 0 ? interval : interval_tr;
  double dt_s = 0.0;
  if (const auto exact = textValue(text, "DT_S")) {
    dt_s = *exact;
  } else if (raw_interval > 0) {
    dt_s = raw_interval * 1e-12;
  }
  if (!(dt_s > 0.0)) throw FormatError(fmt::format("{}: SEG-Y sample interval is 0", name));

  Radargram rg(static_cast<std::size_t>(samples), traces, dt_s);
  if (const auto tz = textValue(text, "TIME_ZERO_S")) rg.setTimeZero(*tz);
  bool any_position = false;
  bool geographic = false;
  std::vector<TracePosition> positions(traces);
  for (std::size_t t = 0; t < traces; ++t) {
    const std::size_t h = offset + t * trace_bytes;
    const auto scalar = e.get<std::int16_t>(h + 70, "trace header");
    const double f = scalar == 0 ? 1.0 : scalar > 0 ? scalar : -1.0 / scalar;
    const auto coord = [&](std::size_t at) {
      return e.get<std::int32_t>(h + at, "trace header") * f;
    };
    positions[t].tx_m = {coord(72), coord(76), 0.0};
    positions[t].rx_m = {coord(80), coord(84), 0.0};
    if (positions[t].tx_m.squaredNorm() + positions[t].rx_m.squaredNorm() > 0) any_position = true;
    geographic = e.get<std::int16_t>(h + 88, "trace header") == 2;
    float* out = rg.trace(t);
    const std::size_t d = h + kTraceHeaderBytes;
    for (int s = 0; s < samples; ++s) {
      const std::size_t at = d + static_cast<std::size_t>(s) * sample_bytes;
      switch (code) {
        case 1:
          out[s] = static_cast<float>(ibmToDouble(e.get<std::uint32_t>(at, "samples")));
          break;
        case 2:
          out[s] = static_cast<float>(e.get<std::int32_t>(at, "samples"));
          break;
        case 3:
          out[s] = e.get<std::int16_t>(at, "samples");
          break;
        case 5:
          out[s] = e.get<float>(at, "samples");
          break;
        default:
          out[s] = static_cast<std::int8_t>(bytes[at]);
          break;
      }
    }
  }
  if (any_position && geographic) {
    for (const TracePosition& p : positions) {
      rg.gnss().push_back({p.rx_m.y() / 3600.0, p.rx_m.x() / 3600.0, 0.0, std::nullopt});
    }
  } else if (any_position) {
    rg.positions() = std::move(positions);
  }
  GprFile file;
  GprFileInfo& info = file.info;
  info.format = GprFormat::kSegy;
  info.samples = static_cast<std::size_t>(samples);
  info.traces = traces;
  info.bits = static_cast<int>(sample_bytes * 8);
  info.dt_ns = dt_s * 1e9;
  info.time_window_ns = dt_s * samples * 1e9;
  info.has_gnss = !rg.gnss().empty();
  if (const auto f = textValue(text, "FREQUENCY_HZ")) {
    rg.antenna().frequency_hz = *f;
    info.frequency_mhz = *f * 1e-6;
  }
  if (const auto sp = textValue(text, "TRACE_SPACING_M")) info.trace_spacing_m = *sp;
  rg.traceSpacing_m() = info.trace_spacing_m;
  rg.provenance() = {name, "SEG-Y", "", ""};
  file.channels.push_back(std::move(rg));
  return file;
}

void writeSegy(const Radargram& rg, const fs::path& path) {
  if (rg.samples() > 65535) {
    throw ConfigError(fmt::format("{}: SEG-Y holds at most 65535 samples per trace, got {}",
                                  path.string(), rg.samples()));
  }
  // Textual header: 40 lines of 80 characters, EBCDIC.
  std::vector<std::string> lines = {
      fmt::format("GPR LINE WRITTEN BY GPRMAP {}", versionString()),
      fmt::format("SOURCE {}", rg.provenance().source_path.substr(0, 60)),
      fmt::format("GPRMAP DT_S {:.17g}", rg.dt_s()),
      fmt::format("GPRMAP TIME_ZERO_S {:.17g}", rg.timeZero_s()),
      "SAMPLE INTERVAL IN BYTES 3217-3218 AND 117-118 IS IN PICOSECONDS",
      "SAMPLES IEEE FLOAT32; COORDINATES: SOURCE = TX, GROUP = RX"};
  if (rg.antenna().frequency_hz) {
    lines.push_back(fmt::format("GPRMAP FREQUENCY_HZ {:.17g}", *rg.antenna().frequency_hz));
  }
  if (rg.traceSpacing_m())
    lines.push_back(fmt::format("GPRMAP TRACE_SPACING_M {:.17g}", *rg.traceSpacing_m()));
  lines.push_back("END TEXTUAL HEADER");
  BigEndianBuffer head(kDataStart);
  for (std::size_t k = 0; k < kTextBytes; ++k) head.bytes()[k] = 0x40;  // EBCDIC blank
  for (std::size_t l = 0; l < lines.size() && l < 40; ++l) {
    const std::string line = fmt::format("C{:2d} {}", l + 1, lines[l]).substr(0, 80);
    for (std::size_t c = 0; c < line.size(); ++c) {
      const auto ch = static_cast<unsigned char>(line[c]);
      head.bytes()[l * 80 + c] = (ch >= 0x20 && ch < 0x7f) ? kAsciiToEbcdic[ch - 0x20] : 0x40;
    }
  }
  const double ps = std::round(rg.dt_s() * 1e12);
  const auto interval = static_cast<std::uint16_t>(std::clamp(ps, 1.0, 65535.0));
  head.put<std::int32_t>(3200, 1);  // job id
  head.put<std::int32_t>(3204, 1);  // line number
  head.put<std::int16_t>(3212, 1);  // traces per ensemble
  head.put<std::uint16_t>(3216, interval);
  head.put<std::uint16_t>(3218, interval);
  head.put<std::uint16_t>(3220, static_cast<std::uint16_t>(rg.samples()));
  head.put<std::uint16_t>(3222, static_cast<std::uint16_t>(rg.samples()));
  head.put<std::int16_t>(3224, 5);        // IEEE float32
  head.put<std::int16_t>(3226, 1);        // ensemble fold
  head.put<std::int16_t>(3228, 1);        // sorted as recorded
  head.put<std::int16_t>(3254, 1);        // metres
  head.put<std::uint16_t>(3500, 0x0100);  // revision 1.0
  head.put<std::int16_t>(3502, 1);        // fixed-length traces
  head.put<std::int16_t>(3504, 0);        // no extended textual headers

  const bool positions = !rg.positions().empty();
  const bool geographic = !positions && !rg.gnss().empty();
  std::vector<double> coords;
  for (const TracePosition& p : rg.positions())
    coords.insert(coords.end(), {p.tx_m.x(), p.tx_m.y(), p.rx_m.x(), p.rx_m.y()});
  for (const GnssFix& g : rg.gnss())
    coords.insert(coords.end(), {g.longitude_deg * 3600.0, g.latitude_deg * 3600.0});
  const std::int16_t scalar = coordinateScalar(coords);
  const double factor = scalar < 0 ? -scalar : 1.0 / scalar;

  AtomicFile atomic(path);
  {
    std::ofstream out(atomic.tempPath(), std::ios::binary);
    out.write(reinterpret_cast<const char*>(head.bytes().data()),
              static_cast<std::streamsize>(kDataStart));
    BigEndianBuffer trace(kTraceHeaderBytes + 4 * rg.samples());
    for (std::size_t t = 0; t < rg.traces(); ++t) {
      std::fill(trace.bytes().begin(), trace.bytes().begin() + kTraceHeaderBytes, 0);
      const auto n = static_cast<std::int32_t>(t + 1);
      trace.put<std::int32_t>(0, n);
      trace.put<std::int32_t>(4, n);
      trace.put<std::int32_t>(8, 1);
      trace.put<std::int32_t>(12, n);
      trace.put<std::int32_t>(20, n);  // CDP
      trace.put<std::int16_t>(28, 1);  // seismic (here: radar) data
      trace.put<std::int16_t>(70, scalar);
      auto put = [&](std::size_t at, double v) {
        trace.put<std::int32_t>(at, static_cast<std::int32_t>(std::lround(v * factor)));
      };
      if (positions) {
        const TracePosition& p = rg.positions()[t];
        put(72, p.tx_m.x());
        put(76, p.tx_m.y());
        put(80, p.rx_m.x());
        put(84, p.rx_m.y());
        trace.put<std::int16_t>(88, 1);
      } else if (geographic) {
        const GnssFix& g = rg.gnss()[t];
        put(72, g.longitude_deg * 3600.0);
        put(76, g.latitude_deg * 3600.0);
        put(80, g.longitude_deg * 3600.0);
        put(84, g.latitude_deg * 3600.0);
        trace.put<std::int16_t>(88, 2);
      }
      trace.put<std::uint16_t>(114, static_cast<std::uint16_t>(rg.samples()));
      trace.put<std::uint16_t>(116, interval);
      const float* v = rg.trace(t);
      for (std::size_t s = 0; s < rg.samples(); ++s)
        trace.put<float>(kTraceHeaderBytes + 4 * s, v[s]);
      out.write(reinterpret_cast<const char*>(trace.bytes().data()),
                static_cast<std::streamsize>(trace.bytes().size()));
    }
    out.close();
    if (!out) throw IoError(fmt::format("{}: write failed", path.string()));
  }
  atomic.commit();
}

}  // namespace gprmap::io::detail
