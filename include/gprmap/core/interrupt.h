#pragma once
/// \file
/// The process-wide interruption request (Ctrl-C, SIGTERM). The CLI's signal handler calls
/// `requestInterrupt()`; long work polls it through `throwIfInterrupted()`, every
/// CancellationToken and Progress, and unwinds with a CancelledError, so that staged outputs are
/// removed on the way out. Work that does not stop soon enough is ended by the watchdog, which
/// first removes the folders registered for removal (staging and temporary folders).

#include <filesystem>
#include <string>

namespace gprmap {

/// Async-signal-safe: sets a lock-free flag.
void requestInterrupt() noexcept;
bool interruptRequested() noexcept;
/// Throws CancelledError("<task>: interrupted") once an interruption was requested.
void throwIfInterrupted(const std::string& task);

/// Folders to remove should the watchdog end the process (registered while they are unfinished).
void registerForRemovalOnInterrupt(const std::filesystem::path& folder);
void unregisterForRemovalOnInterrupt(const std::filesystem::path& folder);

/// Starts a thread that, `grace_s` seconds after an interruption was requested and the process
/// has not ended, removes the registered folders and ends the process with `exit_code`.
void startInterruptWatchdog(double grace_s, int exit_code);

}  // namespace gprmap
