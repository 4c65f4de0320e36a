#pragma once
/// \file
/// `FdtdSolver`: the time stepping of one 2D TMz run on an FdtdModel. One solver owns one set of
/// field and PML arrays and is reused for successive traces, so a B-scan needs one grid per
/// thread, not per trace. Not thread safe; use one solver per thread.

#include <array>
#include <vector>

#include "gprmap/core/progress.h"
#include "gprmap/sim/fdtd_model.h"

namespace gprmap::sim {

/// Fields recorded at one receiver for one trace: Ez, Hx, Hy with `iterations` samples each, the
/// value before update n at index n (gprMax's convention, so sample 0 is zero).
struct ReceiverRecord {
  std::vector<float> ez, hx, hy;
};

class FdtdSolver {
 public:
  /// Allocates the fields for `model`, which must outlive the solver.
  explicit FdtdSolver(const FdtdModel& model);

  /// Iterations between two progress reports / cancellation checks of run().
  static constexpr int kProgressChunk = 128;

  /// Runs trace `trace` (0-based) from zero fields and returns one record per receiver. Every
  /// kProgressChunk iterations (and at the end) it advances `progress` by the iterations done,
  /// and stops with CancelledError if `cancel` is set or `progress` was cancelled.
  std::vector<ReceiverRecord> run(int trace, const CancellationToken* cancel = nullptr,
                                  Progress* progress = nullptr);

  /// Bytes this solver allocated (fields and PML auxiliaries).
  std::size_t bytes() const;

  /// Read access to the fields after run(), for tests (field-array layout of FdtdModel).
  const std::vector<float>& ez() const { return ez_; }

 private:
  void reset();
  void step();
  void updateMagneticRow(int i);
  void updateElectricRow(int i);

  const FdtdModel& model_;
  float rdx_, rdy_;  ///< 1/dx, 1/dy
  std::vector<float> ez_, hx_, hy_;
  /// Per PML slab: auxiliary Phi for Ez and for the H component it corrects, laid out like the
  /// fields but only over the slab (normal index - first) * stride + tangential index.
  std::vector<std::vector<float>> phi_e_, phi_h_;
};

}  // namespace gprmap::sim
