// Readers of real GPR formats: the real files of ../shared/reference/realdata/ with their header
// facts and bytes read independently, synthetic files for the variants the formats allow (8/32-bit
// and multi-channel DZT, float32 DT1, RD7, little-endian and IBM SEG-Y), lossless round trips, and
// clear errors for broken input.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>

#include "gprmap/core/error.h"
#include "gprmap/io/gpr_file.h"

namespace gprmap::io {
namespace {
namespace fs = std::filesystem;

const fs::path kReal = fs::path(GPRMAP_REFERENCE_DIR) / "realdata";

std::vector<std::uint8_t> bytesOf(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::vector<std::uint8_t>((std::istreambuf_iterator<char>(in)), {});
}

void writeBytes(const fs::path& p, const std::vector<std::uint8_t>& b) {
  std::ofstream(p, std::ios::binary)
      .write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

template <typename T>
T le(const std::vector<std::uint8_t>& b, std::size_t at) {
  T v;
  std::memcpy(&v, b.data() + at, sizeof(T));
  return v;
}

template <typename T>
void putLe(std::vector<std::uint8_t>& b, std::size_t at, T v) {
  std::memcpy(b.data() + at, &v, sizeof(T));
}

class TempDir {
 public:
  TempDir() : path_(fs::temp_directory_path() / ("gprmap_readers_" + std::to_string(::getpid()))) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  fs::path operator/(const std::string& n) const { return path_ / n; }

 private:
  fs::path path_;
};

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

// ----- the real files ------------------------------------------------------------------------

TEST(RealFiles, GssiDzt) {
  const fs::path p = kReal / "GPRPy_GSSI" / "FILE____032.DZT";
  const GprFile f = readGprFile(p);
  EXPECT_EQ(f.info.format, GprFormat::kDzt);
  EXPECT_EQ(f.info.instrument, "SIR-3000");
  EXPECT_EQ(f.info.antenna, "400MHz");
  EXPECT_DOUBLE_EQ(*f.info.frequency_mhz, 400.0);
  EXPECT_EQ(f.info.channels, 1u);
  EXPECT_EQ(f.info.bits, 16);
  EXPECT_EQ(f.info.samples, 512u);
  EXPECT_EQ(f.info.traces, 1040u);
  EXPECT_DOUBLE_EQ(f.info.time_window_ns, 48.0);
  EXPECT_DOUBLE_EQ(*f.info.trace_spacing_m, 1.0 / 50.0);  // 50 scans per metre
  EXPECT_DOUBLE_EQ(*f.info.scans_per_second, 100.0);
  // Independent reading: 1024-byte header, then uint16 samples scan by scan, centred at 2^15.
  const auto b = bytesOf(p);
  auto sample = [&](std::size_t s, std::size_t t) {
    return le<std::uint16_t>(b, 1024 + 2 * (t * 512 + s)) - 32768.0;
  };
  for (auto [s, t] :
       {std::pair<std::size_t, std::size_t>{100, 0}, {7, 500}, {511, 1039}, {250, 77}, {2, 3}}) {
    EXPECT_EQ(f.channels[0].at(s, t), sample(s, t)) << s << "," << t;
  }
  // Samples 0 and 1 hold GSSI's scan number and marks: replaced by sample 2.
  EXPECT_EQ(sample(0, 0), -32768.0);
  EXPECT_EQ(f.channels[0].at(0, 0), sample(2, 0));
  EXPECT_EQ(f.channels[0].at(1, 600), sample(2, 600));
}

TEST(RealFiles, SensorsAndSoftwareDt1) {
  const fs::path p = kReal / "GPRPy_SnS_ComOffs" / "XLINE00.DT1";
  const GprFile f = readGprFile(p);
  EXPECT_EQ(f.info.format, GprFormat::kDt1);
  EXPECT_NE(f.info.instrument.find("pE PRO"), std::string::npos);
  EXPECT_DOUBLE_EQ(*f.info.frequency_mhz, 50.0);
  EXPECT_EQ(f.info.traces, 531u);
  EXPECT_EQ(f.info.samples, 1500u);
  EXPECT_DOUBLE_EQ(f.info.time_window_ns, 1200.0);
  EXPECT_NEAR(f.info.dt_ns, 0.8, 1e-12);
  EXPECT_DOUBLE_EQ(*f.info.trace_spacing_m, 2.0 * 0.3048);  // 2 ft
  const Radargram& rg = f.channels[0];
  EXPECT_DOUBLE_EQ(*rg.antenna().separation_m, 3.0 * 0.3048);
  EXPECT_NEAR(rg.timeZero_s(), -(3.18 - 1.0) * 0.8e-9, 1e-15);
  EXPECT_TRUE(f.info.has_gnss);  // GPS.xyz track
  EXPECT_EQ(f.info.projected_track, kReal / "GPRPy_SnS_ComOffs" / "GPS.xyz");
  ASSERT_EQ(rg.positions().size(), 531u);
  EXPECT_NEAR(rg.positions().front().rx_m.x(), 267918.654, 1e-6);  // track start
  EXPECT_NEAR(rg.positions().back().rx_m.y(), 4178786.927, 1e-6);  // track end
  const auto b = bytesOf(p);
  for (auto [s, t] :
       {std::pair<std::size_t, std::size_t>{0, 0}, {700, 3}, {1499, 530}, {42, 250}}) {
    const std::size_t trace = t * (128 + 2 * 1500);
    EXPECT_EQ(rg.at(s, t), le<std::int16_t>(b, trace + 128 + 2 * s)) << s << "," << t;
  }
}

TEST(RealFiles, MalaRd3) {
  const fs::path p = kReal / "ImpDAR_MALA" / "ten_col.rd3";
  const GprFile f = readGprFile(p);
  EXPECT_EQ(f.info.format, GprFormat::kRd3);
  EXPECT_EQ(f.info.antenna, "500_shielded_egrip");
  EXPECT_DOUBLE_EQ(*f.info.frequency_mhz, 500.0);
  EXPECT_EQ(f.info.samples, 512u);
  EXPECT_EQ(f.info.traces, 10u);
  EXPECT_NEAR(f.info.time_window_ns, 422.06, 0.01);
  EXPECT_DOUBLE_EQ(*f.channels[0].antenna().separation_m, 0.18);
  EXPECT_TRUE(f.info.has_gnss);  // ten_col.cor
  EXPECT_NEAR(f.channels[0].gnss()[0].latitude_deg, 75.63203, 1e-6);
  EXPECT_NEAR(f.channels[0].gnss()[0].longitude_deg, -35.98767333333, 1e-9);
  const auto b = bytesOf(p);
  for (auto [s, t] : {std::pair<std::size_t, std::size_t>{0, 0}, {300, 4}, {511, 9}}) {
    EXPECT_EQ(f.channels[0].at(s, t), le<std::int16_t>(b, 2 * (t * 512 + s)));
  }
}

// ----- round trips ---------------------------------------------------------------------------

void expectSameLine(const Radargram& a, const Radargram& b, bool exact_positions) {
  ASSERT_EQ(a.samples(), b.samples());
  ASSERT_EQ(a.traces(), b.traces());
  EXPECT_EQ(a.data(), b.data());  // samples bit for bit
  EXPECT_DOUBLE_EQ(a.dt_s(), b.dt_s());
  EXPECT_DOUBLE_EQ(a.timeZero_s(), b.timeZero_s());
  ASSERT_EQ(a.positions().size(), b.positions().size());
  // SEG-Y keeps coordinates as scaled integers: centimetres for UTM-sized numbers, so rounding
  // moves them by up to half a centimetre.
  const double tolerance = exact_positions ? 0.0 : 0.00501;
  for (std::size_t t = 0; t < a.positions().size(); ++t) {
    EXPECT_NEAR(a.positions()[t].rx_m.x(), b.positions()[t].rx_m.x(), tolerance);
    EXPECT_NEAR(a.positions()[t].tx_m.y(), b.positions()[t].tx_m.y(), tolerance);
  }
}

TEST(RoundTrip, EveryRealFileThroughSegyAndHdf5) {
  TempDir dir;
  for (const fs::path& p :
       {kReal / "GPRPy_GSSI" / "FILE____032.DZT", kReal / "GPRPy_SnS_ComOffs" / "XLINE00.DT1",
        kReal / "ImpDAR_MALA" / "ten_col.rd3"}) {
    SCOPED_TRACE(p.string());
    const Radargram original = readGprFile(p).channels[0];
    writeGprFile(original, dir / "line.sgy", GprFormat::kSegy);
    const GprFile segy = readGprFile(dir / "line.sgy");
    expectSameLine(original, segy.channels[0], false);
    EXPECT_EQ(segy.info.traces, original.traces());
    writeGprFile(original, dir / "line.out", GprFormat::kGprMax);
    const Radargram h5 = readGprFile(dir / "line.out").channels[0];
    ASSERT_EQ(h5.samples(), original.samples());
    EXPECT_EQ(h5.data(), original.data());
    EXPECT_DOUBLE_EQ(h5.dt_s(), original.dt_s());
  }
}

// ----- synthetic variants --------------------------------------------------------------------

/// A DZT file: `nchan` header blocks, then scans of nchan * samples values of `bits` bits.
std::vector<std::uint8_t> makeDzt(int bits, int nchan, int samples, int traces,
                                  std::uint16_t rh_data,
                                  const std::function<std::uint32_t(int, int, int)>& value) {
  const std::size_t offset = (rh_data == 0 || rh_data >= 1024) ? 1024u * nchan : 1024u * rh_data;
  std::vector<std::uint8_t> b(
      offset + static_cast<std::size_t>(nchan) * samples * traces * bits / 8, 0);
  for (int c = 0; c < nchan; ++c) {
    const std::size_t h = 1024u * c;
    putLe<std::uint16_t>(b, h, static_cast<std::uint16_t>(0x00ff | (c << 8)));
    putLe<std::uint16_t>(b, h + 2, rh_data);
    putLe<std::uint16_t>(b, h + 4, static_cast<std::uint16_t>(samples));
    putLe<std::uint16_t>(b, h + 6, static_cast<std::uint16_t>(bits));
    putLe<float>(b, h + 14, 0.0f);  // no survey wheel
    putLe<float>(b, h + 26, 25.0f);
    putLe<std::uint16_t>(b, h + 52, static_cast<std::uint16_t>(nchan));
    std::memcpy(b.data() + h + 98, c == 0 ? "51600S" : "D50800", 7);
  }
  for (int t = 0; t < traces; ++t)
    for (int c = 0; c < nchan; ++c)
      for (int s = 0; s < samples; ++s) {
        const std::size_t at =
            offset + (((static_cast<std::size_t>(t) * nchan + c) * samples + s) * bits / 8);
        const std::uint32_t v = value(c, t, s);
        if (bits == 8) b[at] = static_cast<std::uint8_t>(v);
        if (bits == 16) putLe<std::uint16_t>(b, at, static_cast<std::uint16_t>(v));
        if (bits == 32) putLe<std::uint32_t>(b, at, v);
      }
  return b;
}

TEST(Synthetic, DztBitDepthsChannelsAndHeaderConventions) {
  TempDir dir;
  // 8-bit unsigned, two channels, rh_data given in 1024-byte blocks (rh_data < 1024).
  writeBytes(dir / "a.dzt",
             makeDzt(8, 2, 16, 5, 2, [](int c, int t, int s) { return 100 + c * 50 + t + s; }));
  const GprFile a = readGprFile(dir / "a.dzt");
  ASSERT_EQ(a.channels.size(), 2u);
  EXPECT_EQ(a.info.bits, 8);
  EXPECT_EQ(a.channels[0].at(3, 4), 100 + 4 + 3 - 128.0f);
  EXPECT_EQ(a.channels[0].at(0, 4), a.channels[0].at(2, 4));
  EXPECT_EQ(a.channels[1].at(3, 4), 150 + 4 + 3 - 128.0f);
  EXPECT_DOUBLE_EQ(*a.info.frequency_mhz, 1600.0);
  EXPECT_DOUBLE_EQ(*a.channels[1].antenna().frequency_hz, 800e6);
  EXPECT_FALSE(a.info.trace_spacing_m.has_value());
  // 32-bit signed, rh_data in bytes (>= 1024), one channel.
  writeBytes(dir / "b.dzt", makeDzt(32, 1, 8, 3, 1024, [](int, int t, int s) {
               return static_cast<std::uint32_t>(-1000 * (t + 1) + s);
             }));
  const GprFile b = readGprFile(dir / "b.dzt");
  EXPECT_EQ(b.channels[0].at(5, 2), -3000.0f + 5.0f);
  EXPECT_EQ(b.info.traces, 3u);
}

TEST(Synthetic, GnssCompanionsGiveAFixPerTrace) {
  TempDir dir;
  // A DZT with a DZG: fixes at scans 0 and 4, interpolated in between.
  writeBytes(dir / "g.dzt", makeDzt(16, 1, 8, 5, 0, [](int, int, int) { return 32768u; }));
  std::ofstream(dir / "g.DZG")
      << "$GSSIS,0,1234\n"
         "$GPGGA,120000.00,4807.000,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*6C\n"
         "$GSSIS,4,1235\n"
         "$GPGGA,120004.00,4807.004,N,01131.000,E,1,08,0.9,549.4,M,46.9,M,,*60\n";
  const GprFile g = readGprFile(dir / "g.dzt");
  EXPECT_TRUE(g.info.has_gnss);
  ASSERT_EQ(g.channels[0].gnss().size(), 5u);
  EXPECT_NEAR(g.channels[0].gnss()[0].latitude_deg, 48.0 + 7.0 / 60.0, 1e-9);
  EXPECT_NEAR(g.channels[0].gnss()[0].longitude_deg, 11.0 + 31.0 / 60.0, 1e-9);
  EXPECT_NEAR(g.channels[0].gnss()[2].latitude_deg, 48.0 + 7.002 / 60.0, 1e-9);
  EXPECT_NEAR(g.channels[0].gnss()[2].height_m, 547.4, 1e-9);
  EXPECT_NEAR(*g.channels[0].gnss()[4].time_of_day_s, 12 * 3600.0 + 4.0, 1e-9);
  // A DT1 with a pulseEKKO .GPS (trace numbers from 1); a sentence with a bad checksum is skipped.
  std::ofstream(dir / "p.HD")
      << "NUMBER OF TRACES = 3\nNUMBER OF PTS/TRC = 2\nTOTAL TIME WINDOW = 4\n";
  std::vector<std::uint8_t> b(3 * (128 + 4), 0);
  for (int t = 0; t < 3; ++t) putLe<float>(b, t * 132 + 8, 2.0f);
  writeBytes(dir / "p.DT1", b);
  std::ofstream(dir / "p.GPS")
      << "Trace #1 at position 0.0\n"
         "$GPGGA,120000.00,4807.000,S,01131.000,W,1,08,0.9,10.0,M,46.9,M,,*52\n"
         "Trace #3 at position 2.0\n"
         "$GPGGA,120002.00,4807.000,S,01131.000,W,1,08,0.9,12.0,M,46.9,M,,*00\n";
  const GprFile p = readGprFile(dir / "p.DT1");
  ASSERT_EQ(p.channels[0].gnss().size(), 3u);
  EXPECT_NEAR(p.channels[0].gnss()[2].latitude_deg, -(48.0 + 7.0 / 60.0), 1e-9);
  EXPECT_NEAR(p.channels[0].gnss()[2].height_m, 10.0, 1e-9);  // the second fix was refused
}

/// A DT1 of three traces of two points at the header positions `positions` [m], with its HD.
void writeSmallDt1(const fs::path& dt1, const std::vector<float>& positions) {
  fs::path hd = dt1;
  hd.replace_extension(".HD");
  std::ofstream(hd) << "NUMBER OF TRACES = " << positions.size()
                    << "\nNUMBER OF PTS/TRC = 2\nTOTAL TIME WINDOW = 4\nPOSITION UNITS = m\n";
  std::vector<std::uint8_t> b(positions.size() * (128 + 4), 0);
  for (std::size_t t = 0; t < positions.size(); ++t) {
    putLe<float>(b, t * 132 + 4, positions[t]);
    putLe<float>(b, t * 132 + 8, 2.0f);
  }
  writeBytes(dt1, b);
}

TEST(Synthetic, Dt1GpsXyzTrackIsTheFoldersOnlyLine) {
  TempDir dir;
  // Three traces 1 m apart by their headers, a two-row track 10 m long: spread along it. A
  // byte-order mark, CR line ends, a comment and a blank line are passed over.
  writeSmallDt1(dir / "x.DT1", {0.0f, 1.0f, 2.0f});
  std::ofstream(dir / "GPS.xyz")
      << "\xEF\xBB\xBF# easting, northing, elevation\r\n"
         "500000.0, 4000000.0, 100.0\r\n\r\n500006.0, 4000008.0, 104.0\r\n";
  const GprFile x = readGprFile(dir / "x.DT1");
  EXPECT_EQ(x.info.projected_track, dir / "GPS.xyz");
  EXPECT_TRUE(x.info.projected_track_problem.empty()) << x.info.projected_track_problem;
  EXPECT_TRUE(x.info.has_gnss);
  ASSERT_EQ(x.channels[0].positions().size(), 3u);
  EXPECT_NEAR(x.channels[0].positions()[1].tx_m.x(), 500003.0, 1e-9);  // half way
  EXPECT_NEAR(x.channels[0].positions()[1].rx_m.y(), 4000004.0, 1e-9);
  EXPECT_NEAR(x.channels[0].positions()[2].tx_m.z(), 104.0, 1e-9);

  // Header positions counting down (the line walked from its far end): the first trace is still
  // at the track's start. A row per trace is taken as it is.
  writeSmallDt1(dir / "x.DT1", {4.0f, 3.0f, 0.0f});
  const GprFile down = readGprFile(dir / "x.DT1");
  EXPECT_NEAR(down.channels[0].positions()[0].tx_m.x(), 500000.0, 1e-9);
  EXPECT_NEAR(down.channels[0].positions()[1].tx_m.x(), 500001.5, 1e-9);  // a quarter
  EXPECT_NEAR(down.channels[0].positions()[2].tx_m.y(), 4000008.0, 1e-9);
  std::ofstream(dir / "GPS.xyz") << "1 2 3\n4 5 6\n7 8 9\n";
  EXPECT_NEAR(readGprFile(dir / "x.DT1").channels[0].positions()[1].tx_m.y(), 5.0, 1e-12);

  // Read by a bare name from inside the folder: the same line, not a second one.
  const fs::path was = fs::current_path();
  fs::current_path(dir / "");
  const GprFile bare = readGprFile("x.DT1");
  fs::current_path(was);
  EXPECT_EQ(bare.info.projected_track, fs::path("GPS.xyz"));

  // A row that is not three numbers, a track of one row, rows at one place: the line still reads,
  // on its header positions, with the problem named (run refuses to place it by the track).
  const auto problemOf = [&](const std::string& content) {
    std::ofstream(dir / "GPS.xyz") << content;
    const GprFile f = readGprFile(dir / "x.DT1");
    EXPECT_TRUE(f.info.projected_track.empty());
    EXPECT_FALSE(f.info.has_gnss);
    EXPECT_NEAR(f.channels[0].positions()[0].tx_m.x(), 4.0, 1e-9);
    return f.info.projected_track_problem;
  };
  EXPECT_NE(problemOf("500000.0 4000000.0 100.0\n500006.0 north 104.0\n")
                .find("GPS.xyz: line 2: expected x, y, z (three numbers), got '500006.0 north "
                      "104.0'"),
            std::string::npos);
  EXPECT_NE(problemOf("1 2 3 4\n5 6 7 8\n").find("GPS.xyz: line 1: expected x, y, z"),
            std::string::npos);
  EXPECT_NE(problemOf("500000.0 4000000.0 100.0\n")
                .find("GPS.xyz: 1 position(s); a track needs "
                      "at least two"),
            std::string::npos);
  EXPECT_NE(problemOf("5 5 1\n5 5 2\n").find("GPS.xyz: every position is the same place"),
            std::string::npos);

  // Beside a second DT1 line (of either case) the track could be either's: neither takes it.
  std::ofstream(dir / "GPS.xyz") << "500000.0, 4000000.0, 100.0\n500006.0, 4000008.0, 104.0\n";
  writeSmallDt1(dir / "y.dt1", {0.0f, 1.0f, 2.0f});
  const GprFile two = readGprFile(dir / "x.DT1");
  EXPECT_TRUE(two.info.projected_track.empty());
  EXPECT_TRUE(two.info.projected_track_problem.empty());
  EXPECT_FALSE(two.info.has_gnss);
  EXPECT_NEAR(two.channels[0].positions()[2].tx_m.x(), 0.0, 1e-9);  // along the line
}

TEST(Synthetic, Dt1FloatVariantAndRd7) {
  TempDir dir;
  {
    std::ofstream(dir / "f.HD")
        << "1234\nNUMBER OF TRACES = 2\nNUMBER OF PTS/TRC = 4\n"
           "TOTAL TIME WINDOW = 10\nPOSITION UNITS = m\nSTEP SIZE USED = 0.25\n";
    std::vector<std::uint8_t> b(2 * (128 + 16), 0);
    for (int t = 0; t < 2; ++t) {
      putLe<float>(b, t * 144 + 0, t + 1.0f);
      putLe<float>(b, t * 144 + 4, 0.25f * t);
      putLe<float>(b, t * 144 + 8, 4.0f);
      putLe<float>(b, t * 144 + 20, 4.0f);
      for (int s = 0; s < 4; ++s) putLe<float>(b, t * 144 + 128 + 4 * s, 0.5f * s - t);
    }
    writeBytes(dir / "f.DT1", b);
  }
  const GprFile f = readGprFile(dir / "f.DT1");
  EXPECT_EQ(f.info.bits, 32);
  {  // the same file with a damaged antenna separation (1e308 m) in its header
    std::ofstream(dir / "f.HD") << "1234\nNUMBER OF TRACES = 2\nNUMBER OF PTS/TRC = 4\n"
                                   "TOTAL TIME WINDOW = 10\nPOSITION UNITS = m\nSTEP SIZE USED = "
                                   "0.25\nANTENNA SEPARATION = 1e308\n";
    try {
      readGprFile(dir / "f.DT1");
      ADD_FAILURE() << "an antenna separation of 1e308 m was read";
    } catch (const FormatError& e) {
      EXPECT_NE(std::string(e.what()).find("f.HD: ANTENNA SEPARATION = 1e+308 is impossible"),
                std::string::npos)
          << e.what();
    }
  }
  EXPECT_EQ(f.channels[0].at(3, 1), 1.5f - 1.0f);
  EXPECT_NEAR(f.info.dt_ns, 2.5, 1e-12);
  {
    std::ofstream(dir / "m.rad") << "SAMPLES:3\nFREQUENCY:1000\nTIMEWINDOW:3\nLAST TRACE:2\n"
                                    "ANTENNAS:MALA 250MHz\nDISTANCE INTERVAL:0.05\n";
    std::vector<std::uint8_t> b(2 * 3 * 4);
    for (int k = 0; k < 6; ++k) putLe<std::int32_t>(b, 4 * k, -70000 * k);
    writeBytes(dir / "m.rd7", b);
  }
  const GprFile m = readGprFile(dir / "m.rd7");
  EXPECT_EQ(m.info.bits, 32);
  EXPECT_EQ(m.channels[0].at(2, 1), -70000.0f * 5);
  EXPECT_DOUBLE_EQ(*m.info.frequency_mhz, 250.0);
  EXPECT_DOUBLE_EQ(*m.info.trace_spacing_m, 0.05);
}

/// A minimal SEG-Y: ASCII text header, given byte order, format code and dt field.
std::vector<std::uint8_t> makeSegy(bool big, int code, std::uint16_t dt_field, int samples,
                                   int traces) {
  const std::size_t sb = code == 3 ? 2 : 4;
  std::vector<std::uint8_t> b(3600 + traces * (240 + samples * sb), 0);
  std::memset(b.data(), ' ', 3200);
  std::memcpy(b.data(), "C 1 TEST", 8);
  auto put16 = [&](std::size_t at, std::uint16_t v) {
    b[at] = big ? v >> 8 : v & 0xff;
    b[at + 1] = big ? v & 0xff : v >> 8;
  };
  auto put32 = [&](std::size_t at, std::uint32_t v) {
    for (int k = 0; k < 4; ++k)
      b[at + (big ? k : 3 - k)] = static_cast<std::uint8_t>(v >> (24 - 8 * k));
  };
  put16(3216, dt_field);
  put16(3220, static_cast<std::uint16_t>(samples));
  put16(3224, static_cast<std::uint16_t>(code));
  for (int t = 0; t < traces; ++t) {
    const std::size_t h = 3600 + t * (240 + samples * sb);
    put16(h + 114, static_cast<std::uint16_t>(samples));
    for (int s = 0; s < samples; ++s) {
      const std::size_t at = h + 240 + s * sb;
      if (code == 3) put16(at, static_cast<std::uint16_t>(static_cast<std::int16_t>(s - 2 * t)));
      if (code == 1) put32(at, 0xC2760000u);  // IBM float -118.0
    }
  }
  return b;
}

TEST(Synthetic, SegyByteOrdersFormatsAndIntervalUnits) {
  TempDir dir;
  writeBytes(dir / "le.sgy", makeSegy(false, 3, 100, 6, 3));  // little-endian int16, 100 ps
  const GprFile le_file = readGprFile(dir / "le.sgy");
  EXPECT_EQ(le_file.channels[0].at(5, 2), 5.0f - 4.0f);
  EXPECT_NEAR(le_file.info.dt_ns, 0.1, 1e-12);  // the interval field in picoseconds
  writeBytes(dir / "ibm.sgy", makeSegy(true, 1, 2000, 1000, 1));  // IBM float
  const GprFile ibm = readGprFile(dir / "ibm.sgy");
  EXPECT_EQ(ibm.channels[0].at(10, 0), -118.0f);
  EXPECT_NEAR(ibm.info.dt_ns, 2.0, 1e-12);
}

// ----- bad input -----------------------------------------------------------------------------

TEST(BadInput, ClearErrorsNeverCrashes) {
  TempDir dir;
  const auto dzt = bytesOf(kReal / "GPRPy_GSSI" / "FILE____032.DZT");
  writeBytes(dir / "short.dzt", std::vector<std::uint8_t>(dzt.begin(), dzt.begin() + 600));
  EXPECT_NE(
      errorOf([&] { readGprFile(dir / "short.dzt"); }).find("file too short for the DZT header"),
      std::string::npos);
  writeBytes(dir / "noscan.dzt", std::vector<std::uint8_t>(dzt.begin(), dzt.begin() + 1500));
  EXPECT_NE(errorOf([&] { readGprFile(dir / "noscan.dzt"); }).find("holds no complete trace"),
            std::string::npos);
  auto zero = dzt;
  putLe<std::uint16_t>(zero, 4, 0);
  writeBytes(dir / "zero.dzt", zero);
  EXPECT_NE(errorOf([&] { readGprFile(dir / "zero.dzt"); }).find("0 samples"), std::string::npos);
  auto bits = dzt;
  putLe<std::uint16_t>(bits, 6, 12);
  writeBytes(dir / "bits.dzt", bits);
  EXPECT_NE(errorOf([&] { readGprFile(dir / "bits.dzt"); }).find("12 bits"), std::string::npos);

  // DT1 whose HD claims more traces than the file holds, and one without its HD.
  const auto dt1 = bytesOf(kReal / "GPRPy_SnS_ComOffs" / "XLINE00.DT1");
  writeBytes(dir / "cut.DT1", std::vector<std::uint8_t>(dt1.begin(), dt1.begin() + 3128 * 10));
  fs::copy_file(kReal / "GPRPy_SnS_ComOffs" / "XLINE00.HD", dir / "cut.HD");
  EXPECT_NE(errorOf([&] { readGprFile(dir / "cut.DT1"); }).find("cannot hold the 531 traces"),
            std::string::npos);
  writeBytes(dir / "alone.DT1", std::vector<std::uint8_t>(dt1.begin(), dt1.begin() + 3128));
  EXPECT_NE(errorOf([&] {
              readGprFile(dir / "alone.DT1");
            }).find("companion header file alone.HD is missing"),
            std::string::npos);

  // RD3 whose RAD claims 20 traces.
  fs::copy_file(kReal / "ImpDAR_MALA" / "ten_col.rd3", dir / "claim.rd3");
  { std::ofstream(dir / "claim.rad") << "SAMPLES:512\nTIMEWINDOW:422.06\nLAST TRACE:20\n"; }
  EXPECT_NE(errorOf([&] { readGprFile(dir / "claim.rd3"); }).find("claims 20 traces"),
            std::string::npos);

  // Random bytes in every format: an error, never a crash.
  std::mt19937 rng(7);
  std::vector<std::uint8_t> noise(5000);
  for (auto& v : noise) v = static_cast<std::uint8_t>(rng());
  for (const char* ext : {".dzt", ".sgy", ".out"}) {
    writeBytes(dir / (std::string("noise") + ext), noise);
    EXPECT_NE(errorOf([&] { readGprFile(dir / (std::string("noise") + ext)); }), "no error") << ext;
  }
  EXPECT_NE(errorOf([&] { readGprFile(dir / "missing.dzt"); }).find("no such file"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { readGprFile(dir / "line.xyz"); }).find("no such file"),
            std::string::npos);
  writeBytes(dir / "line.xyz", noise);
  EXPECT_NE(errorOf([&] { readGprFile(dir / "line.xyz"); }).find("unknown GPR file type"),
            std::string::npos);
}

}  // namespace
}  // namespace gprmap::io
