// The weights sidecar's reader and checks (model/weights_sidecar.h) on arbitrary text: every outcome is a
// sidecar that passed or a std::runtime_error; anything else (another exception type, a sanitizer report) fails.
#include <stdexcept>
#include <string>

#include "model/weights_sidecar.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    colmapx::ParseWeightsSidecar(std::string(reinterpret_cast<const char*>(data), size), "sidecar.json");
  } catch (const std::runtime_error&) {
  }
  return 0;
}
