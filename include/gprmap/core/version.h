#pragma once
/// \file
/// The library version (from CMake's project version).

namespace gprmap {

/// "MAJOR.MINOR.PATCH" of this build.
const char* versionString();

}  // namespace gprmap
