#pragma once
/// \file
/// NMEA 0183 sentences (any talker: GP, GN, GL, ...) as GNSS receivers log them beside GPR lines.
/// A sentence with a bad checksum, no fix or missing fields is "not understood" (nullopt), never an
/// error: receivers write partial sentences at power-up.

#include <optional>
#include <string>

#include "gprmap/core/radargram.h"

namespace gprmap::io {

/// One $xxGGA sentence: position, time of day and the altitude above mean sea level in
/// `height_m`, with the geoid separation (ellipsoid height = height_m + geoid_separation_m).
struct GgaFix {
  GnssFix fix;
  double geoid_separation_m = 0.0;
  int quality = 0;  ///< 1 GPS, 2 DGPS, 4 RTK fixed, 5 RTK float, ...
  int satellites = 0;
};
std::optional<GgaFix> parseGgaSentence(const std::string& sentence);

/// One $xxRMC sentence with status A (valid): time of day, position, course over ground.
struct RmcFix {
  double time_of_day_s = 0.0;
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  std::optional<double> course_deg;  ///< true course over ground, when the receiver gives it
  double speed_m_per_s = 0.0;
};
std::optional<RmcFix> parseRmcSentence(const std::string& sentence);

/// The GnssFix of a GGA sentence (parseGgaSentence(...).fix).
std::optional<GnssFix> parseGga(const std::string& sentence);

}  // namespace gprmap::io
