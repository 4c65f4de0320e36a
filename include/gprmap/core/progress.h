#pragma once
/// \file
/// Progress reporting and cancellation for long work (simulation, training, ingest), in the spirit
/// of OpenVDB's interrupter. Work calls `Progress::advance()`; whoever started it may observe the
/// count through a callback (the CLI draws a bar) and may cancel through a CancellationToken, after
/// which `advance()` and `checkCancelled()` throw gprmap::CancelledError.

#include <atomic>
#include <cstddef>
#include <functional>
#include <mutex>
#include <string>

#include "gprmap/core/interrupt.h"

namespace gprmap {

/// A flag that one thread sets and workers poll; an interruption of the process (Ctrl-C) counts as
/// set. Thread safe.
class CancellationToken {
 public:
  void cancel() { cancelled_.store(true, std::memory_order_relaxed); }
  bool cancelled() const {
    return cancelled_.load(std::memory_order_relaxed) || interruptRequested();
  }

 private:
  std::atomic<bool> cancelled_{false};
};

/// Counts units of work done out of a known total. Thread safe: several workers may advance it.
class Progress {
 public:
  /// Called (under a lock, from the advancing thread) with (done, total) after every advance.
  using Callback = std::function<void(std::size_t done, std::size_t total)>;

  Progress() = default;
  Progress(std::string task, std::size_t total, Callback callback = {},
           const CancellationToken* cancel = nullptr);

  const std::string& task() const { return task_; }
  std::size_t total() const { return total_; }
  std::size_t done() const { return done_.load(); }

  /// Adds `units` of finished work; throws CancelledError if cancellation was requested.
  void advance(std::size_t units = 1);
  /// Throws CancelledError if cancellation or an interruption was requested.
  void checkCancelled() const;

 private:
  std::string task_;
  std::size_t total_ = 0;
  std::atomic<std::size_t> done_{0};
  Callback callback_;
  const CancellationToken* cancel_ = nullptr;
  std::mutex mutex_;
};

}  // namespace gprmap
