// The pair manifest reader (model/pair_manifest.h) on arbitrary files.
#include <stdexcept>

#include "model/pair_manifest.h"
#include "tests/fuzz/fuzz_input_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    colmapx::ReadPairManifest(colmapx::FuzzInputFile(data, size, "pairs.csv"));
  } catch (const std::exception&) {
  }
  return 0;
}
