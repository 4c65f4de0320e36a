#include "gprmap/core/progress.h"

#include "gprmap/core/error.h"

namespace gprmap {

Progress::Progress(std::string task, std::size_t total, Callback callback,
                   const CancellationToken* cancel)
    : task_(std::move(task)), total_(total), callback_(std::move(callback)), cancel_(cancel) {}

void Progress::advance(std::size_t units) {
  const std::size_t now = done_.fetch_add(units) + units;
  if (callback_) {
    std::lock_guard<std::mutex> lock(mutex_);
    callback_(now, total_);
  }
  checkCancelled();
}

void Progress::checkCancelled() const {
  throwIfInterrupted(task_);
  if (cancel_ != nullptr && cancel_->cancelled()) {
    throw CancelledError(task_.empty() ? "cancelled" : task_ + ": cancelled");
  }
}

}  // namespace gprmap
