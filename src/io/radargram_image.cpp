#include "gprmap/io/radargram_image.h"

#include <fmt/format.h>
#include <png.h>

#include <algorithm>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <vector>

#include "gprmap/core/atomic_file.h"
#include "gprmap/core/error.h"
#include "gprmap/core/options.h"

namespace gprmap::io {
namespace {

/// |value| at the given percentile (0..100) of all samples.
float percentileAbs(const std::vector<float>& data, double percentile) {
  if (data.empty()) return 0.0f;
  std::vector<float> mags(data.size());
  std::transform(data.begin(), data.end(), mags.begin(), [](float v) { return std::fabs(v); });
  const auto k = static_cast<std::size_t>(std::clamp(percentile / 100.0, 0.0, 1.0) *
                                          static_cast<double>(mags.size() - 1));
  std::nth_element(mags.begin(), mags.begin() + static_cast<std::ptrdiff_t>(k), mags.end());
  return mags[k];
}

void writePng(const std::string& path, const std::vector<std::uint8_t>& pixels, int width,
              int height) {
  FILE* fp = std::fopen(path.c_str(), "wb");
  if (!fp) throw IoError(fmt::format("{}: cannot create file", path));
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::fclose(fp);
    throw IoError(fmt::format("{}: PNG encoding failed", path));
  }
  png_init_io(png, fp);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8,
               PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < height; ++y) {
    png_write_row(png,
                  pixels.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(width));
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  if (std::fclose(fp) != 0) throw IoError(fmt::format("{}: write failed", path));
}

}  // namespace

void RadargramImageOptions::validate() const {
  options::requireInRange("RadargramImageOptions", "clip_percentile", clip_percentile, 1.0, 100.0);
  options::requireInRange("RadargramImageOptions", "min_width_px", min_width_px, 1, 100000);
}

void writeRadargramPng(const Radargram& rg, const std::filesystem::path& path,
                       const RadargramImageOptions& options) {
  options.validate();
  if (rg.samples() == 0 || rg.traces() == 0) {
    throw ConfigError(fmt::format("{}: cannot draw an empty radargram", path.string()));
  }
  const int repeat = std::max(1, (options.min_width_px + static_cast<int>(rg.traces()) - 1) /
                                     static_cast<int>(rg.traces()));
  const int width = static_cast<int>(rg.traces()) * repeat;
  const int height = static_cast<int>(rg.samples());
  float clip = percentileAbs(rg.data(), options.clip_percentile);
  if (!(clip > 0.0f)) clip = 1.0f;

  std::vector<std::uint8_t> pixels(static_cast<std::size_t>(width) *
                                   static_cast<std::size_t>(height));
  for (std::size_t t = 0; t < rg.traces(); ++t) {
    const float* tr = rg.trace(t);
    for (int s = 0; s < height; ++s) {
      const float v = std::clamp(tr[s] / clip, -1.0f, 1.0f);
      const auto grey = static_cast<std::uint8_t>(std::lround(127.5f + 127.5f * v));
      for (int r = 0; r < repeat; ++r) {
        pixels[static_cast<std::size_t>(s) * static_cast<std::size_t>(width) + t * repeat + r] =
            grey;
      }
    }
  }
  AtomicFile atomic(path);
  writePng(atomic.tempPath().string(), pixels, width, height);
  atomic.commit();
}

}  // namespace gprmap::io
