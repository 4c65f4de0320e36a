#include "gprmap/sim/soil.h"

#include <fmt/format.h>

#include "gprmap/core/error.h"

namespace gprmap::sim {

const std::vector<SoilPreset>& soilPresets() {
  static const std::vector<SoilPreset> presets = {
      {"dry_sand", 3.0, 1e-4, "dry sand"},
      {"wet_sand", 20.0, 1e-3, "water-saturated sand"},
      {"dry_clay", 10.0, 0.01, "dry clay"},
      {"wet_clay", 25.0, 0.1, "wet clay"},
      {"loamy_sand", 8.0, 0.005, "moist loamy sand"},
      {"wet_loamy_sand", 20.0, 0.02, "water-saturated loamy sand"},
  };
  return presets;
}

const SoilPreset& soilPreset(std::string_view name) {
  std::string known;
  for (const SoilPreset& p : soilPresets()) {
    if (p.name == name) return p;
    known += (known.empty() ? "" : ", ") + p.name;
  }
  throw ConfigError(fmt::format("unknown soil '{}' (known: {})", name, known));
}

}  // namespace gprmap::sim
