#include "gprmap/io/radargram_image.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "gprmap/core/atomic_file.h"
#include "gprmap/core/error.h"
#include "gprmap/core/options.h"
#include "gprmap/core/text.h"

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

/// A "nice" tick step (1, 2 or 5 times a power of ten) giving about `count` ticks over `range`.
double niceStep(double range, int count) {
  const double raw = range / std::max(1, count);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * p >= raw) return m * p;
  }
  return 10.0 * p;
}

std::string tickLabel(double v, double step) {
  const int decimals = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  return fmt::format("{:.{}f}", std::fabs(v) < 1e-12 ? 0.0 : v, decimals);
}

const cv::Scalar kInk(0), kPaper(255);
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kFontScale = 0.42;

void text(cv::Mat& img, const std::string& s, cv::Point at,
          int align /*-1 left, 0 centre, 1 right*/, double scale = kFontScale) {
  int base = 0;
  const cv::Size size = cv::getTextSize(s, kFont, scale, 1, &base);
  const int x = align < 0 ? at.x : align == 0 ? at.x - size.width / 2 : at.x - size.width;
  cv::putText(img, s, cv::Point(x, at.y + size.height / 2), kFont, scale, kInk, 1, cv::LINE_AA);
}

}  // namespace

void RadargramImageOptions::validate() const {
  options::requireInRange("RadargramImageOptions", "clip_percentile", clip_percentile, 1.0, 100.0);
  options::requireInRange("RadargramImageOptions", "width_px", width_px, 0, 20000);
  options::requireInRange("RadargramImageOptions", "height_px", height_px, 0, 20000);
  if (velocity_m_per_ns)
    options::requirePositive("RadargramImageOptions", "velocity_m_per_ns", *velocity_m_per_ns);
}

void requirePngName(const std::filesystem::path& path) {
  if (text::toLower(path.extension().string()) != ".png") {
    throw ConfigError(
        fmt::format("{}: pictures are written as PNG; name the file .png", path.string()));
  }
}

void writeRadargramPng(const Radargram& rg, const std::filesystem::path& path,
                       const RadargramImageOptions& options) {
  options.validate();
  requirePngName(path);
  if (rg.samples() == 0 || rg.traces() == 0) {
    throw ConfigError(fmt::format("{}: cannot draw an empty radargram", path.string()));
  }
  requireOutputFolder(path);
  float clip = percentileAbs(rg.data(), options.clip_percentile);
  if (!(clip > 0.0f)) clip = 1.0f;
  // The section: rows are samples, columns traces.
  cv::Mat section(static_cast<int>(rg.samples()), static_cast<int>(rg.traces()), CV_8UC1);
  for (std::size_t t = 0; t < rg.traces(); ++t) {
    const float* tr = rg.trace(t);
    for (std::size_t s = 0; s < rg.samples(); ++s) {
      const float v = std::clamp(tr[s] / clip, -1.0f, 1.0f);
      section.at<std::uint8_t>(static_cast<int>(s), static_cast<int>(t)) =
          static_cast<std::uint8_t>(std::lround(127.5f + 127.5f * v));
    }
  }
  cv::Mat picture;
  if (!options.axes) {
    picture = section;
  } else {
    const int w = options.width_px > 0 ? options.width_px
                                       : std::clamp(static_cast<int>(rg.traces()) * 4, 480, 1600);
    const int h = options.height_px > 0 ? options.height_px
                                        : std::clamp(static_cast<int>(rg.samples()), 360, 900);
    cv::Mat scaled;
    cv::resize(section, scaled, cv::Size(w, h), 0, 0,
               (w < section.cols || h < section.rows) ? cv::INTER_AREA : cv::INTER_NEAREST);
    const int left = 70, right = options.velocity_m_per_ns ? 70 : 25, top = 70, bottom = 20;
    picture = cv::Mat(h + top + bottom, w + left + right, CV_8UC1, kPaper);
    scaled.copyTo(picture(cv::Rect(left, top, w, h)));
    cv::rectangle(picture, cv::Rect(left - 1, top - 1, w + 2, h + 2), kInk, 1);

    // Distance axis along the top.
    const auto d = rg.alongLineDistances_m();
    // Trace indices from 0, as detections and ground truth give them.
    const double x_first = d ? d->front() : 0.0;
    const double x_last = d ? d->back() : static_cast<double>(rg.traces() - 1);
    const double x_range = std::max(1e-9, x_last - x_first);
    const double xs = niceStep(x_range, 8);
    for (double v = std::ceil(x_first / xs) * xs; v <= x_last + 1e-9 * xs; v += xs) {
      const int px = left + static_cast<int>(std::lround((v - x_first) / x_range * (w - 1)));
      cv::line(picture, {px, top - 1}, {px, top - 6}, kInk, 1);
      text(picture, tickLabel(v, xs), {px, top - 14}, 0);
    }
    text(picture, d ? "distance [m]" : "trace", {left + w / 2, top - 32}, 0);

    // Two-way time on the left, depth on the right.
    const double t0 = rg.timeZero_s() * 1e9;
    const double t1 = t0 + static_cast<double>(rg.samples() - 1) * rg.dt_s() * 1e9;
    const double ts = niceStep(t1 - t0, 8);
    for (double v = std::ceil(t0 / ts) * ts; v <= t1 + 1e-9 * ts; v += ts) {
      const int py = top + static_cast<int>(std::lround((v - t0) / (t1 - t0) * (h - 1)));
      cv::line(picture, {left - 1, py}, {left - 6, py}, kInk, 1);
      text(picture, tickLabel(v, ts), {left - 9, py}, 1);
    }
    text(picture, "time [ns]", {8, top - 32}, -1);
    if (options.velocity_m_per_ns) {
      const double v = *options.velocity_m_per_ns;
      const double z0 = 0.5 * v * t0, z1 = 0.5 * v * t1;
      const double zs = niceStep(z1 - z0, 8);
      for (double z = std::ceil(z0 / zs) * zs; z <= z1 + 1e-9 * zs; z += zs) {
        const int py = top + static_cast<int>(std::lround((z - z0) / (z1 - z0) * (h - 1)));
        cv::line(picture, {left + w, py}, {left + w + 5, py}, kInk, 1);
        text(picture, tickLabel(z, zs), {left + w + 9, py}, -1);
      }
      text(picture, fmt::format("depth [m], v = {:g} m/ns", v), {left + w + right - 4, top - 32},
           1);
    }
    if (!options.markers.empty()) {
      cv::Mat colour;
      cv::cvtColor(picture, colour, cv::COLOR_GRAY2BGR);
      picture = colour;
      const double t_first = rg.timeZero_s();
      const double t_span = (rg.samples() - 1) * rg.dt_s();
      const double x_span = std::max(1.0, static_cast<double>(rg.traces() - 1));
      for (const ImageMarker& m : options.markers) {
        const cv::Point p(
            left + static_cast<int>(std::lround(m.trace / x_span * (w - 1))),
            top + static_cast<int>(std::lround((m.time_s - t_first) / t_span * (h - 1))));
        if (p.x < left || p.x >= left + w || p.y < top || p.y >= top + h)
          continue;  // off the section
        switch (m.kind) {
          case ImageMarker::Kind::kCurve:
            cv::circle(picture, p, 1, cv::Scalar(0, 200, 255), cv::FILLED);
            break;
          case ImageMarker::Kind::kEnd:
            cv::drawMarker(picture, p, cv::Scalar(255, 120, 0), cv::MARKER_TILTED_CROSS, 10, 2);
            break;
          case ImageMarker::Kind::kApex:
            cv::drawMarker(picture, p, cv::Scalar(0, 0, 255), cv::MARKER_CROSS, 14, 2);
            if (!m.label.empty()) {
              cv::putText(picture, m.label, p + cv::Point(8, -8), kFont, kFontScale,
                          cv::Scalar(0, 0, 255), 1, cv::LINE_AA);
            }
            break;
        }
      }
    }
    const std::string title =
        options.title.empty()
            ? std::filesystem::path(rg.provenance().source_path).filename().string()
            : options.title;
    text(picture, title, {left + w / 2, 14}, 0, 0.5);
  }
  std::vector<std::uint8_t> png;
  if (!cv::imencode(".png", picture, png))
    throw IoError(fmt::format("{}: PNG encoding failed", path.string()));
  writeFileAtomically(path, std::string(png.begin(), png.end()));
}

}  // namespace gprmap::io
