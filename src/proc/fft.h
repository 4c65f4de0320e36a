#pragma once
// Thin RAII wrappers over FFTW (single precision), private to proc. Planning is serialized
// (FFTW's planner is not thread safe); executing distinct plans concurrently is fine.

#include <fftw3.h>

#include <complex>
#include <vector>

namespace gprmap::proc::detail {

/// A 1D complex transform of length n, forward or backward, on its own aligned buffer.
class Fft1d {
 public:
  Fft1d(int n, int sign);
  ~Fft1d();
  Fft1d(const Fft1d&) = delete;
  Fft1d& operator=(const Fft1d&) = delete;
  std::complex<float>* data() { return reinterpret_cast<std::complex<float>*>(buffer_); }
  int size() const { return n_; }
  void execute() { fftwf_execute(plan_); }

 private:
  int n_;
  fftwf_complex* buffer_;
  fftwf_plan plan_;
};

/// A 2D complex transform of rows x cols (row-major), forward or backward, in place.
class Fft2d {
 public:
  Fft2d(int rows, int cols, int sign);
  ~Fft2d();
  Fft2d(const Fft2d&) = delete;
  Fft2d& operator=(const Fft2d&) = delete;
  std::complex<float>* data() { return reinterpret_cast<std::complex<float>*>(buffer_); }
  void execute() { fftwf_execute(plan_); }

 private:
  fftwf_complex* buffer_;
  fftwf_plan plan_;
};

/// Smallest n >= minimum of the form 2^a 3^b 5^c (fast for FFTW).
int fastFftSize(int minimum);

/// Signed index of FFT bin k of n (k for k < n/2, else k - n).
inline int signedBin(int k, int n) { return k <= n / 2 ? k : k - n; }

}  // namespace gprmap::proc::detail
