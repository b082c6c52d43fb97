// Thread counts of options and the one parallel loop of the project. COLMAP's convention: -1 (or any value
// <= 0) means every hardware thread; a count above the machine's is capped to it.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace colmapx {

// The number of hardware threads, at least 1.
inline int MaxThreads() { return std::max(1, static_cast<int>(std::thread::hardware_concurrency())); }

// The threads to start for a num_threads option: in [1, MaxThreads()].
inline int EffectiveNumThreads(int num_threads) {
  return num_threads <= 0 ? MaxThreads() : std::min(num_threads, MaxThreads());
}

// body(0) ... body(count - 1) on EffectiveNumThreads(num_threads) threads, each index once, in no set
// order; the first exception a body throws is rethrown here after every thread has stopped.
template <typename Body>
void ParallelFor(size_t count, int num_threads, const Body& body) {
  const size_t threads = std::min<size_t>(EffectiveNumThreads(num_threads), count);
  if (threads <= 1) {
    for (size_t k = 0; k < count; ++k) body(k);
    return;
  }
  std::atomic<size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto work = [&] {
    for (size_t k = next++; k < count && !failed; k = next++) {
      try {
        body(k);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        failed = true;
      }
    }
  };
  std::vector<std::thread> workers;
  for (size_t t = 1; t < threads; ++t) workers.emplace_back(work);
  work();
  for (std::thread& worker : workers) worker.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace colmapx
