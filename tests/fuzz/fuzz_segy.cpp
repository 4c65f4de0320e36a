// libFuzzer target: SEG-Y.
#include "fuzz_input.h"
#include "gprmap/core/error.h"
#include "gprmap/io/gpr_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = gprmap::fuzz::write("line.sgy", data, size);
  try {
    gprmap::io::readGprFile(path);
  } catch (const gprmap::Error&) {
  }
  return 0;
}
