// Thread counts of options. COLMAP's convention: -1 (or any value <= 0) means every hardware thread; a
// count above the machine's is capped to it.
#pragma once

#include <algorithm>
#include <thread>

namespace colmapx {

// The number of hardware threads, at least 1.
inline int MaxThreads() { return std::max(1, static_cast<int>(std::thread::hardware_concurrency())); }

// The threads to start for a num_threads option: in [1, MaxThreads()].
inline int EffectiveNumThreads(int num_threads) {
  return num_threads <= 0 ? MaxThreads() : std::min(num_threads, MaxThreads());
}

}  // namespace colmapx
