#pragma once
/// \file
/// gprMax HDF5 output files (`.out`): the single-run layout written for one model run and the
/// merged layout that gprMax's `outputfiles_merge` makes of a B-scan. gprmap's simulator writes
/// the same layout, so gprMax's own tools and gprmap read the same files.
///
/// Layout (gprMax 3.1): root attributes `gprMax` (version string), `Title`, `Iterations`, `dt`
/// [s], `dx_dy_dz` [m], `nx_ny_nz`, `nrx`, `nsrc`, `srcsteps`, `rxsteps` (cells); groups
/// `/srcs/srcN` (attributes `Type`, `Position` [m]) and `/rxs/rxN` (attributes `Name`, `Position`
/// [m]) holding float32 datasets per field component: shape (Iterations,) for a single run,
/// (Iterations, traces) when merged. gprmap adds `/srcs/srcN/Positions` and `/rxs/rxN/Positions`
/// of shape (traces, 3) [m] so that every trace keeps its Tx and Rx positions.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "gprmap/core/radargram.h"

namespace gprmap::io {

/// One receiver and its recorded field components.
struct GprMaxReceiver {
  std::string name;                                      ///< e.g. "Rx(105,112,0)"
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  ///< position of the first trace
  std::vector<Eigen::Vector3d> positions_m;  ///< per trace; empty when the file has none
  /// Component name ("Ez", "Hx", ...) -> samples, row-major (iteration, trace).
  std::map<std::string, std::vector<float>> components;
};

/// One source.
struct GprMaxSource {
  std::string type;                                      ///< e.g. "HertzianDipole"
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  ///< position of the first trace
  std::vector<Eigen::Vector3d> positions_m;  ///< per trace; empty when the file has none
};

/// The content of a gprMax output file.
struct GprMaxOutput {
  std::string gprmax_version = "3.1.7";  ///< value of the `gprMax` attribute
  std::string writer;  ///< extra root attribute `Writer` ("gprmap X.Y.Z"); empty in gprMax's files
  std::string title;
  /// Extra root attribute `PulseDeparture` [s], the pulse's departure on the time axis: written by
  /// gprmap's fast mode (no direct wave); absent in gprMax's files.
  std::optional<double> pulse_departure_s;
  std::int64_t iterations = 0;
  std::int64_t traces = 1;  ///< 1 for a single run, N for a merged B-scan
  bool merged = false;      ///< (Iterations, traces) datasets rather than (Iterations,)
  double dt_s = 0.0;
  std::optional<std::array<double, 3>> dx_dy_dz_m;
  std::optional<std::array<std::int64_t, 3>> nx_ny_nz;
  std::array<std::int64_t, 3> srcsteps{0, 0, 0};  ///< cells per trace
  std::array<std::int64_t, 3> rxsteps{0, 0, 0};   ///< cells per trace
  std::vector<GprMaxSource> srcs;
  std::vector<GprMaxReceiver> rxs;
};

/// Reads a single-run or merged gprMax output file (also the older layout of gprMax 3.0). Throws
/// IoError when the file cannot be opened and FormatError (naming the file and the missing or
/// malformed item) when it is not gprMax HDF5. libhdf5 1.10 can crash on corrupted files (found by
/// fuzzing), so the library reads in a forked child process and a crash there becomes a
/// FormatError here.
GprMaxOutput readGprMaxOutput(const std::filesystem::path& path);

/// Writes `output` atomically: the single-run layout when `merged` is false (requires traces == 1),
/// else the merged layout. Throws IoError or ConfigError (inconsistent sizes); on error no file is
/// left at `path`.
void writeGprMaxOutput(const GprMaxOutput& output, const std::filesystem::path& path);

/// One receiver component as a Radargram (samples = iterations, one trace per run), with dt, trace
/// positions (when the file has them) and provenance. Throws FormatError if the receiver or the
/// component does not exist.
Radargram toRadargram(const GprMaxOutput& output, const std::string& source_path,
                      const std::string& component = "Ez", std::size_t receiver = 0);

}  // namespace gprmap::io
