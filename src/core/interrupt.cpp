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
std::atomic<int> interrupt_signal{0};
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free,
              "the signal handler needs lock-free flags");

// Never destroyed: the detached watchdog and objects destroyed late at exit may still use them.
std::mutex& registryMutex() {
  static auto* m = new std::mutex;
  return *m;
}
/// A multiset: the same path registered twice stays registered until both owners let it go.
std::multiset<std::filesystem::path>& registry() {
  static auto* paths = new std::multiset<std::filesystem::path>;
  return *paths;
}
}  // namespace

void requestInterrupt(int signal_number) noexcept {
  interrupt_signal.store(signal_number, std::memory_order_relaxed);
  interrupted.store(true, std::memory_order_relaxed);
}

int interruptExitCode() noexcept {
  const int s = interrupt_signal.load(std::memory_order_relaxed);
  return s > 0 ? 128 + s : 130;
}

bool interruptRequested() noexcept { return interrupted.load(std::memory_order_relaxed); }

void throwIfInterrupted(const std::string& task) {
  if (interruptRequested())
    throw CancelledError(task.empty() ? "interrupted" : task + ": interrupted");
}

void registerForRemovalOnInterrupt(const std::filesystem::path& path) {
  const std::lock_guard<std::mutex> lock(registryMutex());
  registry().insert(path);
}

void unregisterForRemovalOnInterrupt(const std::filesystem::path& path) {
  const std::lock_guard<std::mutex> lock(registryMutex());
  const auto it = registry().find(path);
  if (it != registry().end()) registry().erase(it);
}

void startInterruptWatchdog(double grace_s) {
  std::thread([grace_s] {
    while (!interruptRequested()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    std::this_thread::sleep_for(std::chrono::duration<double>(grace_s));
    // Held to the end: nothing registers a new unfinished output after the sweep.
    const std::lock_guard<std::mutex> lock(registryMutex());
    for (const auto& path : registry()) {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
    std::fputs(
        "gprmap: interrupted (the work did not stop by itself; unfinished outputs removed)\n",
        stderr);
    std::fflush(stderr);
    ::_exit(interruptExitCode());
  }).detach();
}

}  // namespace gprmap
