#include "model/memory_reuse.h"

#include <sys/resource.h>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace colmapx {
namespace {

constexpr int kKeptMmapMax = 0;
constexpr int kKeptTrimThreshold = 1 << 30;

}  // namespace

void KeepFreedMemoryForReuse(bool keep) {
#if defined(__GLIBC__)
  // glibc's defaults: 65536 mmapped blocks at most, trim above 128 kB.
  mallopt(M_MMAP_MAX, keep ? kKeptMmapMax : 65536);
  mallopt(M_TRIM_THRESHOLD, keep ? kKeptTrimThreshold : 128 * 1024);
#else
  (void)keep;
#endif
}

std::string FreedMemoryReuseGlibcTunables() {
  return "glibc.malloc.mmap_max=" + std::to_string(kKeptMmapMax) +
         ":glibc.malloc.trim_threshold=" + std::to_string(kKeptTrimThreshold);
}

long MinorPageFaults() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_minflt;
}

}  // namespace colmapx
