// LibTorch 1.13 carries its CPU kernels (softmax, exp, element-wise and reduction loops) for AVX2 and for
// AVX512, but runs the AVX2 ones unless ATEN_CPU_CAPABILITY=avx512 asks otherwise: AVX512 is opt-in there,
// because it lowered the clock of older CPUs. On this project's CPU the AVX512 softmax, the largest cost of
// the cascade's attention after the matrix products, is about 1.6x faster (docs/experiments.md). The
// convolutions and matrix products are oneDNN's, which chooses its own instructions either way.
#pragma once

#include <string>

namespace colmapx {

// Sets ATEN_CPU_CAPABILITY=avx512 when it is not set and this CPU has the AVX512 subsets LibTorch's kernels
// are compiled for (F, BW, VL, DQ); a value already set is kept. ATen reads the variable once, at its first
// operation, so this runs before any. Returns the value in effect ("" when none).
std::string PreferAvx512Kernels();

}  // namespace colmapx
