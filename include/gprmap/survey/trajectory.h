#pragma once
/// \file
/// Trajectories of a GPR line: where the antennas were, trace by trace, in the project CRS.
///
/// Frames: P is the project CRS (easting, northing, ellipsoidal height; core/crs.h). B is the
/// cart's body frame: x forward (along the heading), y left, z up. `q_P_B` rotates body vectors
/// into P (grid axes: a heading from true north is turned into a grid azimuth with the meridian
/// convergence). Samples are keyed by trace index, by time, or both.
///
/// Readers (each throws IoError for a missing file and FormatError naming the file, line and
/// problem for anything malformed):
/// - CSV with a header row naming the columns: `trace` and/or `time_s`; the position as either
///   `latitude_deg,longitude_deg,height_m` (WGS84, ellipsoidal) or `easting_m,northing_m,height_m`
///   (already in the project CRS); the attitude as `heading_deg` (azimuth from true north, with
///   optional `pitch_deg`, `roll_deg`) or a quaternion `qw,qx,qy,qz` (body to a local east-north-up
///   frame). Other columns (the scene-frame `x_m,y_m,z_m` of `gprmap simulate`) are ignored. With
///   no attitude column the heading follows the track. The trajectories `gprmap simulate` writes
///   are such files.
/// - NMEA 0183 logs (GGA for position and time, RMC for course over ground where it was logged at
///   a fix's time and moving, else the track's heading; any talker), e.g. the
///   GNSS log of a GSSI line. Heights are altitude above mean sea level plus the geoid separation
///   GGA reports, i.e. ellipsoidal.
/// - The per-trace GNSS fixes a GPR file carries (io reads DZG beside DZT files), or its
///   projected trace positions (a DT1's GPS.xyz).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "gprmap/core/crs.h"
#include "gprmap/core/radargram.h"

namespace gprmap::survey {

struct TrajectorySample {
  std::optional<double> trace;   ///< 0-based trace index
  std::optional<double> time_s;  ///< seconds (of the day for NMEA), strictly increasing
  Eigen::Vector3d position_P = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_P_B = Eigen::Quaterniond::Identity();
};

struct Trajectory {
  std::string source;  ///< file it was read from, for messages
  std::vector<TrajectorySample> samples;
  /// false: every heading was derived from the track; true: at least one sample's came from the
  /// file (an NMEA log's fixes without an RMC course take the track's).
  bool has_attitude = false;
};

/// Body-to-grid rotation of a level cart heading `heading_deg` from true north at `position`,
/// pitched up by `pitch_deg` and rolled right by `roll_deg`.
Eigen::Quaterniond attitudeFromHeading(const ProjectedCrs& crs, const Geodetic& position,
                                       double heading_deg, double pitch_deg = 0.0,
                                       double roll_deg = 0.0);

Trajectory readTrajectoryCsv(const std::filesystem::path& path, const ProjectedCrs& crs);
Trajectory readTrajectoryNmea(const std::filesystem::path& path, const ProjectedCrs& crs);
/// From a line's own per-trace fixes (Radargram::gnss()); FormatError naming `what` if it has none.
Trajectory trajectoryFromGnss(const Radargram& line, const ProjectedCrs& crs,
                              const std::string& what);
/// From a line's own trace positions, taken as already in the project CRS (a DT1's GPS.xyz:
/// io::GprFileInfo::projected_track), the position of trace t the midpoint of its antennas.
/// FormatError naming `what` if the line has no positions.
Trajectory trajectoryFromProjectedPositions(const Radargram& line, const std::string& what);
/// By extension: .csv, .nmea/.gps/.dzg/.txt (NMEA). Throws ConfigError for anything else.
Trajectory readTrajectory(const std::filesystem::path& path, const ProjectedCrs& crs);

/// Where a trajectory starts (for choosing a CRS): the first sample's WGS84 position of a file
/// given in latitude/longitude, or nothing for one in projected coordinates; FormatError for a
/// file with no position at all (no data row, no GGA sentence).
std::optional<Geodetic> firstGeodeticPosition(const std::filesystem::path& path);

}  // namespace gprmap::survey
