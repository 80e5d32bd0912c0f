#!/usr/bin/env bash
# Installs the dependencies, builds everything (including the benchmarks, which are not run) and runs the
# whole test suite; then builds the engine tests with AddressSanitizer + UndefinedBehaviorSanitizer and
# runs them. This is what CI runs (.ci/run).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
export QT_QPA_PLATFORM=offscreen
# ccache: paths relative to the checkout, so that clones in other folders share the cache (CI clones anew).
export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=1

# Warnings are errors here (engine modules also build with -Wshadow).
cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release -DAMBSTUDIO_WERROR=ON
cmake --build build/release -j2
ctest --test-dir build/release --output-on-failure -j2

cmake -S . -B build/sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo -DAMBSTUDIO_ENGINE_ONLY=ON \
  -DAMBSTUDIO_SANITIZE=ON -DAMBSTUDIO_BENCHMARKS=OFF
cmake --build build/sanitize -j2
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --test-dir build/sanitize --output-on-failure -j2
