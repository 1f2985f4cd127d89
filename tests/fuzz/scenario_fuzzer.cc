// libFuzzer target: the scenario loader must reject any input with a ScenarioError, never
// crash, hang or leak. Build with scripts/fuzz.

#include <cstddef>
#include <cstdint>
#include <string>

#include "scenarios/scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    ecaif::scenarios::ParseScenario(text, "fuzz.yaml", ECAIF_SOURCE_DIR "/scenarios/data");
  } catch (const ecaif::scenarios::ScenarioError&) {
    // the expected outcome for malformed input
  }
  return 0;
}
