#pragma once
// A vector scaled to unit length, for tests that build descriptors by hand.

#include <cmath>
#include <vector>

namespace gprmap::testing {

inline std::vector<float> unitVector(std::vector<float> v) {
  double norm = 0.0;
  for (float x : v) norm += double(x) * x;
  for (float& x : v) x = static_cast<float>(x / std::sqrt(norm));
  return v;
}

}  // namespace gprmap::testing
