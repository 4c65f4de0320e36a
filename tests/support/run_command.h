#pragma once
// Runs a shell command for a test that checks our files with an outside tool (a validator, a
// reference decoder): its standard output, and its wait status in `status`.

#include <array>
#include <cstdio>
#include <string>

namespace gprmap::testing {

inline std::string runCommand(const std::string& command, int* status) {
  std::string out;
  *status = -1;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return out;
  std::array<char, 4096> buffer{};
  while (std::fgets(buffer.data(), buffer.size(), pipe)) out += buffer.data();
  *status = ::pclose(pipe);
  return out;
}

}  // namespace gprmap::testing
