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
  flags="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
  configure=(-DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS=$flags" "-DCMAKE_EXE_LINKER_FLAGS=$flags"
             "-DCMAKE_SHARED_LINKER_FLAGS=$flags")
  # Leaks: LibTorch and OpenMP keep process-lifetime allocations; odr: Debian's libraries link duplicates.
  export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=0:detect_odr_violation=0:abort_on_error=1}
  export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
fi
cmake -S . -B "$build" -G Ninja "${configure[@]}"
cmake --build "$build"
ctest --test-dir "$build" -L "$label" --output-on-failure -j "$(nproc)"
