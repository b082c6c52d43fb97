#include "model/memory_reuse.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

namespace colmapx {
namespace {

// Page faults of allocating, touching and freeing a 64 MB tensor four times, as each training step does
// with its activations.
long FaultsOfRepeatedLargeTensors() {
  const long before = MinorPageFaults();
  double sum = 0.0;
  for (int k = 0; k < 4; ++k) sum += torch::ones({16 << 20}).sum().item<double>();
  EXPECT_EQ(sum, 4.0 * (16 << 20));
  return MinorPageFaults() - before;
}

TEST(MemoryReuse, FreedTensorMemoryIsReusedWithoutFaultingItInAgain) {
  KeepFreedMemoryForReuse(false);
  const long default_faults = FaultsOfRepeatedLargeTensors();
  KeepFreedMemoryForReuse(true);
  // The heap grows to its peak in the first rounds (two, measured); after that nothing is faulted in again.
  FaultsOfRepeatedLargeTensors();
  FaultsOfRepeatedLargeTensors();
  const long kept_faults = FaultsOfRepeatedLargeTensors();
  KeepFreedMemoryForReuse(false);
  EXPECT_GT(default_faults, 100);  // 4 x 64 MB: 65536 pages of 4 kB (fewer with huge pages)
  EXPECT_LT(kept_faults * 4, default_faults) << "default " << default_faults << ", kept " << kept_faults;
}

}  // namespace
}  // namespace colmapx
