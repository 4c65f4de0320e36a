// Labelled PLY point clouds: binary round trip, the ASCII variant, and broken files.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "gprmap/core/error.h"
#include "gprmap/io/point_cloud.h"

namespace gprmap::io {
namespace {

TEST(PointCloud, BinaryRoundTripAndAscii) {
  const auto dir = std::filesystem::temp_directory_path();
  std::vector<LabelledPoint> pts = {{{1.5f, -2.0f, 0.25f}, 3, 0.5f, 7},
                                    {{0.0f, 0.0f, -1.0f}, 1, 1.0f, -1}};
  writePly(pts, dir / "gprmap_cloud.ply", "scene frame");
  const auto back = readPly(dir / "gprmap_cloud.ply");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].position_m, pts[0].position_m);
  EXPECT_EQ(back[0].class_id, 3);
  EXPECT_FLOAT_EQ(back[0].confidence, 0.5f);
  EXPECT_EQ(back[1].instance, -1);
  std::ofstream(dir / "gprmap_ascii.ply")
      << "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
         "property float y\nproperty float z\nproperty uchar class\n"
         "property float confidence\nproperty int instance\nend_header\n"
         "1 2 3 4 0.9 5\n";
  const auto ascii = readPly(dir / "gprmap_ascii.ply");
  ASSERT_EQ(ascii.size(), 1u);
  EXPECT_EQ(ascii[0].class_id, 4);
  EXPECT_EQ(ascii[0].instance, 5);
  // Truncated binary data and a foreign file.
  std::ifstream in(dir / "gprmap_cloud.ply", std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  std::ofstream(dir / "gprmap_cut.ply", std::ios::binary) << bytes.substr(0, bytes.size() - 5);
  EXPECT_THROW(readPly(dir / "gprmap_cut.ply"), FormatError);
  std::ofstream(dir / "gprmap_not.ply") << "hello";
  EXPECT_THROW(readPly(dir / "gprmap_not.ply"), FormatError);
  for (const char* f :
       {"gprmap_cloud.ply", "gprmap_ascii.ply", "gprmap_cut.ply", "gprmap_not.ply"}) {
    std::filesystem::remove(dir / f);
  }
}

/// The message readPly throws for `body` after an ascii header of `count` vertices.
std::string asciiPlyError(const std::string& count, const std::string& body) {
  const auto path = std::filesystem::temp_directory_path() / "gprmap_bad_values.ply";
  std::ofstream(path) << "ply\nformat ascii 1.0\nelement vertex " << count
                      << "\nproperty float x\nproperty float y\nproperty float z\n"
                         "property uchar class\nproperty float confidence\nproperty int "
                         "instance\nend_header\n"
                      << body;
  std::string message;
  try {
    readPly(path);
  } catch (const FormatError& e) {
    message = e.what();
  }
  std::filesystem::remove(path);
  return message;
}

TEST(PointCloud, ImpossibleValuesAndCountsAreRefusedBeforeAnyWork) {
  // iostreams do not read "nan" (malformed); a binary file can hold one.
  EXPECT_NE(asciiPlyError("2", "1 2 3 1 0.9 0\nnan 2 3 1 0.9 0\n").find("vertex 1 of 2"),
            std::string::npos);
  const auto binary = std::filesystem::temp_directory_path() / "gprmap_nan.ply";
  writePly({{{1.0f, 2.0f, 3.0f}, 1, 0.9f, 0},
            {{std::numeric_limits<float>::quiet_NaN(), 2.0f, 3.0f}, 1, 0.9f, 0}},
           binary, "scene frame");
  try {
    readPly(binary);
    ADD_FAILURE() << "a NaN coordinate was read";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("vertex 1 has a non-finite value"), std::string::npos);
  }
  std::filesystem::remove(binary);
  EXPECT_NE(asciiPlyError("1", "1 2 3 250 0.9 0\n").find("class 250, not a known class id"),
            std::string::npos);
  EXPECT_NE(asciiPlyError("1", "1 2 3 256 0.9 0\n").find("class 256, not a class id"),
            std::string::npos);
  // Two billion vertices announced in a few bytes: refused without allocating them.
  EXPECT_NE(asciiPlyError("2000000000", "1 2 3 1 0.9 0\n").find("more than the"),
            std::string::npos);
}

}  // namespace
}  // namespace gprmap::io
