#include "model/memory_reuse.h"

#include <sys/resource.h>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace colmapx {

void KeepFreedMemoryForReuse(bool keep) {
#if defined(__GLIBC__)
  // glibc's defaults: 65536 mmapped blocks at most, trim above 128 kB.
  mallopt(M_MMAP_MAX, keep ? 0 : 65536);
  mallopt(M_TRIM_THRESHOLD, keep ? 1 << 30 : 128 * 1024);
#else
  (void)keep;
#endif
}

long MinorPageFaults() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_minflt;
}

}  // namespace colmapx
