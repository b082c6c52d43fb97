#include "model/cpu_kernels.h"

#include <cstdlib>

namespace colmapx {

std::string PreferAvx512Kernels() {
  constexpr const char* kVariable = "ATEN_CPU_CAPABILITY";
#if defined(__x86_64__) && defined(__GNUC__)
  if (std::getenv(kVariable) == nullptr && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
      __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512dq")) {
    setenv(kVariable, "avx512", /*overwrite=*/0);
  }
#endif
  const char* value = std::getenv(kVariable);
  return value == nullptr ? "" : value;
}

}  // namespace colmapx
