#pragma once
/// \file
/// A minimal parallel loop over independent items (threads started per call; for work of at
/// least milliseconds). The first exception thrown by any item is rethrown after all threads
/// stopped taking items.

#include <functional>

namespace gprmap {

/// Calls `body(i)` for every i in [0, count) on up to `threads` threads (0 = one per hardware
/// thread), items handed out dynamically.
void parallelFor(int count, int threads, const std::function<void(int)>& body);

}  // namespace gprmap
