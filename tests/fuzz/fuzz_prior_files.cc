// The prior exchange formats' reader (priors/prior_formats.h) on arbitrary files: a format's files are the
// input's parts between NUL bytes, in the order the reader asks for them. Errors are exceptions; anything
// else (a sanitizer report, a crash, a hang) is a finding.
#include <cstdint>
#include <stdexcept>
#include <string>

#include "priors/prior_formats.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  size_t start = 0;
  try {
    colmapx::ReadPriorFiles(colmapx::PriorFormatFromName(COLMAPX_FUZZ_FORMAT), [&](const std::string&) {
      const size_t end = std::min(input.find('\0', start), input.size());
      std::string part = start <= input.size() ? input.substr(start, end - start) : std::string();
      start = end + 1;
      return part;
    });
  } catch (const std::exception&) {
  }
  return 0;
}
