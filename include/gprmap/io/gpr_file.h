#pragma once
/// \file
/// Reading any supported GPR line file into Radargrams, and writing the open formats.
///
/// Formats in: GSSI DZT (+ DZG), Sensors & Software DT1 + HD (+ GPS, or a GPS.xyz track beside a
/// folder's only DT1), MALA RD3/RD7 + RAD (+ COR),
/// SEG-Y (rev 1), gprMax HDF5 output. Formats out: gprMax HDF5 and SEG-Y. Every reader fills the
/// same Radargram: float32 samples (unsigned formats centred by subtracting 2^(bits-1), nothing
/// else scaled), dt, time zero, trace positions or distances when the file knows them, antenna
/// frequency and separation, per-trace GNSS when present, and provenance.

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "gprmap/core/radargram.h"

namespace gprmap::io {

enum class GprFormat { kGprMax, kDzt, kDt1, kRd3, kRd7, kSegy };

/// "gprMax HDF5", "DZT", "DT1", "RD3", "RD7", "SEG-Y".
std::string_view formatName(GprFormat format);

/// The format of `path`, from its extension (case-insensitive: .out .h5 .hdf5 .dzt .dt1 .rd3
/// .rd7 .sgy .segy). Throws FormatError for anything else.
GprFormat formatFromExtension(const std::filesystem::path& path);

/// Header facts of a GPR file, as `gprmap info` prints them.
struct GprFileInfo {
  GprFormat format = GprFormat::kGprMax;
  std::size_t samples = 0;
  std::size_t traces = 0;
  std::size_t channels = 1;
  int bits = 32;                ///< bits per stored sample
  double time_window_ns = 0.0;  ///< samples * dt
  double dt_ns = 0.0;
  std::optional<double> frequency_mhz;  ///< antenna centre frequency
  std::optional<double> trace_spacing_m;
  std::optional<double> scans_per_second;  ///< time-triggered recording rate, when stated
  /// The soil's relative permittivity as the header states it (GSSI's rhf_epsr): the operator's
  /// setting for the depth scale, not a measurement; detect warns when its fit disagrees.
  std::optional<double> relative_permittivity;
  bool has_gnss = false;
  /// The file that gave the traces projected positions (easting, northing, height: a DT1's
  /// GPS.xyz), empty if none. It does not state its CRS: whoever places the line must know it.
  std::filesystem::path projected_track;
  /// Why a GPS.xyz beside the line was not used (its file and the problem: a malformed row, too
  /// few rows), empty if there was none or it was used; reading the line does not fail on it.
  std::string projected_track_problem;
  std::string antenna;     ///< antenna name as the file gives it
  std::string instrument;  ///< recording system, when stated
  /// Bytes after the last whole trace (a recording cut short), left out of the data.
  std::size_t trailing_bytes = 0;
};

/// A file's content: its header facts and one Radargram per channel.
struct GprFile {
  GprFileInfo info;
  std::vector<Radargram> channels;
};

/// Reads `path` (format from its extension, companions found beside it). Throws IoError when a
/// file is missing or unreadable and FormatError (naming the file and the problem) when content
/// is malformed, truncated or claims more data than it holds.
GprFile readGprFile(const std::filesystem::path& path);

/// Writes one radargram as gprMax HDF5 (merged layout when it has several traces, /rxs/rx1/Ez) or
/// SEG-Y, chosen by `format`; atomically. Throws ConfigError for other formats.
void writeGprFile(const Radargram& radargram, const std::filesystem::path& path, GprFormat format);

}  // namespace gprmap::io
