// libFuzzer target: the sweep-file reader must reject any input with a SweepError, never crash,
// hang or leak. Build with scripts/fuzz.

#include <cstddef>
#include <cstdint>
#include <string>

#include "bench/run/sweep.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    ecaif::bench::ParseSweep(text, "fuzz.yaml");
  } catch (const ecaif::bench::SweepError&) {
    // the expected outcome for malformed input
  }
  return 0;
}
