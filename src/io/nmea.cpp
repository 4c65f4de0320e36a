#include "nmea.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace gprmap::io::detail {

std::vector<std::string> splitFields(const std::string& s) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream in(s);
  while (std::getline(in, field, ',')) out.push_back(field);
  if (!s.empty() && s.back() == ',') out.emplace_back();
  return out;
}

bool checksumOk(const std::string& sentence, std::string& body) {
  const auto star = sentence.find('*');
  const std::size_t start = sentence.front() == '$' ? 1 : 0;
  body = sentence.substr(start, (star == std::string::npos ? sentence.size() : star) - start);
  if (star == std::string::npos) return true;  // no checksum given
  unsigned sum = 0;
  for (char c : body) sum ^= static_cast<unsigned char>(c);
  const unsigned given =
      static_cast<unsigned>(std::strtoul(sentence.substr(star + 1, 2).c_str(), nullptr, 16));
  return sum == given;
}

/// ddmm.mmmm (or dddmm.mmmm) with hemisphere letter to signed degrees.
std::optional<double> degrees(const std::string& value, const std::string& hemisphere) {
  if (value.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(value.c_str(), &end);
  if (end == value.c_str()) return std::nullopt;
  const double d = static_cast<int>(v / 100.0) + (v - 100.0 * static_cast<int>(v / 100.0)) / 60.0;
  if (hemisphere == "S" || hemisphere == "W") return -d;
  if (hemisphere == "N" || hemisphere == "E") return d;
  return std::nullopt;
}

}  // namespace gprmap::io::detail

namespace gprmap::io {
namespace {

/// The body of a sentence of type `type` ("GGA", "RMC") split into fields, or nothing.
std::optional<std::vector<std::string>> sentenceFields(const std::string& raw, const char* type) {
  std::string sentence = raw;
  while (!sentence.empty() &&
         (sentence.back() == '\r' || sentence.back() == '\n' || sentence.back() == ' ')) {
    sentence.pop_back();
  }
  const auto dollar = sentence.find('$');
  if (dollar == std::string::npos) return std::nullopt;
  sentence = sentence.substr(dollar);
  std::string body;
  if (sentence.size() < 7 || sentence.compare(3, 3, type) != 0 ||
      !detail::checksumOk(sentence, body)) {
    return std::nullopt;
  }
  return detail::splitFields(body);
}

double timeOfDay_s(const std::string& hhmmss_text) {
  const double hhmmss = std::strtod(hhmmss_text.c_str(), nullptr);
  const int hh = static_cast<int>(hhmmss / 10000.0);
  const int mm = static_cast<int>(hhmmss / 100.0) % 100;
  return hh * 3600.0 + mm * 60.0 + (hhmmss - hh * 10000.0 - mm * 100.0);
}

}  // namespace

std::optional<GgaFix> parseGgaSentence(const std::string& raw) {
  const auto fields = sentenceFields(raw, "GGA");
  if (!fields) return std::nullopt;
  const std::vector<std::string>& f = *fields;
  if (f.size() < 10 || f[6].empty() || f[6] == "0") return std::nullopt;  // quality 0: no fix
  const auto lat = detail::degrees(f[2], f[3]);
  const auto lon = detail::degrees(f[4], f[5]);
  if (!lat || !lon || std::abs(*lat) > 90.0 || std::abs(*lon) > 180.0) return std::nullopt;
  GgaFix gga;
  gga.fix.latitude_deg = *lat;
  gga.fix.longitude_deg = *lon;
  gga.fix.height_m = f[9].empty() ? 0.0 : std::strtod(f[9].c_str(), nullptr);
  gga.quality = std::atoi(f[6].c_str());
  gga.satellites = f[7].empty() ? 0 : std::atoi(f[7].c_str());
  if (f.size() > 11 && !f[11].empty()) gga.geoid_separation_m = std::strtod(f[11].c_str(), nullptr);
  if (f[1].size() >= 6) gga.fix.time_of_day_s = timeOfDay_s(f[1]);
  return gga;
}

std::optional<GnssFix> parseGga(const std::string& sentence) {
  if (auto gga = parseGgaSentence(sentence)) return gga->fix;
  return std::nullopt;
}

std::optional<RmcFix> parseRmcSentence(const std::string& raw) {
  const auto fields = sentenceFields(raw, "RMC");
  if (!fields) return std::nullopt;
  const std::vector<std::string>& f = *fields;
  if (f.size() < 9 || f[2] != "A" || f[1].size() < 6) return std::nullopt;
  const auto lat = detail::degrees(f[3], f[4]);
  const auto lon = detail::degrees(f[5], f[6]);
  if (!lat || !lon || std::abs(*lat) > 90.0 || std::abs(*lon) > 180.0) return std::nullopt;
  RmcFix rmc;
  rmc.time_of_day_s = timeOfDay_s(f[1]);
  rmc.latitude_deg = *lat;
  rmc.longitude_deg = *lon;
  constexpr double kMetresPerSecondPerKnot = 1852.0 / 3600.0;
  if (!f[7].empty())
    rmc.speed_m_per_s = std::strtod(f[7].c_str(), nullptr) * kMetresPerSecondPerKnot;
  if (!f[8].empty()) rmc.course_deg = std::strtod(f[8].c_str(), nullptr);
  return rmc;
}

}  // namespace gprmap::io

namespace gprmap::io::detail {

std::vector<TracedFix> parseTracedNmea(const std::string& text, const std::string& /*name*/) {
  std::vector<TracedFix> out;
  double trace = 0.0;
  bool have_trace = false;  // a trace marker waits for its fix
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("Trace #", 0) == 0) {
      trace = std::strtod(line.c_str() + 7, nullptr) - 1.0;  // pulseEKKO counts from 1
      have_trace = true;
    } else if (line.find("$GSSIS") != std::string::npos) {
      const auto fields = splitFields(line.substr(line.find("$GSSIS")));
      if (fields.size() > 1) {
        trace = std::strtod(fields[1].c_str(), nullptr);
        have_trace = true;
      }
    } else if (have_trace) {
      if (auto fix = parseGga(line)) {
        out.push_back({trace, *fix});
        have_trace = false;
      }
    }
  }
  std::sort(out.begin(), out.end(),
            [](const TracedFix& a, const TracedFix& b) { return a.trace < b.trace; });
  return out;
}

std::vector<GnssFix> fixesPerTrace(const std::vector<TracedFix>& fixes, std::size_t traces) {
  std::vector<GnssFix> out;
  if (fixes.empty() || traces == 0) return out;
  out.resize(traces);
  std::size_t k = 0;
  for (std::size_t t = 0; t < traces; ++t) {
    const double x = static_cast<double>(t);
    while (k + 1 < fixes.size() && fixes[k + 1].trace <= x) ++k;
    const TracedFix& a = fixes[k];
    if (x <= a.trace || k + 1 >= fixes.size()) {
      out[t] = a.fix;
      continue;
    }
    const TracedFix& b = fixes[k + 1];
    const double w = (x - a.trace) / (b.trace - a.trace);
    out[t].latitude_deg = a.fix.latitude_deg + w * (b.fix.latitude_deg - a.fix.latitude_deg);
    out[t].longitude_deg = a.fix.longitude_deg + w * (b.fix.longitude_deg - a.fix.longitude_deg);
    out[t].height_m = a.fix.height_m + w * (b.fix.height_m - a.fix.height_m);
    if (a.fix.time_of_day_s && b.fix.time_of_day_s) {
      out[t].time_of_day_s =
          *a.fix.time_of_day_s + w * (*b.fix.time_of_day_s - *a.fix.time_of_day_s);
    }
  }
  return out;
}

}  // namespace gprmap::io::detail
