#pragma once
/// \file
/// The process-wide interruption request (Ctrl-C, SIGTERM). The CLI's signal handler calls
/// `requestInterrupt()`; long work polls it through `throwIfInterrupted()`, every
/// CancellationToken and Progress, and unwinds with a CancelledError, so that staged outputs are
/// removed on the way out. Work that does not stop soon enough is ended by the watchdog, which
/// first removes the paths registered for removal (staging and temporary folders, the temporary
/// files of atomic writes).

#include <filesystem>
#include <string>

namespace gprmap {

/// Async-signal-safe: sets a lock-free flag and remembers the signal (0: none named).
void requestInterrupt(int signal_number = 0) noexcept;
bool interruptRequested() noexcept;
/// The shell's exit status for the interruption: 128 + the signal (130 for Ctrl-C, 143 for
/// SIGTERM); 130 when none was named.
int interruptExitCode() noexcept;
/// Throws CancelledError("<task>: interrupted") once an interruption was requested.
void throwIfInterrupted(const std::string& task);

/// Folders or files to remove should the watchdog end the process (registered while they are
/// unfinished).
void registerForRemovalOnInterrupt(const std::filesystem::path& path);
void unregisterForRemovalOnInterrupt(const std::filesystem::path& path);

/// Starts a thread that, `grace_s` seconds after an interruption was requested and the process
/// has not ended, removes the registered paths and ends the process (interruptExitCode()).
void startInterruptWatchdog(double grace_s);

}  // namespace gprmap
