#pragma once
// The length fields of a tile's OpenVDB file, checked before OpenVDB reads them. OpenVDB sizes a
// string or a metadata value by the length the file states and allocates it before reading, so
// one damaged byte can ask for gigabytes. Private to tiles.

#include <string>

namespace gprmap::tiles::detail {

/// Walks the file's header, its metadata, every grid descriptor and every grid's metadata and
/// transform type, and throws FormatError ("NAME: unreadable tile: ...") where a length or an
/// offset runs past the end of the file, a fixed-size metadata value states another size than its
/// type's, a delayed-load value's counts disagree with its size, or the file is not an OpenVDB
/// file of the versions gprmap writes (222 to 224, with grid offsets). The trees themselves (their
/// node masks and compressed buffers) are OpenVDB's to check.
void requireVdbLayout(const std::string& name, const std::string& bytes);

}  // namespace gprmap::tiles::detail
