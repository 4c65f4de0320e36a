#include "gprmap/core/radargram.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "gprmap/core/error.h"

namespace gprmap {

Radargram::Radargram(std::size_t samples, std::size_t traces, double dt_s)
    : samples_(samples), traces_(traces), data_(samples * traces, 0.0f) {
  setDt(dt_s);
}

void Radargram::setDt(double dt_s) {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) {
    throw ConfigError(fmt::format("radargram dt_s must be a positive number, got {}", dt_s));
  }
  dt_s_ = dt_s;
}

std::optional<std::vector<double>> Radargram::alongLineDistances_m() const {
  std::vector<double> d(traces_, 0.0);
  if (!positions_.empty()) {
    for (std::size_t t = 1; t < traces_; ++t) {
      d[t] =
          d[t - 1] + (positions_[t].midpoint_m() - positions_[t - 1].midpoint_m()).head<2>().norm();
    }
    if (traces_ < 2 || d.back() > 0.0) return d;
  }
  if (!trace_spacing_m_ || !(*trace_spacing_m_ > 0.0)) return std::nullopt;
  for (std::size_t t = 0; t < traces_; ++t) d[t] = static_cast<double>(t) * *trace_spacing_m_;
  return d;
}

Radargram Radargram::tracesCopy(std::size_t first, std::size_t count) const {
  if (first + count > traces_ || first + count < first) {
    throw ConfigError(
        fmt::format("radargram: traces {}..{} asked of {}", first, first + count, traces_));
  }
  Radargram out(samples_, count, dt_s_);
  out.time_zero_s_ = time_zero_s_;
  std::copy(trace(first), trace(first) + count * samples_, out.data_.begin());
  const auto slice = [&](const auto& all, auto& part) {
    if (!all.empty()) part.assign(all.begin() + first, all.begin() + first + count);
  };
  slice(positions_, out.positions_);
  slice(gnss_, out.gnss_);
  out.trace_spacing_m_ = trace_spacing_m_;
  out.antenna_ = antenna_;
  return out;
}

float Radargram::maxAbs() const {
  float m = 0.0f;
  for (float v : data_) m = std::max(m, std::fabs(v));
  return m;
}

void Radargram::requireFiniteSamples(const std::string& what) const {
  for (std::size_t i = 0; i < data_.size(); ++i) {
    if (!std::isfinite(data_[i])) {
      throw FormatError(fmt::format("{}: sample {} of trace {} is not a finite number", what,
                                    i % samples_, i / samples_));
    }
  }
}

void Radargram::validate(const std::string& what) const {
  if (data_.size() != samples_ * traces_) {
    throw FormatError(fmt::format("{}: radargram holds {} values, expected {} samples x {} traces",
                                  what, data_.size(), samples_, traces_));
  }
  if (!(dt_s_ > 0.0)) throw FormatError(fmt::format("{}: sample interval must be > 0", what));
  if (!positions_.empty() && positions_.size() != traces_) {
    throw FormatError(
        fmt::format("{}: {} trace positions for {} traces", what, positions_.size(), traces_));
  }
  if (!gnss_.empty() && gnss_.size() != traces_) {
    throw FormatError(fmt::format("{}: {} GNSS fixes for {} traces", what, gnss_.size(), traces_));
  }
}

}  // namespace gprmap
