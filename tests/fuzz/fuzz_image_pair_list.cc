// The pair list reader (priors/image_pair_list.h) on arbitrary files.
#include <stdexcept>

#include "priors/image_pair_list.h"
#include "tests/fuzz/fuzz_input_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    colmapx::ReadImagePairList(colmapx::FuzzInputFile(data, size, "pairs.txt"));
  } catch (const std::exception&) {
  }
  return 0;
}
