#pragma once
// One reader per format, behind io::readGprFile (gpr_file.cpp). Private to the io module.

#include <filesystem>

#include "gprmap/io/gpr_file.h"

namespace gprmap::io::detail {

GprFile readDzt(const std::filesystem::path& path);
GprFile readDt1(const std::filesystem::path& path);
GprFile readMala(const std::filesystem::path& path, GprFormat format);
GprFile readSegy(const std::filesystem::path& path);
void writeSegy(const Radargram& radargram, const std::filesystem::path& path);

/// "KEY = VALUE" (HD) or "KEY:VALUE" (RAD) text headers: keys upper-cased and trimmed.
class KeyValueText {
 public:
  KeyValueText(const std::string& text, char separator, std::string name);
  bool has(const std::string& key) const;
  const std::string& text(const std::string& key) const;
  /// The value as a number; FormatError naming the file and key if missing or not a number.
  double number(const std::string& key) const;
  std::optional<double> optionalNumber(const std::string& key) const;
  const std::string& name() const { return name_; }

 private:
  std::vector<std::pair<std::string, std::string>> entries_;
  std::string name_;
};

/// Tx and Rx of traces at the given distances along the line (x axis of the line's own frame),
/// the Tx `separation_m` / 2 behind and the Rx as far ahead.
std::vector<TracePosition> positionsAlongLine(const std::vector<double>& distances_m,
                                              double separation_m);

/// Companion file beside `path` with the same stem and one of the extensions (tried in both
/// cases), or an empty path.
std::filesystem::path companion(const std::filesystem::path& path,
                                std::initializer_list<const char*> extensions);

}  // namespace gprmap::io::detail
