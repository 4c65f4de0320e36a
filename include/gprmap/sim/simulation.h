#pragma once
/// \file
/// Running a model: the traces of a B-scan are independent runs, spread over threads with one
/// FdtdSolver (one grid) per thread, and the result in gprMax's output layout.

#include <cstddef>
#include <vector>

#include "gprmap/core/progress.h"
#include "gprmap/io/gprmax_output.h"
#include "gprmap/sim/fdtd_model.h"
#include "gprmap/sim/fdtd_solver.h"

namespace gprmap::sim {

struct SimulationOptions {
  /// Worker threads; 0 = one per hardware thread. Never more than the number of traces.
  int threads = 0;
  void validate() const;
};

struct SimulationResult {
  /// records[trace][receiver]
  std::vector<std::vector<ReceiverRecord>> records;
  int threads_used = 0;
  double wall_s = 0.0;
  /// Cell updates done: traces * iterations * nx * ny.
  double cell_updates = 0.0;
  /// Memory of the shared model tables plus every solver's fields [bytes].
  std::size_t grid_bytes = 0;
};

/// Runs every trace of `model`. `progress`, if given, counts iterations (its total should be
/// traces * iterations) and may cancel the run (CancelledError). Any worker's error is rethrown
/// after all workers stopped.
SimulationResult simulate(const FdtdModel& model, const SimulationOptions& options = {},
                          Progress* progress = nullptr);

/// The result in gprMax's layout: single-run for one trace, merged (Iterations, traces) otherwise,
/// with per-trace source and receiver positions.
io::GprMaxOutput toGprMaxOutput(const FdtdModel& model, const SimulationResult& result);

}  // namespace gprmap::sim
