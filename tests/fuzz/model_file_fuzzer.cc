// libFuzzer target: the model-file reader (`ecaif infer`'s input) must reject any input with a
// ModelFileError, never crash, hang or leak. Build with scripts/fuzz.

#include <cstddef>
#include <cstdint>
#include <string>

#include "io/model_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    ecaif::io::ParseModelFile(text, "fuzz.json");
  } catch (const ecaif::io::ModelFileError&) {
    // the expected outcome for malformed input
  }
  return 0;
}
