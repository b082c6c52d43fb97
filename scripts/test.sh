#!/usr/bin/env bash
# Installs the dependencies (root), configures, builds and runs the tests of one CTest label.
#   scripts/test.sh [full|fast|sanitize]     (default: full; `fast` runs in about two minutes once built)
# `sanitize` builds into build-sanitize/ with AddressSanitizer + UndefinedBehaviorSanitizer (the project's
# code; COLMAP and LibTorch are Debian's, uninstrumented) and runs the `fast` label there.
set -euo pipefail
label=${1:-full}
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
build=build
configure=()
if [[ $label == sanitize ]]; then
  build=build-sanitize
  label=fast
  # Eigen allocates with its own aligned malloc when it sees ASan, COLMAP's uninstrumented Eigen with plain
  # malloc: a COLMAP object freed by the other side overflows (found by the first sanitize run). glibc's
  # malloc is 16-byte aligned on x86-64, which is all Eigen needs without AVX, so both use plain malloc.
  flags="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
  flags+=" -DEIGEN_MALLOC_ALREADY_ALIGNED=1"
  configure=(-DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS=$flags" "-DCMAKE_EXE_LINKER_FLAGS=$flags"
             "-DCMAKE_SHARED_LINKER_FLAGS=$flags")
  # Leaks: LibTorch and OpenMP keep process-lifetime allocations; odr: Debian's libraries link duplicates.
  export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=0:detect_odr_violation=0:abort_on_error=1}
  export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
fi
cmake -S . -B "$build" -G Ninja "${configure[@]}"
cmake --build "$build"
# MemoryReuse measures glibc's page faults, which ASan's allocator does not have.
exclude=()
[[ $build == build-sanitize ]] && exclude=(-E '^MemoryReuse\.')
ctest --test-dir "$build" -L "$label" "${exclude[@]}" --output-on-failure -j "$(nproc)"
