#pragma once
// NMEA 0183 sentences as GPR systems store them beside their lines (GSSI DZG, pulseEKKO GPS),
// private to io: each fix is tied to the trace it was recorded at.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "gprmap/core/radargram.h"
#include "gprmap/io/nmea.h"

namespace gprmap::io::detail {

/// The comma-separated fields of a sentence (an empty last field kept).
std::vector<std::string> splitFields(const std::string& s);
/// Whether the sentence's *hh checksum (if any) matches; `body` gets the text between $ and *.
bool checksumOk(const std::string& sentence, std::string& body);
/// ddmm.mmmm (or dddmm.mmmm) with its hemisphere letter as signed degrees.
std::optional<double> degrees(const std::string& value, const std::string& hemisphere);

/// A fix recorded at a (fractional) trace index, 0-based.
struct TracedFix {
  double trace = 0.0;
  GnssFix fix;
};

/// Fixes of a trace-marked NMEA log: lines naming the trace ("Trace #12 ..." of pulseEKKO,
/// "$GSSIS,12,..." of GSSI) each followed by the GGA sentence recorded there. Lines that are not
/// understood are skipped; `name` is used in messages.
std::vector<TracedFix> parseTracedNmea(const std::string& text, const std::string& name);

/// One fix per trace, linearly interpolated between the marked traces and held constant beyond
/// the first and last; empty when there are no fixes.
std::vector<GnssFix> fixesPerTrace(const std::vector<TracedFix>& fixes, std::size_t traces);

}  // namespace gprmap::io::detail
