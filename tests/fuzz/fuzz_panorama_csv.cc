// The panorama list reader (model/panorama_list.h) on arbitrary files.
#include <stdexcept>

#include "model/panorama_list.h"
#include "tests/fuzz/fuzz_input_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    colmapx::ReadPanoramaCsv(colmapx::FuzzInputFile(data, size, "panoramas.csv"));
  } catch (const std::exception&) {
  }
  return 0;
}
