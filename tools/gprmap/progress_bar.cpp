#include "progress_bar.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>

namespace gprmap::cli {

ProgressBar::ProgressBar(std::string task)
    : task_(std::move(task)),
      terminal_(::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()) {}

void ProgressBar::update(std::size_t done, std::size_t total) {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const int percent = total ? static_cast<int>(100 * done / total) : 100;
  if (percent == last_percent_) return;
  const bool new_decile = percent / 10 != last_percent_ / 10;
  last_percent_ = percent;
  if (terminal_) {
    constexpr int kWidth = 30;
    const int filled = kWidth * percent / 100;
    const double eta = percent > 0 ? elapsed * (100 - percent) / percent : 0.0;
    fmt::print(stderr, "\r{} [{}{}] {:3d} % {:.1f} s, {:.1f} s left{}", task_,
               std::string(filled, '#'), std::string(kWidth - filled, ' '), percent, elapsed, eta,
               done >= total ? "\n" : "");
    std::fflush(stderr);
  } else if (new_decile) {  // plain lines for logs: every 10 %
    fmt::print(stderr, "{}: {} % ({:.1f} s)\n", task_, percent, elapsed);
  }
}

}  // namespace gprmap::cli
