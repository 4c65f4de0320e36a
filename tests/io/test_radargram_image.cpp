// Radargram pictures are real PNG files of the expected size.

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "gprmap/core/error.h"
#include "gprmap/io/radargram_image.h"

namespace gprmap::io {
namespace {

std::uint32_t bigEndian(const unsigned char* p) {
  return (std::uint32_t(p[0]) << 24) | (std::uint32_t(p[1]) << 16) | (std::uint32_t(p[2]) << 8) |
         p[3];
}

std::vector<unsigned char> header(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<unsigned char> h(33);
  in.read(reinterpret_cast<char*>(h.data()), 33);
  return h;
}

TEST(RadargramImage, WithAxesTheSectionGetsMargins) {
  Radargram rg(50, 20, 1e-10);
  rg.traceSpacing_m() = 0.05;
  const auto path = std::filesystem::temp_directory_path() / "gprmap_image_axes.png";
  RadargramImageOptions opts;
  opts.width_px = 600;
  opts.height_px = 400;
  opts.velocity_m_per_ns = 0.1;
  writeRadargramPng(rg, path, opts);
  const auto h = header(path);
  EXPECT_EQ(bigEndian(h.data() + 16), 600u + 70 + 70);  // section + time and depth axes
  EXPECT_EQ(bigEndian(h.data() + 20), 400u + 70 + 20);
  std::filesystem::remove(path);
}

TEST(RadargramImage, WritesAGreyPngOfTheRightSize) {
  Radargram rg(50, 20, 1e-10);
  for (std::size_t t = 0; t < 20; ++t) rg.at(10 + t, t) = 1.0f;
  const auto path = std::filesystem::temp_directory_path() / "gprmap_image_test.png";
  RadargramImageOptions opts;
  opts.axes = false;
  writeRadargramPng(rg, path, opts);
  std::ifstream in(path, std::ios::binary);
  unsigned char header[33];
  in.read(reinterpret_cast<char*>(header), sizeof header);
  ASSERT_TRUE(in);
  const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  EXPECT_EQ(0, std::memcmp(header, signature, 8));
  EXPECT_EQ(0, std::memcmp(header + 12, "IHDR", 4));
  EXPECT_EQ(bigEndian(header + 16), 20u);  // one column per trace
  EXPECT_EQ(bigEndian(header + 20), 50u);  // one row per sample
  EXPECT_EQ(header[25], 0);                // colour type grey
  std::filesystem::remove(path);
}

TEST(RadargramImage, RefusesImpossibleInput) {
  Radargram empty;
  EXPECT_THROW(writeRadargramPng(empty, "/tmp/never.png"), ConfigError);
  Radargram rg(4, 4, 1e-10);
  RadargramImageOptions opts;
  opts.clip_percentile = 0.0;
  EXPECT_THROW(writeRadargramPng(rg, "/tmp/never.png", opts), ConfigError);
  EXPECT_FALSE(std::filesystem::exists("/tmp/never.png"));
}

}  // namespace
}  // namespace gprmap::io
