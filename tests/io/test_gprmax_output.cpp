// gprMax HDF5 output files: the reference files' header facts, write/read round trips of both
// layouts, and clear errors for files that are not gprMax output.

#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <limits>

#include "gprmap/core/error.h"
#include "gprmap/io/gprmax_output.h"

namespace gprmap::io {
namespace {
namespace fs = std::filesystem;

const fs::path kReference = fs::path(GPRMAP_REFERENCE_DIR) / "gprmax";

class TempDir {
 public:
  TempDir() : path_(fs::temp_directory_path() / ("gprmap_io_" + std::to_string(::getpid()))) {
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  fs::path operator/(const std::string& name) const { return path_ / name; }
  std::size_t entries() const {
    return static_cast<std::size_t>(std::distance(fs::directory_iterator(path_), {}));
  }

 private:
  fs::path path_;
};

TEST(GprMaxOutput, ReadsTheSingleRunReferenceFile) {
  const GprMaxOutput out = readGprMaxOutput(kReference / "ascan_pipe_sand.out");
  EXPECT_EQ(out.gprmax_version, "3.1.7");
  EXPECT_FALSE(out.merged);
  EXPECT_EQ(out.traces, 1);
  EXPECT_EQ(out.iterations, 1189);
  EXPECT_NEAR(out.dt_s, 1.17933e-11, 1e-16);
  ASSERT_TRUE(out.nx_ny_nz.has_value());
  EXPECT_EQ((*out.nx_ny_nz)[0], 200);
  EXPECT_EQ((*out.nx_ny_nz)[1], 140);
  ASSERT_EQ(out.rxs.size(), 1u);
  EXPECT_EQ(out.rxs[0].name, "Rx(105,112,0)");
  EXPECT_DOUBLE_EQ(out.rxs[0].position_m.x(), 0.525);
  ASSERT_EQ(out.srcs.size(), 1u);
  EXPECT_EQ(out.srcs[0].type, "HertzianDipole");
  EXPECT_DOUBLE_EQ(out.srcs[0].position_m.x(), 0.475);
  EXPECT_EQ(out.rxs[0].components.at("Ez").size(), 1189u);
  EXPECT_EQ(out.rxs[0].components.at("Ez")[0], 0.0f);  // output before the first update
}

TEST(GprMaxOutput, ReadsTheMergedReferenceFile) {
  const GprMaxOutput out = readGprMaxOutput(kReference / "bscan_pipe_sand_merged.out");
  EXPECT_TRUE(out.merged);
  EXPECT_EQ(out.traces, 30);
  EXPECT_EQ(out.iterations, 1189);
  EXPECT_EQ(out.rxs[0].components.at("Ez").size(), 1189u * 30u);
  const Radargram rg = toRadargram(out, "merged.out");
  EXPECT_EQ(rg.samples(), 1189u);
  EXPECT_EQ(rg.traces(), 30u);
  EXPECT_TRUE(rg.positions().empty());  // gprMax's merge keeps no positions
  EXPECT_GT(rg.maxAbs(), 0.0f);
}

GprMaxOutput smallBscan() {
  GprMaxOutput out;
  out.title = "round trip";
  out.writer = "gprmap test";
  out.iterations = 4;
  out.traces = 3;
  out.merged = true;
  out.dt_s = 1e-11;
  out.dx_dy_dz_m = std::array<double, 3>{0.005, 0.005, 0.005};
  out.nx_ny_nz = std::array<std::int64_t, 3>{10, 20, 1};
  out.srcsteps = {2, 0, 0};
  GprMaxSource src{
      "HertzianDipole", {0.1, 0.2, 0}, {{0.1, 0.2, 0}, {0.11, 0.2, 0}, {0.12, 0.2, 0}}};
  GprMaxReceiver rx{
      "Rx(3,4,0)", {0.15, 0.2, 0}, {{0.15, 0.2, 0}, {0.16, 0.2, 0}, {0.17, 0.2, 0}}, {}};
  std::vector<float> ez(12);
  for (std::size_t k = 0; k < ez.size(); ++k) ez[k] = static_cast<float>(k) - 5.5f;
  rx.components["Ez"] = ez;
  out.srcs.push_back(src);
  out.rxs.push_back(rx);
  return out;
}

TEST(GprMaxOutput, MergedRoundTripKeepsTracePositions) {
  TempDir dir;
  const GprMaxOutput out = smallBscan();
  writeGprMaxOutput(out, dir / "b.out");
  EXPECT_EQ(dir.entries(), 1u);  // no temporary left behind
  const GprMaxOutput back = readGprMaxOutput(dir / "b.out");
  EXPECT_EQ(back.title, "round trip");
  EXPECT_EQ(back.writer, "gprmap test");
  EXPECT_TRUE(back.merged);
  EXPECT_EQ(back.traces, 3);
  EXPECT_EQ(back.srcsteps[0], 2);
  EXPECT_EQ(back.rxs[0].components.at("Ez"), out.rxs[0].components.at("Ez"));
  const Radargram rg = toRadargram(back, "b.out");
  ASSERT_EQ(rg.positions().size(), 3u);
  EXPECT_DOUBLE_EQ(rg.positions()[2].tx_m.x(), 0.12);
  EXPECT_DOUBLE_EQ(rg.positions()[2].rx_m.x(), 0.17);
  EXPECT_FLOAT_EQ(rg.at(1, 2), 5.0f - 5.5f);  // (iteration 1, trace 2) = element 1 * 3 + 2
}

// gprmap's fast mode states the pulse's departure (it records no direct wave); gprMax's files do
// not. A departure outside the time window is a malformed file.
TEST(GprMaxOutput, ThePulseDepartureRoundTripsAndIsChecked) {
  TempDir dir;
  EXPECT_FALSE(toRadargram(readGprMaxOutput(kReference / "bscan_pipe_sand_merged.out"), "ref")
                   .antenna()
                   .pulse_departure_s.has_value());
  GprMaxOutput out = smallBscan();
  out.pulse_departure_s = 1.5 * out.dt_s;
  writeGprMaxOutput(out, dir / "t0.out");
  const GprMaxOutput back = readGprMaxOutput(dir / "t0.out");
  ASSERT_TRUE(back.pulse_departure_s.has_value());
  EXPECT_DOUBLE_EQ(*back.pulse_departure_s, 1.5 * out.dt_s);
  EXPECT_DOUBLE_EQ(*toRadargram(back, "t0.out").antenna().pulse_departure_s, 1.5 * out.dt_s);
  out.pulse_departure_s = double(out.iterations) * out.dt_s;  // at the window's end
  writeGprMaxOutput(out, dir / "late.out");
  try {
    readGprMaxOutput(dir / "late.out");
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("late.out"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("PulseDeparture"), std::string::npos) << e.what();
  }
}

// A time step of 1e300 s or inf (a damaged header) is refused naming the file, not carried into
// a conversion as an infinite time window.
TEST(GprMaxOutput, AnImpossibleTimeStepIsRefused) {
  TempDir dir;
  for (const double dt_s : {1e300, std::numeric_limits<double>::infinity()}) {
    GprMaxOutput out = smallBscan();
    out.dt_s = dt_s;
    writeGprMaxOutput(out, dir / "dt.out");
    try {
      readGprMaxOutput(dir / "dt.out");
      ADD_FAILURE() << "dt " << dt_s << " read";
    } catch (const FormatError& e) {
      EXPECT_NE(std::string(e.what()).find("dt.out: not a gprMax output file: dt is"),
                std::string::npos)
          << e.what();
    }
  }
}

TEST(GprMaxOutput, RejectsInconsistentDataWithoutWriting) {
  TempDir dir;
  GprMaxOutput out = smallBscan();
  out.rxs[0].components["Ez"].pop_back();
  EXPECT_THROW(writeGprMaxOutput(out, dir / "bad.out"), ConfigError);
  EXPECT_EQ(dir.entries(), 0u);
  EXPECT_THROW(writeGprMaxOutput(smallBscan(), "/nonexistent/folder/x.out"), IoError);
}

TEST(GprMaxOutput, ClearErrorsForBadFiles) {
  TempDir dir;
  EXPECT_THROW(readGprMaxOutput(dir / "missing.out"), IoError);
  { std::ofstream(dir / "text.out") << "not hdf5"; }
  try {
    readGprMaxOutput(dir / "text.out");
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("text.out: not an HDF5 file"), std::string::npos);
  }
  // A truncated copy of a real output file.
  {
    std::ifstream in(kReference / "ascan_pipe_sand.out", std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), {});
    std::ofstream(dir / "trunc.out", std::ios::binary).write(bytes.data(), 3000);
  }
  EXPECT_THROW(readGprMaxOutput(dir / "trunc.out"), Error);
}

/// Writes a file in the layout of the gprMax 3.0 betas: no `gprMax` attribute, 'dx, dy, dz',
/// sources under /txs/txN and `Position` stored as datasets.
void writeGprMax30Beta(const fs::path& path) {
  const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  auto scalar = [&](hid_t obj, const char* name, hid_t type, const void* v) {
    const hid_t sp = H5Screate(H5S_SCALAR);
    const hid_t a = H5Acreate2(obj, name, type, sp, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, type, v);
    H5Aclose(a);
    H5Sclose(sp);
  };
  auto vector = [&](hid_t obj, const char* name, const double* v, bool dataset) {
    const hsize_t n = 3;
    const hid_t sp = H5Screate_simple(1, &n, nullptr);
    const hid_t o =
        dataset
            ? H5Dcreate2(obj, name, H5T_NATIVE_DOUBLE, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT)
            : H5Acreate2(obj, name, H5T_NATIVE_DOUBLE, sp, H5P_DEFAULT, H5P_DEFAULT);
    dataset ? H5Dwrite(o, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v)
            : H5Awrite(o, H5T_NATIVE_DOUBLE, v);
    dataset ? H5Dclose(o) : H5Aclose(o);
    H5Sclose(sp);
  };
  const long long iterations = 5, one = 1;
  const double dt = 2e-12, d[3] = {0.002, 0.002, 0.002}, rx[3] = {0.1, 0.2, 0},
               tx[3] = {0.05, 0.2, 0};
  scalar(f, "Iterations", H5T_NATIVE_LLONG, &iterations);
  scalar(f, "dt", H5T_NATIVE_DOUBLE, &dt);
  scalar(f, "nrx", H5T_NATIVE_LLONG, &one);
  scalar(f, "ntx", H5T_NATIVE_LLONG, &one);
  vector(f, "dx, dy, dz", d, false);
  const hid_t rxs = H5Gcreate2(f, "rxs", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const hid_t rx1 = H5Gcreate2(rxs, "rx1", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  vector(rx1, "Position", rx, true);
  const float ez[5] = {0, 1, 2, 3, 4};
  const hsize_t n = 5;
  const hid_t sp = H5Screate_simple(1, &n, nullptr);
  const hid_t ds =
      H5Dcreate2(rx1, "Ez", H5T_NATIVE_FLOAT, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Dwrite(ds, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, ez);
  H5Dclose(ds);
  H5Sclose(sp);
  const hid_t txs = H5Gcreate2(f, "txs", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const hid_t tx1 = H5Gcreate2(txs, "tx1", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  vector(tx1, "Position", tx, true);
  for (hid_t g : {tx1, txs, rx1, rxs}) H5Gclose(g);
  H5Fclose(f);
}

TEST(GprMaxOutput, CorruptedFilesThatBreakLibhdf5GiveErrors) {
  // Inputs found by fuzzing: libhdf5 overflows a buffer on one and never returns on the other. The
  // library runs in a child process with a deadline, so both end as FormatError.
  const fs::path data = fs::path(GPRMAP_SOURCE_DIR) / "tests" / "io" / "data";
  EXPECT_THROW(readGprMaxOutput(data / "fuzz_hdf5_overflow.out"), FormatError);
  try {
    readGprMaxOutput(data / "fuzz_hdf5_hang.out");
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("corrupted HDF5 file"), std::string::npos) << e.what();
  }
}

TEST(GprMaxOutput, ReadsTheOlderLayoutOfGprMax30) {
  TempDir dir;
  writeGprMax30Beta(dir / "old.out");
  const GprMaxOutput out = readGprMaxOutput(dir / "old.out");
  EXPECT_EQ(out.gprmax_version, "");
  EXPECT_EQ(out.iterations, 5);
  ASSERT_TRUE(out.dx_dy_dz_m.has_value());
  EXPECT_DOUBLE_EQ((*out.dx_dy_dz_m)[0], 0.002);
  ASSERT_EQ(out.rxs.size(), 1u);
  EXPECT_EQ(out.rxs[0].components.size(), 1u);  // Ez only; Position is not a field
  EXPECT_DOUBLE_EQ(out.rxs[0].position_m.x(), 0.1);
  ASSERT_EQ(out.srcs.size(), 1u);
  EXPECT_DOUBLE_EQ(out.srcs[0].position_m.x(), 0.05);
  EXPECT_EQ(toRadargram(out, "old.out").at(3, 0), 3.0f);
}

}  // namespace
}  // namespace gprmap::io
