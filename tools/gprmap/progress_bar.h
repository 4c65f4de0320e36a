#pragma once
// Progress display for long CLI work: a redrawn bar on a terminal, plain lines otherwise (CI,
// logs).

#include <chrono>
#include <cstddef>
#include <string>

namespace gprmap::cli {

class ProgressBar {
 public:
  explicit ProgressBar(std::string task);
  /// Shows that `done` of `total` units are finished. Call from one thread at a time.
  void update(std::size_t done, std::size_t total);

 private:
  std::string task_;
  bool terminal_;
  int last_percent_ = -1;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace gprmap::cli
