// The project CRS, trajectories, poses and sparse points against known answers: GeographicLib's
// GeoConvert for the projection, hand-built trajectories for interpolation and attitude.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>

#include "../support/temp_folder.h"
#include "gprmap/core/crs.h"
#include "gprmap/core/error.h"
#include "gprmap/survey/poses.h"
#include "gprmap/survey/sparse_cloud.h"
#include "gprmap/survey/trajectory.h"

namespace gprmap::survey {
namespace {

// `echo "52.0116 4.3571" | GeoConvert -u -p 4` and `GeoConvert -c` (GeographicLib's tools).
constexpr double kDelftEasting_m = 593139.4689, kDelftNorthing_m = 5763197.8189;
constexpr double kDelftConvergence_deg = 1.06965488645;
constexpr double kProjectionTolerance_m = 1e-4;  // GeoConvert prints 0.1 mm
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

void writeText(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

TEST(Crs, EpsgCodesAndZones) {
  EXPECT_EQ(ProjectedCrs::fromEpsg("EPSG:32631").utmZone(), 31);
  EXPECT_TRUE(ProjectedCrs::fromEpsg("32631").north());
  EXPECT_FALSE(ProjectedCrs::fromEpsg("EPSG:32733").north());
  EXPECT_EQ(ProjectedCrs::utmFor({52.0116, 4.3571, 0}).name(), "EPSG:32631");
  EXPECT_EQ(ProjectedCrs::utmFor({-33.9, 18.4, 0}).name(), "EPSG:32734");
  EXPECT_EQ(ProjectedCrs::utmFor({60.0, 5.5, 0}).name(), "EPSG:32632");  // Norway's exception
  EXPECT_THROW(ProjectedCrs::fromEpsg("EPSG:4326"), ConfigError);
  EXPECT_THROW(ProjectedCrs::fromEpsg("EPSG:32661"), ConfigError);
  EXPECT_THROW(ProjectedCrs::fromEpsg("utm"), ConfigError);
}

TEST(Crs, ProjectionMatchesGeoConvert) {
  const ProjectedCrs crs(31, true);
  const Eigen::Vector3d p = crs.toProjected({52.0116, 4.3571, 45.0});
  EXPECT_NEAR(p.x(), kDelftEasting_m, kProjectionTolerance_m);
  EXPECT_NEAR(p.y(), kDelftNorthing_m, kProjectionTolerance_m);
  EXPECT_DOUBLE_EQ(p.z(), 45.0);
  EXPECT_NEAR(crs.convergence_deg({52.0116, 4.3571, 0}), kDelftConvergence_deg, 1e-8);
  const Geodetic back = crs.toGeodetic(p);
  EXPECT_NEAR(back.latitude_deg, 52.0116, 1e-10);
  EXPECT_NEAR(back.longitude_deg, 4.3571, 1e-10);
  // Far outside the forced zone is refused rather than silently distorted.
  EXPECT_THROW(crs.toProjected({52.0, 20.0, 0}), ConfigError);
}

// `echo "0.5 3" | GeoConvert -u -p 4`: 31n 500000.0000 55265.0371 (and 31s 9944734.9629 for
// -0.5); `echo "52 8.95" | GeoConvert -u -z 31 -p 4`: 908292.5870 5777770.5738.
constexpr double kHalfDegreeNorthing_m = 55265.0371;
constexpr double kFalseNorthingSouth_m = 10'000'000.0;

TEST(Crs, PositionsAcrossTheEquatorStayOnTheStoresGrid) {
  const ProjectedCrs north(31, true), south(31, false);
  // A north store keeps a southern position on its own grid: a negative northing.
  const Eigen::Vector3d s_in_n = north.toProjected({-0.5, 3.0, 0});
  EXPECT_NEAR(s_in_n.y(), -kHalfDegreeNorthing_m, kProjectionTolerance_m);
  EXPECT_NEAR(north.toGeodetic(s_in_n).latitude_deg, -0.5, 1e-10);
  // A south store keeps a northern position beyond its false northing.
  const Eigen::Vector3d n_in_s = south.toProjected({0.5, 3.0, 0});
  EXPECT_NEAR(n_in_s.y(), kFalseNorthingSouth_m + kHalfDegreeNorthing_m, kProjectionTolerance_m);
  EXPECT_NEAR(south.toGeodetic(n_in_s).latitude_deg, 0.5, 1e-10);
  // Two points 0.2 m apart on either side of the equator are 0.2 m apart in either store.
  for (const ProjectedCrs& crs : {north, south}) {
    const Eigen::Vector3d a = crs.toProjected({0.0000009, 3.0, 0});
    const Eigen::Vector3d b = crs.toProjected({-0.0000009, 3.0, 0});
    EXPECT_NEAR((a - b).norm(), 0.199, 0.002) << crs.name();
  }
  // Up to 3 degrees beyond the zone's edge, in either hemisphere alike (not MGRS's limits).
  const Eigen::Vector3d far = north.toProjected({52.0, 8.95, 0});
  EXPECT_NEAR(far.x(), 908292.5870, kProjectionTolerance_m);
  EXPECT_NEAR(far.y(), 5777770.5738, kProjectionTolerance_m);
  EXPECT_NEAR(south.toProjected({-52.0, 8.95, 0}).x(), 908292.5870, kProjectionTolerance_m);
  // Near the equator too (where UTM's easting limits of 1000 km allow only 1.5 degrees):
  // `echo "0.5 8.9" | TransverseMercatorProj -k 0.9996 -l 3`: 657668.4552 55561.3295.
  const Eigen::Vector3d equatorial = north.toProjected({0.5, 8.9, 0});
  EXPECT_NEAR(equatorial.x(), 500000.0 + 657668.4552, kProjectionTolerance_m);
  EXPECT_NEAR(equatorial.y(), 55561.3295, kProjectionTolerance_m);
  EXPECT_NEAR(north.toGeodetic(equatorial).longitude_deg, 8.9, 1e-10);
  EXPECT_THROW(north.toGeodetic({5e9, 0.0, 0.0}), ConfigError);
}

TEST(Trajectory, HeadingFollowsConvergence) {
  // A cart heading true east, east of zone 31's central meridian: in grid terms it heads
  // convergence degrees north of grid east, as the track along the parallel shows.
  const ProjectedCrs crs(31, true);
  const Geodetic here{52.0116, 4.3571, 0};
  const Eigen::Vector3d forward = attitudeFromHeading(crs, here, 90.0) * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(std::atan2(forward.y(), forward.x()) / kDegToRad, kDelftConvergence_deg, 1e-9);
  const Eigen::Vector3d a = crs.toProjected({52.0116, 4.3570, 0});
  const Eigen::Vector3d b = crs.toProjected({52.0116, 4.3572, 0});
  EXPECT_NEAR(std::atan2(b.y() - a.y(), b.x() - a.x()) / kDegToRad, kDelftConvergence_deg, 1e-3);
  // Pitch up lifts the nose; roll right lowers the right (-y) side.
  const Eigen::Quaterniond q = attitudeFromHeading(crs, here, 90.0, 10.0, 0.0);
  EXPECT_GT((q * Eigen::Vector3d::UnitX()).z(), 0.17);
  const Eigen::Quaterniond r = attitudeFromHeading(crs, here, 90.0, 0.0, 10.0);
  EXPECT_GT((r * Eigen::Vector3d::UnitY()).z(), 0.17);
}

TEST(Trajectory, CsvOfSimulateWithPosesAndLeverArm) {
  const auto dir = gprmap::testing::freshTempFolder("traj");
  const auto path = dir / "line.csv";
  writeText(path,
            "trace,time_s,x_m,y_m,z_m,latitude_deg,longitude_deg,height_m,heading_deg\n"
            "0,0.0,0,0,0,52.0116,4.3571,45.0,90\n"
            "10,1.0,0,0,0,52.0116,4.3572,45.2,90\n");
  const ProjectedCrs crs(31, true);
  const Trajectory t = readTrajectoryCsv(path, crs);
  ASSERT_EQ(t.samples.size(), 2u);
  EXPECT_TRUE(t.has_attitude);
  PoseOptions o;
  o.lever_arm_B_m = {0.0, 0.0, -1.0};  // GPR antennas 1 m below the GNSS antenna
  const auto poses = posesPerTrace(t, 11, o, "line");
  ASSERT_EQ(poses.size(), 11u);
  const Eigen::Vector3d a = crs.toProjected({52.0116, 4.3571, 45.0});
  const Eigen::Vector3d b = crs.toProjected({52.0116, 4.3572, 45.2});
  const Eigen::Vector3d mid = 0.5 * (a + b) + Eigen::Vector3d(0, 0, -1.0);
  EXPECT_NEAR((poses[5].position_P - mid).norm(), 0.0, 1e-6);
  // A point 0.5 m below the antennas, formula (x, y, z) = R (0, 0, -d) + P.
  detect::Detection d;
  d.apex_trace = 5.0;
  d.depth_m = 0.48;
  d.candidate.score = 0.9;
  const auto pts = pointsFromDetections({d}, poses, 3, 0.02);
  ASSERT_EQ(pts.size(), 1u);
  EXPECT_NEAR((pts[0].position_P - (mid + Eigen::Vector3d(0, 0, -0.5))).norm(), 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(pts[0].depth_m, 0.48);
  EXPECT_EQ(pts[0].line, 3);
}

TEST(Trajectory, BadTrajectoriesAreClearErrors) {
  const auto dir = gprmap::testing::freshTempFolder("traj_bad");
  const ProjectedCrs crs(31, true);
  const auto shorter = dir / "short.csv";
  writeText(shorter,
            "trace,easting_m,northing_m,height_m\n0,593139,5763197,45\n5,593140,5763197,45\n");
  const Trajectory t = readTrajectoryCsv(shorter, crs);
  try {
    posesPerTrace(t, 20, {}, "line_000.out");
    FAIL() << "no error";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("shorter than the line"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("line_000.out"), std::string::npos);
  }
  const auto disorder = dir / "disorder.csv";
  writeText(disorder,
            "time_s,easting_m,northing_m,height_m\n0,593139,5763197,45\n2,593140,5763197,45\n"
            "1,593141,5763197,45\n");
  PoseOptions by_time;
  by_time.trace_interval_s = 0.1;
  EXPECT_THROW(posesPerTrace(readTrajectoryCsv(disorder, crs), 10, by_time, "l"), FormatError);
  EXPECT_THROW(posesPerTrace(readTrajectoryCsv(disorder, crs), 10, {}, "l"), FormatError);
  const auto no_position = dir / "nopos.csv";
  writeText(no_position, "trace,a,b\n0,1,2\n");
  EXPECT_THROW(readTrajectoryCsv(no_position, crs), FormatError);
  const auto bad_number = dir / "badnum.csv";
  writeText(bad_number, "trace,easting_m,northing_m,height_m\n0,59x,5763197,45\n");
  try {
    readTrajectoryCsv(bad_number, crs);
    FAIL() << "no error";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("badnum.csv:2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(readTrajectoryCsv(dir / "missing.csv", crs), IoError);
}

TEST(Trajectory, NmeaGgaAndRmc) {
  const auto dir = gprmap::testing::freshTempFolder("nmea");
  const auto path = dir / "line.nmea";
  // Two fixes one second apart; altitude 2.0 m above MSL with a geoid separation of 43.0 m.
  writeText(path,
            "$GPGGA,120000.00,5200.6960,N,00421.4260,E,4,12,0.8,2.0,M,43.0,M,,*6D\n"
            "$GPRMC,120000.00,A,5200.6960,N,00421.4260,E,1.94,90.0,141226,,,A*53\n"
            "garbage line\n"
            "$GPGGA,120001.00,5200.6960,N,00421.4270,E,4,12,0.8,2.0,M,43.0,M,,*6D\n");
  const ProjectedCrs crs(31, true);
  const Trajectory t = readTrajectoryNmea(path, crs);
  ASSERT_EQ(t.samples.size(), 2u);
  EXPECT_DOUBLE_EQ(*t.samples[0].time_s, 43200.0);
  EXPECT_NEAR(t.samples[0].position_P.z(), 45.0, 1e-9);  // ellipsoidal = MSL + separation
  const Eigen::Vector3d expected = crs.toProjected({52.0116, 4.3571, 45.0});
  EXPECT_NEAR((t.samples[0].position_P - expected).norm(), 0.0, 1e-3);
  EXPECT_NEAR(t.samples[1].position_P.x() - t.samples[0].position_P.x(), 1.14, 0.02);
  // The first fix's course is RMC's (90 deg from true north, in the grid minus the convergence).
  EXPECT_TRUE(t.has_attitude);
  EXPECT_LT(
      t.samples[0].q_P_B.angularDistance(attitudeFromHeading(crs, {52.0116, 4.3571, 45.0}, 90.0)),
      1e-9);
  PoseOptions o;
  o.trace_interval_s = 0.1;
  EXPECT_EQ(posesPerTrace(t, 11, o, "l").size(), 11u);
  EXPECT_THROW(posesPerTrace(t, 12, o, "l"), FormatError);  // 1.1 s of traces, 1.0 s of fixes
}

TEST(Trajectory, NmeaPastMidnightRunsOn) {
  // An evening survey in the Americas crosses midnight UTC: times of day 23:59:59, 00:00:00,
  // 00:00:01 are one second apart each, and the course of 00:00:00 still belongs to its fix.
  const auto dir = gprmap::testing::freshTempFolder("nmea_midnight");
  const auto path = dir / "line.nmea";
  writeText(path,
            "$GPGGA,235959.00,5200.6960,N,00421.4260,E,4,12,0.8,2.0,M,43.0,M,,\n"
            "$GPGGA,000000.00,5200.6960,N,00421.4265,E,4,12,0.8,2.0,M,43.0,M,,\n"
            "$GPRMC,000000.00,A,5200.6960,N,00421.4265,E,1.94,80.0,151226,,,A\n"
            "$GPGGA,000001.00,5200.6960,N,00421.4270,E,4,12,0.8,2.0,M,43.0,M,,\n");
  const ProjectedCrs crs(31, true);
  const Trajectory t = readTrajectoryNmea(path, crs);
  ASSERT_EQ(t.samples.size(), 3u);
  EXPECT_DOUBLE_EQ(*t.samples[0].time_s, 86399.0);
  EXPECT_DOUBLE_EQ(*t.samples[1].time_s, 86400.0);
  EXPECT_DOUBLE_EQ(*t.samples[2].time_s, 86401.0);
  EXPECT_TRUE(t.has_attitude);
  // The middle fix takes RMC's course (80 deg from true north, turned into the grid by the
  // meridian convergence); the other two, without a course, the track's heading: due east along
  // the parallel, i.e. grid azimuth 90 deg minus the convergence, 10 deg away from the course.
  const Geodetic middle{52.0116, 4.357108333, 45.0};
  EXPECT_LT(t.samples[1].q_P_B.angularDistance(attitudeFromHeading(crs, middle, 80.0)), 1e-9);
  for (const std::size_t i : {0u, 2u}) {
    const Eigen::Vector3d forward = t.samples[i].q_P_B * Eigen::Vector3d::UnitX();
    const double grid_azimuth_deg = std::atan2(forward.x(), forward.y()) * 180.0 / M_PI;
    EXPECT_NEAR(grid_azimuth_deg, 90.0 - crs.convergence_deg(middle), 0.05) << i;
  }
  PoseOptions o;
  o.trace_interval_s = 0.1;
  EXPECT_EQ(posesPerTrace(t, 21, o, "l").size(), 21u);  // 2 s of traces over 2 s of fixes
}

TEST(SparseCloud, PlyAndPcdFiles) {
  const auto dir = gprmap::testing::freshTempFolder("cloud");
  SparseCloud c;
  c.crs = ProjectedCrs(31, true);
  c.survey_id = "s1";
  SparsePoint p;
  p.position_P = {593139.4689, 5763197.8189, 44.5};
  p.class_id = 1;
  p.confidence = 0.75f;
  c.points = {p, p};
  writeSparseCloud(c, dir / "s.ply");
  writeSparseCloud(c, dir / "s.pcd");
  std::ifstream ply(dir / "s.ply", std::ios::binary);
  std::string header((std::istreambuf_iterator<char>(ply)), {});
  EXPECT_NE(header.find("comment crs EPSG:32631"), std::string::npos);
  EXPECT_NE(header.find("element vertex 2"), std::string::npos);
  const std::size_t body = header.find("end_header\n") + 11;
  EXPECT_EQ(header.size() - body, 2u * (3 * 8 + 1 + 4 * 6));
  double x = 0;
  std::memcpy(&x, header.data() + body, 8);
  EXPECT_DOUBLE_EQ(x, 593139.4689);  // doubles: UTM needs more than float32
  std::ifstream pcd(dir / "s.pcd");
  std::string text((std::istreambuf_iterator<char>(pcd)), {});
  EXPECT_NE(text.find("POINTS 2"), std::string::npos);
  EXPECT_NE(text.find("593139.4689 5763197.8189 44.5000 1 0.7500"), std::string::npos);
  EXPECT_THROW(writeSparseCloud(c, dir / "s.las"), ConfigError);
}

}  // namespace
}  // namespace gprmap::survey
