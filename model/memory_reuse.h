// glibc gives large freed blocks back to the system (munmap above its mmap threshold, at most 32 MB;
// heap trimming above 128 kB), so each step of a LibTorch network faults its activation buffers in again,
// page by page. Keeping freed memory in the process for reuse removes those faults: DenseCorrVol training
// ran 6.5x faster here with another process on the other core (scripts/bench_rotation_network.sh measures
// it). The cost: memory freed after a peak stays reserved until the process exits. The LibTorch commands
// turn it on; other C libraries are not affected.
#pragma once

#include <string>

namespace colmapx {

// `keep` = true: no mmap for large blocks, no heap trimming. false: glibc's default values again (set
// explicitly, so its dynamic mmap threshold stays off; for tests and benchmarks that compare).
void KeepFreedMemoryForReuse(bool keep = true);

// The same setting for another process, as the value of its GLIBC_TUNABLES environment variable.
std::string FreedMemoryReuseGlibcTunables();

// Minor page faults of this process so far (getrusage).
long MinorPageFaults();

}  // namespace colmapx
