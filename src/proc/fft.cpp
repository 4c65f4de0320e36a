#include "fft.h"

#include <mutex>
#include <new>

namespace gprmap::proc::detail {
namespace {
std::mutex& plannerMutex() {
  static std::mutex m;
  return m;
}
}  // namespace

Fft1d::Fft1d(int n, int sign) : n_(n) {
  std::lock_guard<std::mutex> lock(plannerMutex());
  buffer_ = fftwf_alloc_complex(static_cast<std::size_t>(n));
  if (!buffer_) throw std::bad_alloc();
  plan_ = fftwf_plan_dft_1d(n, buffer_, buffer_, sign, FFTW_ESTIMATE);
}

Fft1d::~Fft1d() {
  std::lock_guard<std::mutex> lock(plannerMutex());
  fftwf_destroy_plan(plan_);
  fftwf_free(buffer_);
}

Fft2d::Fft2d(int rows, int cols, int sign) {
  std::lock_guard<std::mutex> lock(plannerMutex());
  buffer_ = fftwf_alloc_complex(static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols));
  if (!buffer_) throw std::bad_alloc();
  plan_ = fftwf_plan_dft_2d(rows, cols, buffer_, buffer_, sign, FFTW_ESTIMATE);
}

Fft2d::~Fft2d() {
  std::lock_guard<std::mutex> lock(plannerMutex());
  fftwf_destroy_plan(plan_);
  fftwf_free(buffer_);
}

int fastFftSize(int minimum) {
  for (int n = std::max(1, minimum);; ++n) {
    int m = n;
    for (int p : {2, 3, 5}) {
      while (m % p == 0) m /= p;
    }
    if (m == 1) return n;
  }
}

}  // namespace gprmap::proc::detail
