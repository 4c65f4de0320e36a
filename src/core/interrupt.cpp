#include "gprmap/core/interrupt.h"

#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <set>
#include <thread>

#include "gprmap/core/error.h"

namespace gprmap {
namespace {
std::atomic<bool> interrupted{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler needs a lock-free flag");

std::mutex& registryMutex() {
  static std::mutex m;
  return m;
}
std::set<std::filesystem::path>& registry() {
  static std::set<std::filesystem::path> folders;
  return folders;
}
}  // namespace

void requestInterrupt() noexcept { interrupted.store(true, std::memory_order_relaxed); }

bool interruptRequested() noexcept { return interrupted.load(std::memory_order_relaxed); }

void throwIfInterrupted(const std::string& task) {
  if (interruptRequested())
    throw CancelledError(task.empty() ? "interrupted" : task + ": interrupted");
}

void registerForRemovalOnInterrupt(const std::filesystem::path& folder) {
  const std::lock_guard<std::mutex> lock(registryMutex());
  registry().insert(folder);
}

void unregisterForRemovalOnInterrupt(const std::filesystem::path& folder) {
  const std::lock_guard<std::mutex> lock(registryMutex());
  registry().erase(folder);
}

void startInterruptWatchdog(double grace_s, int exit_code) {
  std::thread([grace_s, exit_code] {
    while (!interruptRequested()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    std::this_thread::sleep_for(std::chrono::duration<double>(grace_s));
    {
      const std::lock_guard<std::mutex> lock(registryMutex());
      for (const auto& folder : registry()) {
        std::error_code ec;
        std::filesystem::remove_all(folder, ec);
      }
    }
    std::fputs(
        "gprmap: interrupted (the work did not stop by itself; unfinished outputs removed)\n",
        stderr);
    std::fflush(stderr);
    ::_exit(exit_code);
  }).detach();
}

}  // namespace gprmap
