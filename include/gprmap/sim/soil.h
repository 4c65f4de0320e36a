#pragma once
/// \file
/// The six soil presets of the method's evaluation, named the same everywhere (files and CLI),
/// with relative permittivity and conductivity from published values.
///
/// The paper lists "sand 3 / 0.02, clay 10 / 0.3, loamy 20 / 0.5" without units. gprmap keeps
/// its permittivities where they fit the literature and takes conductivities (S/m) from the
/// ranges of Davis & Annan (1989, Geophys. Prosp. 37, Table 1) and Daniels (2004, Ground
/// Penetrating Radar, 2nd ed., Table 4.1):
///
/// | preset          | eps_r | sigma [S/m] | literature range (eps_r; sigma)            |
/// |-----------------|-------|-------------|--------------------------------------------|
/// | dry_sand        | 3     | 0.0001      | 3-5; 1e-5 - 1e-3 (paper's eps_r)           |
/// | wet_sand        | 20    | 0.001       | 20-30; 1e-4 - 1e-3 (saturated sand)        |
/// | dry_clay        | 10    | 0.01        | 5-10 (paper's eps_r); 2e-3 - 0.05          |
/// | wet_clay        | 25    | 0.1         | 15-40; 0.05 - 1                            |
/// | loamy_sand      | 8     | 0.005       | sandy loam, moist: 5-12; 1e-3 - 0.01       |
/// | wet_loamy_sand  | 20    | 0.02        | saturated loam: 15-25 (paper's eps_r 20); 0.01-0.05 |
///
/// Read as mS/m the paper's conductivities fall short of these ranges for clay and loam, and as
/// S/m they exceed them for sand, hence the table rather than the paper's numbers.

#include <string>
#include <string_view>
#include <vector>

namespace gprmap::sim {

struct SoilPreset {
  std::string name;
  double eps_r = 1.0;
  double sigma_S_per_m = 0.0;
  std::string description;
};

/// The six presets, in the order of the table above.
const std::vector<SoilPreset>& soilPresets();
/// The preset called `name`; throws ConfigError listing the valid names otherwise.
const SoilPreset& soilPreset(std::string_view name);

}  // namespace gprmap::sim
