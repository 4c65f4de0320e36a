#pragma once
/// \file
/// Reader of gprMax's input language, for the subset gprmap simulates: `#title`, `#domain`,
/// `#dx_dy_dz`, `#time_window`, `#material`, `#waveform`, `#hertzian_dipole` (z), `#rx`,
/// `#src_steps`, `#rx_steps`, `#box`, `#cylinder`, `#pml_cells`. As in gprMax, a line that does
/// not start with '#' is a comment. Any other command, or a malformed one, is refused with a
/// FormatError "FILE:LINE: why". Semantic checks that need the grid (positions inside the domain,
/// materials defined, time window long enough) are made by `FdtdModel`.

#include <filesystem>
#include <string>

#include "gprmap/sim/model_spec.h"

namespace gprmap::sim {

/// Parses the file at `path`. Throws IoError (missing/unreadable) or FormatError.
ModelSpec parseGprMaxInput(const std::filesystem::path& path);

/// Parses input text; `name` is used in error messages in place of a file name.
ModelSpec parseGprMaxInputText(const std::string& text, const std::string& name);

}  // namespace gprmap::sim
