// Labelled PLY point clouds: binary round trip, the ASCII variant, and broken files.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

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

}  // namespace
}  // namespace gprmap::io
