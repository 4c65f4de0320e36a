#include "gprmap/survey/trajectory.h"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "gprmap/core/csv_table.h"
#include "gprmap/core/error.h"
#include "gprmap/core/input_file.h"
#include "gprmap/core/text.h"
#include "gprmap/core/units.h"
#include "gprmap/io/nmea.h"

namespace gprmap::survey {
namespace {

constexpr double kDegToRad = units::kPi / 180.0;
/// Track headings are taken over at least this distance, so GNSS jitter of a slow cart does not
/// swing them.
constexpr double kMinHeadingBaseline_m = 0.05;

Eigen::Quaterniond yawPitchRoll(double yaw_rad, double pitch_rad, double roll_rad) {
  return Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(-pitch_rad, Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX());
}

/// Headings along the track where the file gives none: the grid direction between neighbours at
/// least kMinHeadingBaseline_m apart (the nearest such pair), level.
void attitudesFromTrack(std::vector<TrajectorySample>& samples) {
  const std::size_t n = samples.size();
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t a = i, b = i;
    while (true) {
      const bool can_a = a > 0, can_b = b + 1 < n;
      if (!can_a && !can_b) break;
      if (can_b) ++b;
      if (can_a) --a;
      const Eigen::Vector2d d = (samples[b].position_P - samples[a].position_P).head<2>();
      if (d.norm() >= kMinHeadingBaseline_m) break;
    }
    const Eigen::Vector2d d = (samples[b].position_P - samples[a].position_P).head<2>();
    const double yaw = d.norm() > 0.0 ? std::atan2(d.y(), d.x()) : 0.0;
    samples[i].q_P_B = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  }
}

}  // namespace

Eigen::Quaterniond attitudeFromHeading(const ProjectedCrs& crs, const Geodetic& position,
                                       double heading_deg, double pitch_deg, double roll_deg) {
  // Heading is clockwise from true north; the grid's yaw is counter-clockwise from grid east, and
  // grid north lies `convergence` clockwise of true north.
  const double grid_azimuth_deg = heading_deg - crs.convergence_deg(position);
  return yawPitchRoll((90.0 - grid_azimuth_deg) * kDegToRad, pitch_deg * kDegToRad,
                      roll_deg * kDegToRad);
}

Trajectory readTrajectoryCsv(const std::filesystem::path& path, const ProjectedCrs& crs) {
  const std::string name = path.string();
  std::istringstream in(readWholeFile(path));
  std::string header_line;
  if (!std::getline(in, header_line)) throw FormatError(fmt::format("{}: empty trajectory", name));
  std::map<std::string, std::size_t> col;
  const std::vector<std::string> header = text::splitCsv(header_line);
  for (std::size_t i = 0; i < header.size(); ++i) col[text::toLower(header[i])] = i;
  auto has = [&](const char* c) { return col.count(c) > 0; };
  const bool geodetic = has("latitude_deg") && has("longitude_deg");
  const bool projected = has("easting_m") && has("northing_m");
  if (!geodetic && !projected) {
    throw FormatError(fmt::format(
        "{}: header names no position (latitude_deg,longitude_deg or easting_m,northing_m)", name));
  }
  if (!has("height_m")) throw FormatError(fmt::format("{}: header has no height_m column", name));
  if (!has("trace") && !has("time_s")) {
    throw FormatError(fmt::format("{}: header has neither a trace nor a time_s column", name));
  }
  const bool quaternion = has("qw") && has("qx") && has("qy") && has("qz");
  const bool heading = has("heading_deg");

  Trajectory t;
  t.source = name;
  t.has_attitude = quaternion || heading;
  csv::forEachRow(
      in, name, header.size(), [&](const std::vector<std::string>& f, const std::string& where) {
        auto value = [&](const char* c) { return csv::numberField(f[col.at(c)], where, c); };
        TrajectorySample s;
        if (has("trace")) s.trace = value("trace");
        if (has("time_s")) s.time_s = value("time_s");
        Geodetic g;
        if (geodetic) {
          g = {value("latitude_deg"), value("longitude_deg"), value("height_m")};
          try {
            s.position_P = crs.toProjected(g);
          } catch (const ConfigError& e) {
            throw FormatError(fmt::format("{}: {}", where, e.what()));
          }
        } else {
          s.position_P = {value("easting_m"), value("northing_m"), value("height_m")};
          g = crs.toGeodetic(s.position_P);
        }
        if (quaternion) {
          Eigen::Quaterniond q_enu_b(value("qw"), value("qx"), value("qy"), value("qz"));
          if (!(q_enu_b.norm() > 0.5)) {
            throw FormatError(fmt::format("{}: quaternion qw,qx,qy,qz is not a rotation", where));
          }
          q_enu_b.normalize();
          s.q_P_B =
              Eigen::AngleAxisd(crs.convergence_deg(g) * kDegToRad, Eigen::Vector3d::UnitZ()) *
              q_enu_b;
        } else if (heading) {
          s.q_P_B = attitudeFromHeading(crs, g, value("heading_deg"),
                                        has("pitch_deg") ? value("pitch_deg") : 0.0,
                                        has("roll_deg") ? value("roll_deg") : 0.0);
        }
        t.samples.push_back(s);
      });
  if (t.samples.empty()) throw FormatError(fmt::format("{}: trajectory has no samples", name));
  if (!t.has_attitude) attitudesFromTrack(t.samples);
  return t;
}

Trajectory readTrajectoryNmea(const std::filesystem::path& path, const ProjectedCrs& crs) {
  const std::string name = path.string();
  std::istringstream in(readWholeFile(path));
  std::vector<io::GgaFix> fixes;
  std::map<long, double> course_by_time_cs;  // centiseconds of the day
  for (std::string line; std::getline(in, line);) {
    if (auto gga = io::parseGgaSentence(line)) {
      if (gga->fix.time_of_day_s) fixes.push_back(*gga);
    } else if (auto rmc = io::parseRmcSentence(line)) {
      if (rmc->course_deg && rmc->speed_m_per_s > 0.1) {
        course_by_time_cs[std::lround(rmc->time_of_day_s * 100.0)] = *rmc->course_deg;
      }
    }
  }
  if (fixes.empty())
    throw FormatError(fmt::format("{}: no GGA sentence with a fix and a time", name));
  Trajectory t;
  t.source = name;
  // NMEA times are times of day (UTC): a log that runs past midnight (an evening survey in the
  // Americas) starts again at 0. A time more than 12 hours before the previous one is the next
  // day's.
  constexpr double kDay_s = 86400.0;
  double day_offset_s = 0.0;
  std::optional<double> previous_s;
  std::vector<std::optional<Eigen::Quaterniond>> from_course;  // RMC's course at the fix's time
  for (const io::GgaFix& gga : fixes) {
    TrajectorySample s;
    const double time_of_day_s = *gga.fix.time_of_day_s;
    if (previous_s && time_of_day_s + day_offset_s < *previous_s - 0.5 * kDay_s)
      day_offset_s += kDay_s;
    s.time_s = time_of_day_s + day_offset_s;
    previous_s = s.time_s;
    const Geodetic g{gga.fix.latitude_deg, gga.fix.longitude_deg,
                     gga.fix.height_m + gga.geoid_separation_m};
    try {
      s.position_P = crs.toProjected(g);
    } catch (const ConfigError& e) {
      throw FormatError(fmt::format("{}: {}", name, e.what()));
    }
    const auto c = course_by_time_cs.find(std::lround(time_of_day_s * 100.0));
    from_course.push_back(c != course_by_time_cs.end()
                              ? std::optional(attitudeFromHeading(crs, g, c->second))
                              : std::nullopt);
    t.samples.push_back(s);
  }
  // The track's heading, kept where RMC gave no course for a fix (standing still, or not logged
  // with it).
  attitudesFromTrack(t.samples);
  for (std::size_t i = 0; i < t.samples.size(); ++i) {
    if (!from_course[i]) continue;
    t.samples[i].q_P_B = *from_course[i];
    t.has_attitude = true;
  }
  return t;
}

Trajectory trajectoryFromGnss(const Radargram& line, const ProjectedCrs& crs,
                              const std::string& what) {
  if (line.gnss().empty())
    throw FormatError(fmt::format("{}: the line carries no GNSS fixes", what));
  Trajectory t;
  t.source = what;
  for (std::size_t i = 0; i < line.gnss().size(); ++i) {
    const GnssFix& f = line.gnss()[i];
    TrajectorySample s;
    s.trace = static_cast<double>(i);
    try {
      s.position_P = crs.toProjected({f.latitude_deg, f.longitude_deg, f.height_m});
    } catch (const ConfigError& e) {
      throw FormatError(fmt::format("{}: trace {}: {}", what, i, e.what()));
    }
    t.samples.push_back(s);
  }
  attitudesFromTrack(t.samples);
  return t;
}

Trajectory trajectoryFromProjectedPositions(const Radargram& line, const std::string& what) {
  if (line.positions().empty())
    throw FormatError(fmt::format("{}: the line has no trace positions", what));
  Trajectory t;
  t.source = what;
  for (std::size_t i = 0; i < line.positions().size(); ++i) {
    const TracePosition& p = line.positions()[i];
    TrajectorySample s;
    s.trace = static_cast<double>(i);
    s.position_P = 0.5 * (p.tx_m + p.rx_m);
    t.samples.push_back(s);
  }
  attitudesFromTrack(t.samples);
  return t;
}

Trajectory readTrajectory(const std::filesystem::path& path, const ProjectedCrs& crs) {
  const std::string ext = text::toLower(path.extension().string());
  if (ext == ".csv") return readTrajectoryCsv(path, crs);
  if (ext == ".nmea" || ext == ".gps" || ext == ".dzg" || ext == ".txt") {
    return readTrajectoryNmea(path, crs);
  }
  throw ConfigError(
      fmt::format("{}: unknown trajectory format '{}' (expected .csv or NMEA .nmea/.gps/.dzg/.txt)",
                  path.string(), ext));
}

std::optional<Geodetic> firstGeodeticPosition(const std::filesystem::path& path) {
  const std::string ext = text::toLower(path.extension().string());
  std::istringstream in(readWholeFile(path));
  if (ext == ".csv") {
    std::string header_line, first;
    if (!std::getline(in, header_line) || !std::getline(in, first))
      throw FormatError(fmt::format("{}: holds no positions (no data row)", path.string()));
    std::map<std::string, std::size_t> col;
    const auto header = text::splitCsv(header_line);
    for (std::size_t i = 0; i < header.size(); ++i) col[text::toLower(header[i])] = i;
    const auto f = text::splitCsv(first);
    if (!col.count("latitude_deg") || !col.count("longitude_deg") || f.size() < header.size()) {
      return std::nullopt;
    }
    const std::string where = path.string() + ":2";
    return Geodetic{csv::numberField(f[col["latitude_deg"]], where, "latitude_deg"),
                    csv::numberField(f[col["longitude_deg"]], where, "longitude_deg"), 0.0};
  }
  for (std::string line; std::getline(in, line);) {
    if (auto fix = io::parseGga(line)) return Geodetic{fix->latitude_deg, fix->longitude_deg, 0.0};
  }
  throw FormatError(fmt::format("{}: no GGA sentence (no position fix)", path.string()));
}

}  // namespace gprmap::survey
