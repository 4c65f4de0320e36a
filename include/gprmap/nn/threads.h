#pragma once
/// \file
/// Thread settings of libtorch, set once and deliberately (its default takes every core and
/// oversubscribes when gprmap runs its own workers). No libtorch header here.

namespace gprmap::nn {

/// Sets libtorch's intra-op threads: `threads` > 0 exactly, 0 = all cores. Inter-op threads are
/// set to 1 on the first call (gprmap runs one graph at a time). Returns the count in effect.
int setThreads(int threads);

}  // namespace gprmap::nn
