#include "progress_bar.h"

#include <unistd.h>

#include <cstdio>

#include <fmt/format.h>

namespace gprmap::cli {

ProgressBar::ProgressBar(std::string task, std::string unit)
    : task_(std::move(task)),
      unit_(std::move(unit)),
      terminal_(::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()) {}

void ProgressBar::update(std::size_t done, std::size_t total) {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (terminal_) {
    constexpr int kWidth = 30;
    const int filled = total ? static_cast<int>(kWidth * done / total) : kWidth;
    fmt::print(stderr, "\r{} [{}{}] {}/{} {} {:.1f} s{}", task_, std::string(filled, '#'),
               std::string(kWidth - filled, ' '), done, total, unit_, elapsed,
               done >= total ? "\n" : "");
    std::fflush(stderr);
    return;
  }
  // Plain lines: about every 10 % and at the end.
  const std::size_t step = total >= 10 ? total / 10 : 1;
  if (done >= total || done >= last_reported_ + step) {
    last_reported_ = done;
    fmt::print(stderr, "{}: {}/{} {} ({:.1f} s)\n", task_, done, total, unit_, elapsed);
  }
}

}  // namespace gprmap::cli
