// Conditioning B-scans for detection: bad input, time zero and frequency on gprMax's output.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "gprmap/core/error.h"
#include "gprmap/core/units.h"
#include "gprmap/detect/bscan_prep.h"
#include "gprmap/io/gpr_file.h"

namespace gprmap::detect {
namespace {

const std::string kPipeSand =
    std::string(GPRMAP_REFERENCE_DIR) + "/gprmax/bscan_pipe_sand_merged.out";

Radargram ripple(std::size_t samples, std::size_t traces) {
  Radargram rg(samples, traces, 1e-10);
  for (std::size_t t = 0; t < traces; ++t)
    for (std::size_t s = 0; s < samples; ++s)
      rg.at(s, t) = static_cast<float>(std::sin(0.3 * s + t));
  return rg;
}

void expectFormatError(const Radargram& rg, const std::string& fragment) {
  BscanPrepOptions o;
  o.trace_spacing_m = 0.02;
  try {
    prepareBscan(rg, o, "line.dzt");
    FAIL() << "no error for " << fragment;
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("line.dzt"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(BscanPrep, RejectsTooSmallNonFiniteAndSilentData) {
  expectFormatError(ripple(100, 3), "too small");
  expectFormatError(ripple(8, 50), "too small");
  Radargram nan = ripple(100, 20);
  nan.at(5, 7) = std::numeric_limits<float>::quiet_NaN();
  expectFormatError(nan, "not a finite number");
  expectFormatError(Radargram(100, 20, 1e-10), "every sample is zero");
  BscanPrepOptions no_spacing;
  EXPECT_THROW(prepareBscan(ripple(100, 20), no_spacing, "line.out"), ConfigError);
}

// A line with GNSS fixes and no positions or spacing (a MALA file with its COR fixes) takes its
// distances from the fixes: here 0.5 m steps due north, then one 0.3 m east, at 52 N.
TEST(BscanPrep, DistancesAlongTheGnssFixesWhereTheFileHasNoSpacing) {
  Radargram rg = ripple(100, 20);
  constexpr double kMetresPerDegreeLat = 111257.0;  // at 52 N (WGS84 meridian arc, 1 m here 1e-5)
  for (std::size_t t = 0; t < 20; ++t) {
    GnssFix f;
    f.latitude_deg =
        52.0 + 0.5 * static_cast<double>(std::min<std::size_t>(t, 18)) / kMetresPerDegreeLat;
    f.longitude_deg =
        4.0 + (t == 19 ? 0.3 / (kMetresPerDegreeLat * std::cos(52.0 * M_PI / 180.0)) : 0.0);
    rg.gnss().push_back(f);
  }
  const PreparedBscan b = prepareBscan(rg, BscanPrepOptions{}, "line.rd3");
  ASSERT_EQ(b.x_m.size(), 20u);
  for (std::size_t t = 0; t <= 18; ++t) EXPECT_NEAR(b.x_m[t], 0.5 * double(t), 2e-3) << t;
  EXPECT_NEAR(b.x_m[19] - b.x_m[18], 0.3, 2e-3);
  // The same distances are the file's own to detect's note on a replaced spacing.
  const std::optional<std::vector<double>> own = fileAlongLineDistances_m(rg);
  ASSERT_TRUE(own);
  EXPECT_EQ(*own, b.x_m);
  EXPECT_NEAR(medianSpacing(*own), 0.5, 2e-3);
  EXPECT_FALSE(fileAlongLineDistances_m(ripple(100, 20)));
  BscanPrepOptions given;  // a spacing given wins over the fixes
  given.trace_spacing_m = 0.1;
  EXPECT_NEAR(prepareBscan(rg, given, "line.rd3").x_m[10], 1.0, 1e-12);
}

// A spacing given replaces the file's own, stated or from positions (a miscalibrated wheel);
// without one the file's is used.
TEST(BscanPrep, AGivenSpacingReplacesTheFilesOwn) {
  Radargram stated = ripple(100, 20);
  stated.traceSpacing_m() = 0.02;
  Radargram placed = ripple(100, 20);
  for (std::size_t t = 0; t < 20; ++t) {
    const Eigen::Vector3d at(0.03 * static_cast<double>(t), 0.0, 0.0);
    placed.positions().push_back({at, at});
  }
  EXPECT_NEAR(prepareBscan(stated, BscanPrepOptions{}, "line.dzt").x_m[10], 0.2, 1e-12);
  EXPECT_NEAR(prepareBscan(placed, BscanPrepOptions{}, "line.sgy").x_m[10], 0.3, 1e-12);
  BscanPrepOptions given;
  given.trace_spacing_m = 0.05;
  for (const Radargram* rg : {&stated, &placed}) {
    const PreparedBscan b = prepareBscan(*rg, given, "line");
    EXPECT_NEAR(b.x_m[10], 0.5, 1e-12);
    EXPECT_NEAR(b.trace_spacing_m, 0.05, 1e-12);
  }
}

TEST(BscanPrep, TimeZeroAndFrequencyOfTheGprMaxReference) {
  io::GprFile file = io::readGprFile(kPipeSand);
  BscanPrepOptions o;
  o.trace_spacing_m = 0.02;
  o.offset_m = 0.05;  // Tx 0.175, Rx 0.225 in the .in file
  const PreparedBscan b = prepareBscan(file.channels.at(0), o, kPipeSand);
  // The 1 GHz Ricker peaks at sqrt(2) / f = 1.414 ns; the direct wave's envelope peak less the
  // offset's air time should find it within a few time steps.
  EXPECT_NEAR(units::sToNs(b.time_zero_s), std::sqrt(2.0), 0.05);
  EXPECT_NEAR(b.frequency_hz, 1e9, 0.1e9);
  EXPECT_EQ(b.x_m.size(), 30u);
  EXPECT_NEAR(b.x_m.back(), 0.58, 1e-9);
  // Columns 16 m MHz / f apart: 1.6 cm at 1 GHz, so 0.8 traces per column.
  EXPECT_NEAR(b.column_traces, 16.0 / (b.frequency_hz * 1e-6) / 0.02, 1e-12);
  EXPECT_EQ(b.cols, static_cast<int>(std::floor(29.0 / b.column_traces)) + 1);
  EXPECT_NEAR(b.row_dt_s, 1.0 / (6.0 * b.frequency_hz), 1e-15);
}

// The image's columns are resampled so that a column is 16 m MHz / f wide: at 400 MHz and 2 cm
// every second trace is a column, and a column between traces is their linear blend.
TEST(BscanPrep, ImageColumnsFollowTheWavelength) {
  Radargram rg = ripple(200, 21);
  BscanPrepOptions o;
  o.trace_spacing_m = 0.02;
  o.frequency_hz = 400e6;
  o.time_zero_ns = 0.0;
  const PreparedBscan wide = prepareBscan(rg, o, "line");
  o.column_spacing_m_mhz = 0.0;
  const PreparedBscan per_trace = prepareBscan(rg, o, "line");
  EXPECT_DOUBLE_EQ(per_trace.column_traces, 1.0);
  EXPECT_EQ(per_trace.cols, 21);
  EXPECT_DOUBLE_EQ(wide.column_traces, 2.0);
  EXPECT_EQ(wide.cols, 11);
  EXPECT_DOUBLE_EQ(wide.traceOfColumn(3), 6.0);
  EXPECT_DOUBLE_EQ(wide.columnOfTrace(7), 3.5);
  ASSERT_EQ(wide.rows, per_trace.rows);
  for (int r = 0; r < wide.rows; r += 7)
    EXPECT_FLOAT_EQ(wide.image[static_cast<std::size_t>(r) * wide.cols + 3],
                    per_trace.image[static_cast<std::size_t>(r) * per_trace.cols + 6]);
  o.column_spacing_m_mhz = 4.0;  // half a trace per column: the odd columns blend two traces
  const PreparedBscan fine = prepareBscan(rg, o, "line");
  EXPECT_EQ(fine.cols, 41);
  const int r = 30;
  const auto at = [r](const PreparedBscan& b, int c) {
    return b.image[static_cast<std::size_t>(r) * b.cols + c];
  };
  EXPECT_NEAR(at(fine, 9), 0.5f * (at(per_trace, 4) + at(per_trace, 5)), 1e-6);
}

}  // namespace
}  // namespace gprmap::detect
