#pragma once
/// \file
/// How visible a labelled hyperbola is in its B-scan: the largest gained envelope (row RMS units,
/// bscan_prep.h) within two traces and half a period of its labelled apex. A label below the
/// clutter (masked by a stronger reflection, or too weak in a lossy soil) is "faint": training can
/// leave it out of the targets, and `eval detect --min-label-contrast` out of the score.

#include "gprmap/detect/bscan_prep.h"
#include "gprmap/detect/labelled_lines.h"

namespace gprmap::detect {

double labelContrast(const PreparedBscan& bscan, const HyperbolaLabel& label);

}  // namespace gprmap::detect
