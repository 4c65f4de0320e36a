// core: Radargram invariants, atomic writes, CSV numbers, progress and cancellation, option checks.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <thread>

#include "gprmap/core/atomic_file.h"
#include "gprmap/core/csv_table.h"
#include "gprmap/core/error.h"
#include "gprmap/core/file_checksum.h"
#include "gprmap/core/logging.h"
#include "gprmap/core/options.h"
#include "gprmap/core/progress.h"
#include "gprmap/core/radargram.h"
#include "gprmap/core/text.h"

namespace gprmap {
namespace {
namespace fs = std::filesystem;

TEST(Radargram, StoresTracesContiguously) {
  Radargram rg(3, 2, 2e-10);
  rg.at(2, 1) = -4.0f;
  EXPECT_EQ(rg.trace(1)[2], -4.0f);
  EXPECT_EQ(rg.data()[5], -4.0f);
  EXPECT_FLOAT_EQ(rg.maxAbs(), 4.0f);
  EXPECT_DOUBLE_EQ(rg.timeWindow_s(), 6e-10);
  EXPECT_NO_THROW(rg.validate("rg"));
  rg.positions().resize(1);
  EXPECT_THROW(rg.validate("rg"), FormatError);
  EXPECT_THROW(Radargram(3, 2, -1.0), ConfigError);
}

TEST(Radargram, TracesCopyKeepsTheTimeAxisAntennaAndPositions) {
  Radargram rg(3, 4, 2e-10);
  for (std::size_t i = 0; i < rg.data().size(); ++i) rg.data()[i] = static_cast<float>(i);
  rg.setTimeZero(1e-9);
  rg.antenna().frequency_hz = 400e6;
  rg.traceSpacing_m() = 0.05;
  rg.positions().resize(4);
  for (std::size_t t = 0; t < 4; ++t) rg.positions()[t].tx_m.x() = 0.05 * t;
  const Radargram part = rg.tracesCopy(1, 2);
  ASSERT_EQ(part.traces(), 2u);
  ASSERT_EQ(part.samples(), 3u);
  EXPECT_EQ(part.at(0, 0), 3.0f);  // sample 0 of trace 1
  EXPECT_EQ(part.at(2, 1), 8.0f);  // sample 2 of trace 2
  EXPECT_DOUBLE_EQ(part.dt_s(), 2e-10);
  EXPECT_DOUBLE_EQ(part.timeZero_s(), 1e-9);
  EXPECT_EQ(part.antenna().frequency_hz, 400e6);
  EXPECT_EQ(part.traceSpacing_m(), 0.05);
  ASSERT_EQ(part.positions().size(), 2u);
  EXPECT_DOUBLE_EQ(part.positions()[1].tx_m.x(), 0.10);
  EXPECT_TRUE(part.gnss().empty());
  EXPECT_NO_THROW(part.validate("part"));
  EXPECT_THROW(rg.tracesCopy(3, 2), ConfigError);
}

TEST(Radargram, RefusesSamplesThatAreNotFinite) {
  Radargram rg(8, 3, 1e-10);
  EXPECT_NO_THROW(rg.requireFiniteSamples("line.sgy"));
  rg.at(5, 2) = std::numeric_limits<float>::quiet_NaN();
  try {
    rg.requireFiniteSamples("line.sgy");
    FAIL() << "no FormatError";
  } catch (const FormatError& e) {
    EXPECT_STREQ(e.what(), "line.sgy: sample 5 of trace 2 is not a finite number");
  }
  rg.at(5, 2) = 0.0f;
  rg.at(0, 1) = std::numeric_limits<float>::infinity();
  EXPECT_THROW(rg.requireFiniteSamples("line.sgy"), FormatError);
}

TEST(AtomicFile, ReplacesTheTargetOnlyOnCommit) {
  const fs::path dir = fs::temp_directory_path() / "gprmap_atomic_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path target = dir / "file.txt";
  writeFileAtomically(target, "first");
  {
    AtomicFile pending(target);
    std::ofstream(pending.tempPath()) << "second, never committed";
  }  // an exception path: destructor removes the temporary
  std::ifstream in(target);
  std::string content((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(content, "first");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), {}), 1);
  EXPECT_THROW(writeFileAtomically(dir / "missing_folder" / "x", "y"), IoError);
  fs::remove_all(dir);
}

// A data set's fingerprint: its files' bytes in order and their total size. A copy elsewhere has
// the same one; a changed byte or another order does not.
TEST(FileChecksum, AFingerprintFollowsTheBytesNotThePaths) {
  const fs::path dir = fs::temp_directory_path() / "gprmap_fingerprint_test";
  fs::remove_all(dir);
  fs::create_directories(dir / "copy");
  const auto write = [](const fs::path& p, const std::string& text) { std::ofstream(p) << text; };
  write(dir / "a.dzt", "line one");
  write(dir / "b.dzt", "line two");
  write(dir / "copy" / "a.dzt", "line one");
  write(dir / "copy" / "b.dzt", "line two");
  const std::string fp = filesFingerprint({dir / "a.dzt", dir / "b.dzt"});
  EXPECT_EQ(fp.rfind("crc32:", 0), 0u) << fp;
  EXPECT_EQ(fp.substr(fp.find('/')), "/16");
  EXPECT_EQ(filesFingerprint({dir / "copy" / "a.dzt", dir / "copy" / "b.dzt"}), fp);
  EXPECT_NE(filesFingerprint({dir / "b.dzt", dir / "a.dzt"}), fp);
  write(dir / "copy" / "b.dzt", "line twO");
  EXPECT_NE(filesFingerprint({dir / "copy" / "a.dzt", dir / "copy" / "b.dzt"}), fp);
  // One file's CRC is the checksum's.
  EXPECT_EQ(filesFingerprint({dir / "a.dzt"}), fileChecksum(dir / "a.dzt") + "/8");
  try {
    filesFingerprint({dir / "a.dzt", dir / "missing.dzt"});
    ADD_FAILURE() << "a missing file was fingerprinted";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.dzt: cannot open"), std::string::npos);
  }
  fs::remove_all(dir);
}

TEST(Progress, CountsFromSeveralThreadsAndCancels) {
  std::size_t last_done = 0;
  CancellationToken token;
  Progress p(
      "work", 200, [&](std::size_t done, std::size_t) { last_done = std::max(last_done, done); },
      &token);
  std::thread a([&] {
    for (int i = 0; i < 100; ++i) p.advance();
  });
  std::thread b([&] {
    for (int i = 0; i < 100; ++i) p.advance();
  });
  a.join();
  b.join();
  EXPECT_EQ(p.done(), 200u);
  EXPECT_EQ(last_done, 200u);
  token.cancel();
  EXPECT_THROW(p.advance(), CancelledError);
}

TEST(Options, ChecksNameTheField) {
  try {
    options::requirePositive("FooOptions", "voxel_size_m", -0.5);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "FooOptions.voxel_size_m must be > 0, got -0.5");
  }
  EXPECT_NO_THROW(options::requireInRange("FooOptions", "threads", 4, 0, 8));
  EXPECT_THROW(options::requireInRange("FooOptions", "threads", 9, 0, 8), ConfigError);
  EXPECT_THROW(options::requireNonNegative("FooOptions", "x", -1), ConfigError);
}

TEST(Text, SplitsCsvFieldsTrimmed) {
  using V = std::vector<std::string>;
  EXPECT_EQ(text::splitCsv("trace, x_m ,y_m"), (V{"trace", "x_m", "y_m"}));
  EXPECT_EQ(text::splitCsv("1,,2,"), (V{"1", "", "2", ""}));
  EXPECT_EQ(text::splitCsv("0.5\r"), (V{"0.5"}));
  EXPECT_TRUE(text::splitCsv("").empty());
}

TEST(Csv, NumbersAreWholeFiniteFields) {
  EXPECT_DOUBLE_EQ(csv::numberField(" -1.5e-2 ", "f:2", "x_m"), -0.015);
  for (const char* bad : {"", "1.5abc", "nan", "inf", "1,5", "x"}) {
    EXPECT_THROW(csv::numberField(bad, "f:2", "x_m"), FormatError) << bad;
  }
  try {
    csv::numberField("1.5abc", "f.csv:7", "z_m");
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_STREQ(e.what(), "f.csv:7: column 'z_m' is not a number: '1.5abc'");
  }
}

TEST(Csv, ReadsNamedColumnsByHeader) {
  const fs::path dir = fs::temp_directory_path() / "gprmap_csv_test";
  fs::create_directories(dir);
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return dir / name;
  };
  const fs::path good = write("good.csv", "trace,Z_m,x_m,y_m\n0,0.1,1,2\n\n1,0.2,1.5,2\n");
  const auto cols = csv::readColumns(good, {"x_m", "z_m"});
  ASSERT_EQ(cols.size(), 2u);
  EXPECT_EQ(cols[0], (std::vector<double>{1.0, 1.5}));
  EXPECT_EQ(cols[1], (std::vector<double>{0.1, 0.2}));
  auto message = [&](const fs::path& p, const std::vector<std::string>& names) -> std::string {
    try {
      csv::readColumns(p, names);
    } catch (const Error& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_EQ(message(good, {"x_m", "w_m"}), good.string() + ": no column 'w_m'");
  const fs::path bad = write("bad.csv", "x_m,y_m\n1,2\n1,2abc\n");
  EXPECT_EQ(message(bad, {"y_m"}), bad.string() + ":3: column 'y_m' is not a number: '2abc'");
  const fs::path short_row = write("short.csv", "x_m,y_m\n1\n");
  EXPECT_EQ(message(short_row, {"x_m"}), short_row.string() + ":2: 1 fields, the header has 2");
  EXPECT_EQ(message(write("empty.csv", ""), {"x_m"}),
            (dir / "empty.csv").string() + ": empty file");
  EXPECT_THROW(csv::readColumns(dir / "missing.csv", {"x_m"}), IoError);
  fs::remove_all(dir);
}

TEST(Logging, ParsesLevels) {
  EXPECT_EQ(log::parseLevel("debug"), log::Level::kDebug);
  EXPECT_EQ(log::parseLevel("off"), log::Level::kOff);
  EXPECT_THROW(log::parseLevel("loud"), ConfigError);
}

}  // namespace
}  // namespace gprmap
