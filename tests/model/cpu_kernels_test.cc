#include "model/cpu_kernels.h"

#include <cstdlib>
#include <optional>
#include <string>

#include <gtest/gtest.h>

namespace colmapx {
namespace {

constexpr const char* kVariable = "ATEN_CPU_CAPABILITY";

// The variable as the test found it, put back when the test ends.
class SavedVariable {
 public:
  SavedVariable() {
    if (const char* value = std::getenv(kVariable)) saved_ = value;
  }
  ~SavedVariable() {
    if (saved_) {
      setenv(kVariable, saved_->c_str(), 1);
    } else {
      unsetenv(kVariable);
    }
  }

 private:
  std::optional<std::string> saved_;
};

bool CpuHasLibTorchsAvx512() {
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
         __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512dq");
}

TEST(CpuKernels, Avx512IsChosenOnlyWhereTheCpuHasIt) {
  const SavedVariable saved;
  unsetenv(kVariable);
  const std::string chosen = PreferAvx512Kernels();
  EXPECT_EQ(chosen, CpuHasLibTorchsAvx512() ? "avx512" : "");
  const char* value = std::getenv(kVariable);
  EXPECT_EQ(value == nullptr ? "" : std::string(value), chosen);
}

TEST(CpuKernels, AValueTheUserSetIsKept) {
  const SavedVariable saved;
  for (const char* user_value : {"avx2", "default"}) {
    setenv(kVariable, user_value, 1);
    EXPECT_EQ(PreferAvx512Kernels(), user_value);
    EXPECT_STREQ(std::getenv(kVariable), user_value);
  }
}

}  // namespace
}  // namespace colmapx
